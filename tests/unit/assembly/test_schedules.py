"""Schedules (`inputs:`): step, ramp, table (linear, previous, pchip), constant; units."""

from __future__ import annotations

import numpy as np
import pytest

from hitecc.assembly.layout import Layout
from hitecc.assembly.schedules import Schedule
from hitecc.loader.network import load_network
from hitecc.model.network import ScheduleSpec


def schedule(kind, times=(), values=(), interpolation="linear") -> Schedule:
    return Schedule(ScheduleSpec("s", kind, list(times), list(values), interpolation))


def test_constant():
    s = schedule("constant", values=[4.5])
    assert [s(t) for t in (-1.0, 0.0, 1e9)] == [4.5, 4.5, 4.5]
    assert s.breakpoints() == []


def test_step_switches_at_its_time():
    s = schedule("step", [2.0], [1.0, 3.0])
    assert s(-5.0) == 1.0
    assert s(2.0 - 1e-12) == 1.0
    assert s(2.0) == 3.0  # the new value from the step time on
    assert s(7.0) == 3.0
    assert s.breakpoints() == [2.0]


def test_ramp_is_linear_between_start_and_end_and_held_outside():
    s = schedule("ramp", [1.0, 3.0], [10.0, 20.0])
    assert s(0.0) == 10.0
    assert s(1.0) == 10.0
    assert s(1.5) == pytest.approx(12.5)
    assert s(2.0) == pytest.approx(15.0)
    assert s(3.0) == 20.0
    assert s(100.0) == 20.0
    assert s.breakpoints() == [1.0, 3.0]


def test_decreasing_ramp():
    s = schedule("ramp", [0.0, 4.0], [2.0, -2.0])
    assert s(1.0) == pytest.approx(1.0)
    assert s(4.0) == -2.0


TIMES = [0.0, 1.0, 3.0, 4.0, 7.0]
VALUES = [0.0, 2.0, 2.5, 1.0, 1.0]


def test_linear_table():
    s = schedule("table", TIMES, VALUES)
    for t, v in zip(TIMES, VALUES, strict=True):
        assert s(t) == v
    assert s(0.5) == pytest.approx(1.0)
    assert s(2.0) == pytest.approx(2.25)
    assert s(3.5) == pytest.approx(1.75)
    assert s(5.5) == pytest.approx(1.0)
    assert s(-1.0) == 0.0 and s(10.0) == 1.0  # held at the end values
    assert s.breakpoints() == TIMES


def test_previous_table_is_a_zero_order_hold():
    s = schedule("table", TIMES, VALUES, "previous")
    for t, v in zip(TIMES, VALUES, strict=True):
        assert s(t) == v
    assert s(0.999) == 0.0
    assert s(1.0) == 2.0
    assert s(2.9) == 2.0
    assert s(3.99) == 2.5
    assert s(6.0) == 1.0
    assert s(-3.0) == 0.0 and s(99.0) == 1.0
    assert s.breakpoints() == TIMES


def reference_pchip(x, y, t):
    """Fritsch-Carlson monotone cubic (the SciPy/Fritsch-Butland variant), written out."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    h = np.diff(x)
    delta = np.diff(y) / h
    n = len(x)
    d = np.zeros(n)
    for k in range(1, n - 1):
        if delta[k - 1] * delta[k] > 0:
            w1, w2 = 2 * h[k] + h[k - 1], h[k] + 2 * h[k - 1]
            d[k] = (w1 + w2) / (w1 / delta[k - 1] + w2 / delta[k])

    def end(h0, h1, m0, m1):
        dd = ((2 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
        if np.sign(dd) != np.sign(m0):
            return 0.0
        if np.sign(m0) != np.sign(m1) and abs(dd) > 3 * abs(m0):
            return 3 * m0
        return dd

    d[0] = end(h[0], h[1], delta[0], delta[1])
    d[-1] = end(h[-1], h[-2], delta[-1], delta[-2])
    k = min(max(int(np.searchsorted(x, t, side="right")) - 1, 0), n - 2)
    s = (t - x[k]) / h[k]
    return (y[k] * (2 * s**3 - 3 * s**2 + 1) + h[k] * d[k] * (s**3 - 2 * s**2 + s)
            + y[k + 1] * (-2 * s**3 + 3 * s**2) + h[k] * d[k + 1] * (s**3 - s**2))


def test_pchip_table_hits_knots_matches_the_reference_and_is_c1():
    s = schedule("table", TIMES, VALUES, "pchip")
    for t, v in zip(TIMES, VALUES, strict=True):
        assert s(t) == pytest.approx(v, abs=1e-12)
    for t in np.linspace(0.05, 6.95, 31):
        assert s(t) == pytest.approx(reference_pchip(TIMES, VALUES, t), abs=1e-12)
    # monotone pieces stay within their knot values (no overshoot)
    for a, b, va, vb in zip(TIMES, TIMES[1:], VALUES, VALUES[1:], strict=False):
        inside = [s(t) for t in np.linspace(a, b, 11)]
        assert min(va, vb) - 1e-12 <= min(inside) and max(inside) <= max(va, vb) + 1e-12
    # continuous slope at interior knots: only the ends are breakpoints
    eps = 1e-6
    for t in TIMES[1:-1]:
        left = (s(t) - s(t - eps)) / eps
        right = (s(t + eps) - s(t)) / eps
        assert left == pytest.approx(right, abs=1e-4)
    assert s.breakpoints() == [TIMES[0], TIMES[-1]]
    assert s(-1.0) == VALUES[0] and s(8.0) == VALUES[-1]


def test_pchip_of_linear_data_is_linear():
    s = schedule("table", [0.0, 1.0, 2.0, 4.0], [1.0, 3.0, 5.0, 9.0], "pchip")
    for t in np.linspace(0.0, 4.0, 17):
        assert s(t) == pytest.approx(1.0 + 2.0 * t, abs=1e-12)


UNITS_NET = """
format-version: 1
name: schedules_with_units
nodes:
  mass: {domain: thermal, storage: {capacity: 1 kJ/K}, init: {T: 300 K}}
  ambient: {domain: thermal, boundary: {T: inputs.t_amb}}
elements:
  loss: {type: conductor, ports: {a: mass, b: ambient}, conductance: 10 W/K}
  heater: {type: heat-source, ports: {a: mass}, heat: {unit: kW, step: {from: 0, to: 2, at: 1 s}}}
inputs:
  t_amb: {unit: degC, constant: 25}
  p_cmd: {unit: bar, table: {time: [0, 1 s, 2000 ms], value: [1, 2.5, 300 kPa]}}
  p_step: {unit: bar, step: {from: 1, to: 3, at: 0.5 s}}
  p_ramp: {unit: kPa, ramp: {from: 100, to: 200, start: 1 s, duration: 1 min}}
  t_table: {unit: degC, table: {time: [0, 10], value: [0, 100]}, interpolation: previous}
  bare: {table: {time: [0, 1], value: [5, 7]}}
"""


@pytest.fixture
def units_network(tmp_path):
    path = tmp_path / "units.yaml"
    path.write_text(UNITS_NET)
    return load_network(path)


def test_unit_key_converts_bare_numbers(units_network):
    s = units_network.schedules
    assert s["t_amb"].values == [pytest.approx(298.15)]
    assert s["p_cmd"].values == pytest.approx([1e5, 2.5e5, 3e5])  # "300 kPa" keeps its own unit
    assert s["p_cmd"].times == pytest.approx([0.0, 1.0, 2.0])  # times are in seconds, not bar
    assert s["p_step"].values == pytest.approx([1e5, 3e5])
    assert s["p_step"].times == pytest.approx([0.5])
    assert s["p_ramp"].values == pytest.approx([1e5, 2e5])
    assert s["p_ramp"].times == pytest.approx([1.0, 61.0])
    assert s["t_table"].values == pytest.approx([273.15, 373.15])
    assert s["t_table"].interpolation == "previous"
    assert s["bare"].values == pytest.approx([5.0, 7.0])  # no unit: SI
    inline = s["elements.heater.heat"]  # an inline schedule on an element input
    assert inline.kind == "step" and inline.values == pytest.approx([0.0, 2000.0])


def test_schedules_evaluate_in_si_through_the_layout(units_network):
    layout = Layout(units_network)
    ids = layout.schedule_ids
    at = {t: layout.evaluate_schedules(t) for t in (0.0, 0.75, 1.5, 31.0)}
    assert at[0.0][ids["t_amb"]] == pytest.approx(298.15)
    assert at[0.75][ids["p_cmd"]] == pytest.approx(1e5 + 0.75 * 1.5e5)
    assert at[1.5][ids["p_cmd"]] == pytest.approx(2.75e5)
    assert at[0.0][ids["p_step"]] == pytest.approx(1e5)
    assert at[0.75][ids["p_step"]] == pytest.approx(3e5)
    assert at[31.0][ids["p_ramp"]] == pytest.approx(1.5e5)
    assert at[1.5][ids["elements.heater.heat"]] == pytest.approx(2000.0)
    assert at[0.75][ids["elements.heater.heat"]] == 0.0
    breakpoints = sorted({b for s in layout.schedules for b in s.breakpoints()})
    assert breakpoints == pytest.approx([0.0, 0.5, 1.0, 2.0, 10.0, 61.0])

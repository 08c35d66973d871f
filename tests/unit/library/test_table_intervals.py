"""A linear table-1d switches its interval by events at the breakpoints (no kink inside a mode).

Network: a heater whose power is a linear table of an input u(t), into a capacity with no loss, so
T(t) = T0 + (1/C) * integral of table(u(t)) dt: the closed forms below (piecewise quadratic in t for a
ramp u) are independent of the solver. x = [0, 2, 5, 10] W-table values [0, 400, 400, -200].
"""

from __future__ import annotations

import numpy as np
import pytest

from hitecc.simulate import Simulation

X = [0.0, 2.0, 5.0, 10.0]
VALUES = [0.0, 400.0, 400.0, -200.0]
C = 1000.0  # J/K


def network(tmp_path, u: str, rtol: float = 1e-8, t_end: float = 12.0, trim: str = "") -> Simulation:
    text = f"""format-version: 1
name: table_intervals
nodes:
  mass: {{domain: thermal, storage: {{capacity: {C} J/K}}, init: {{T: 300 K}}{trim}}}
elements:
  heater: {{type: heat-source, ports: {{a: mass}}, heat: {{from: controls.power.y}}}}
controls:
  power: {{type: table-1d, u: {u}, x: {X}, values: {VALUES}, interpolation: linear}}
inputs:
  u_in: {{table: {{time: [0, 1, 11, 12], value: [-1, -1, 9, 9]}}}}
  u_back: {{table: {{time: [0, 7, 12], value: [0, 7, 0]}}}}
solver: {{t_end: {t_end} s, rtol: {rtol}, atol: 1e-10, output_interval: 0.25 s}}
"""
    path = tmp_path / "table_intervals.yaml"
    path.write_text(text)
    return Simulation.from_file(path)


def table(u):
    return np.interp(u, X, VALUES)


def heat_integral(t_grid, u_of_t, n=200001):
    """(1/C) * integral_0^t table(u(s)) ds on a fine grid (trapezoid on 2e5 intervals: exact to ~1e-9
    relative for this piecewise-linear integrand apart from the kinks, which the fine grid resolves)."""
    s = np.linspace(0.0, t_grid[-1], n)
    q = table(u_of_t(s))
    cumulative = np.concatenate([[0.0], np.cumsum(0.5 * (q[1:] + q[:-1]) * np.diff(s))]) / C
    return np.interp(t_grid, s, cumulative)


def test_rising_input_switches_at_each_breakpoint(tmp_path):
    sim = network(tmp_path, "inputs.u_in")
    result = sim.run(rrd=None)
    assert result.status == "ok"
    ups = [t for t, text in result.events if text == "controls.power: up"]
    # u = -1 + (t - 1) crosses x = 0, 2, 5 at t = 2, 4, 7 (and x = 10 never: u stops at 9)
    assert ups == pytest.approx([2.0, 4.0, 7.0], abs=1e-6)
    t = result.times
    u = np.interp(t, [0, 1, 11, 12], [-1, -1, 9, 9])
    # the algebraic output is the table exactly (within Newton's tolerance)
    assert result["controls.power.y"] == pytest.approx(table(u), abs=1e-6)
    # the mode is the number of breakpoints at or below u (away from the switching instants)
    away = np.min(np.abs(u[:, None] - np.array(X)[None, :]), axis=1) > 1e-3
    assert np.array_equal(result["controls.power.mode"][away], np.searchsorted(X, u[away], side="right"))
    expected = 300.0 + heat_integral(t, lambda s: np.interp(s, [0, 1, 11, 12], [-1, -1, 9, 9]))
    assert result["nodes.mass.T"] == pytest.approx(expected, abs=2e-5)


def test_falling_input_switches_back_down(tmp_path):
    sim = network(tmp_path, "inputs.u_back")
    result = sim.run(rrd=None)
    assert result.status == "ok"
    events = [(round(t, 6), text.split(": ")[1]) for t, text in result.events]
    # u = t up to 7 then 7 - (t - 7) 7/5: up at x = 2, 5 (t = 2, 5); down at x = 5, 2 (t = 8.4286, 10.5714)
    assert [e for _, e in events] == ["up", "up", "down", "down"]
    times = [t for t, _ in events]
    assert times == pytest.approx([2.0, 5.0, 7 + 2 * 5 / 7, 7 + 5 * 5 / 7], abs=1e-5)
    t = result.times
    expected = 300.0 + heat_integral(t, lambda s: np.interp(s, [0, 7, 12], [0, 7, 0]))
    assert result["nodes.mass.T"] == pytest.approx(expected, abs=2e-5)


def test_constant_input_starts_in_its_interval(tmp_path):
    sim = network(tmp_path, "6.5", t_end=1.0)
    group = next(g for g in sim.layout.groups if g.cls.__name__ == "Table1D")
    assert group.mode[0] == 3  # 0, 2 and 5 are at or below 6.5
    result = sim.run(rrd=None)
    assert result["controls.power.y"] == pytest.approx(table(6.5), abs=1e-9)
    assert not result.events


def test_trim_settles_the_interval_of_a_variable_input(tmp_path):
    # u read from the mass temperature: the table starts in the first interval and the trim's mode
    # passes move it to the one holding u (T is frozen at 304 K: u = T - 300 = 4 -> power 400 W)
    text = f"""format-version: 1
name: table_variable
nodes:
  mass: {{domain: thermal, storage: {{capacity: {C} J/K}}, init: {{T: 304 K}}, trim: {{T: freeze}}}}
elements:
  heater: {{type: heat-source, ports: {{a: mass}}, heat: {{from: controls.power.y}}}}
controls:
  excess: {{type: gain, u: {{from: nodes.mass.T}}, gain: 1.0, offset: -300}}
  power: {{type: table-1d, u: {{from: controls.excess.y}}, x: {X}, values: {VALUES}, interpolation: linear}}
solver: {{t_end: 1 s}}
"""
    path = tmp_path / "table_variable.yaml"
    path.write_text(text)
    sim = Simulation.from_file(path)
    y, _ = sim.trim(0.0)
    group = next(g for g in sim.layout.groups if g.cls.__name__ == "Table1D")
    assert group.mode[0] == 2
    assert y[sim.layout.variables["controls.power.y"].index] == pytest.approx(400.0, abs=1e-9)


def test_tight_tolerance_passes_the_kinks(tmp_path):
    # without the interval events the error test of the algebraic output collapses the step at a kink
    # where the output goes to zero; with them the run takes a bounded number of steps
    sim = network(tmp_path, "inputs.u_in", rtol=1e-10)
    result = sim.run(rrd=None)
    assert result.status == "ok"
    assert result.solver["steps"] < 2000


def test_a_trim_settles_the_interval_of_a_table_on_a_schedule_before_it_solves(tmp_path, monkeypatch):
    """u_in = 9 at t = 11.5 (interval 3 of x = [0, 2, 5, 10]); the trim starts in the initial interval
    (u = -1 at t = 0: interval 0), moves the table there first and solves once, in that interval:
    power = table(9) = -80 W."""
    from hitecc.solve import steady

    sim = network(tmp_path, "inputs.u_in", trim=", trim: {T: freeze}")
    system = sim.system
    passes = []
    real = steady._trim_once
    monkeypatch.setattr(steady, "_trim_once", lambda *a, **k: passes.append(1) or real(*a, **k))
    y, _ = steady.trim(system, 11.5, system.initial_y.copy(), sim.newton_options())
    assert len(passes) == 1  # no second pass after a mode change
    power = sim.layout.variables["controls.power.y"].index
    assert y[power] == pytest.approx(table(9.0), rel=1e-12)
    group = next(g for g in system.layout.groups if g.cls.__name__ == "Table1D")
    assert group.mode[0] == 3
    assert len(system.input_events()) == 2  # its up and down events


def test_a_table_on_a_variable_is_not_settled_in_advance(tmp_path):
    """Its input is known only at the solution."""
    sim = network(tmp_path, "{from: nodes.mass.T}")
    assert len(sim.system.input_events()) == 0

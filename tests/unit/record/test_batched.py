"""Batched recording evaluations (hitecc.record.batched) record what the one-by-one path records."""

from pathlib import Path

import numpy as np
import pytest

from hitecc.record import batched
from hitecc.simulate import Simulation

NETWORKS = Path(__file__).resolve().parents[3] / "networks"


def _run(name, batched_outputs, overrides=None):
    sim = Simulation.from_file(NETWORKS / name, overrides)
    sim.batched_outputs = batched_outputs
    return sim, sim.run()


def _assert_same_records(one, many):
    assert one.names == many.names
    np.testing.assert_array_equal(one.times, many.times)
    scale = np.nanmax(np.abs(np.where(np.isfinite(one.data), one.data, np.nan)), axis=0, initial=0.0)
    scale = np.where(scale > 0, scale, 1.0)
    assert np.array_equal(np.isnan(one.data), np.isnan(many.data))
    diff = np.nan_to_num(np.abs(one.data - many.data)) / scale
    # the replica's kernels see more instances: an inner iteration may run a step more (last bits)
    assert diff.max(initial=0.0) < 1e-11, one.names[int(np.argmax(diff.max(axis=0)))]


@pytest.mark.parametrize("name", [
    "pi_heater.yaml",  # a PI's limit modes switch twice (events): buffers flush on the switch
    "pi_heater_sampled.yaml",  # sampled holds change between outputs
    "liner_radiation.yaml",  # a gas path with a nozzle and liner panels
    "heater_schedule.yaml",  # a schedule's breakpoints and an event
])
def test_batched_outputs_record_the_one_by_one_values(name):
    sim_one, one = _run(name, False)
    sim_many, many = _run(name, True)
    assert sim_one.batched_outputs_unavailable == "turned off"
    assert sim_many.batched_outputs_unavailable is None
    assert one.status == many.status == "ok"
    assert [text for _, text in one.events] == [text for _, text in many.events]
    _assert_same_records(one, many)
    assert one.monitors == many.monitors


def test_a_kernel_that_reads_the_time_keeps_the_one_by_one_path():
    sim = Simulation.from_file(NETWORKS / "fuel_thermal.yaml")
    reason = batched.unavailable(sim.system, 500)
    assert reason is not None and "liquid-tank" in reason


def test_few_output_times_keep_the_one_by_one_path():
    sim = Simulation.from_file(NETWORKS / "pi_heater.yaml")
    assert "output times" in batched.unavailable(sim.system, batched.MIN_OUTPUTS - 1)
    assert batched.unavailable(sim.system, batched.MIN_OUTPUTS) is None


def test_an_invalid_state_in_a_batch_stops_the_run_at_its_own_output_time(monkeypatch):
    """A state check that fails from some output time on: the batched run records the outputs up to
    that time, then stops with the one-by-one path's error (same time, same message)."""
    sim0 = Simulation.from_file(NETWORKS / "liquid_loop.yaml")
    group = next(g for g in sim0.layout.groups if g.kind == "node" and g.domain == "liquid")
    node_cls = group.cls
    one_ok = sim0.run()
    h_tank = one_ok["nodes.tank.h"]
    threshold = float(h_tank[0] + 0.6 * (h_tank[-1] - h_tank[0]))  # crossed in the run's second half

    def violations(self, v):
        return [(int(i), "is too warm for this test") for i in np.flatnonzero(v["h"] > threshold)]

    monkeypatch.setattr(node_cls, "needs_state_check", classmethod(lambda cls, g: True))
    monkeypatch.setattr(node_cls, "state_violations", violations)
    _, one = _run("liquid_loop.yaml", False)
    sim_many, many = _run("liquid_loop.yaml", True)
    assert sim_many.batched_outputs_unavailable is None
    assert one.status == many.status == "invalid-state"
    assert one.error == many.error and "too warm" in many.error
    assert 0.5 * len(one_ok.times) < len(many.times) < len(one_ok.times)
    _assert_same_records(one, many)


def test_copy_contexts_hold_each_output_times_schedule_values():
    """Each copy of a batch reads its own schedules: the recorded inputs are those at its time."""
    sim = Simulation.from_file(NETWORKS / "liquid_loop.yaml")
    sim.batched_outputs = True
    result = sim.run()
    valve = result["inputs.valve_cmd"]
    expected = np.interp(result.times, [0, 1, 3, 10], [1.0, 1.0, 0.6, 0.6])
    np.testing.assert_allclose(valve, expected, rtol=0, atol=1e-12)

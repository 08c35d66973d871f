"""Partial evaluations (hitecc.assembly.partial) and event values from the event groups alone
(System._component_events) give what full evaluations give, on every example network."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from hitecc.errors import DomainError
from hitecc.simulate import Simulation

NETWORKS = sorted((Path(__file__).resolve().parents[3] / "networks").glob("*.yaml"))


def _states(sim):
    """The initial state and a perturbed one with nonzero derivatives (two different points; no trim,
    which some networks need many evaluations for)."""
    system = sim.system
    y = system.initial_y.copy()
    yd = np.zeros(system.n)
    rng = np.random.default_rng(3)
    y1 = y + 1e-3 * system.scale * rng.uniform(-1.0, 1.0, system.n)
    y1 = np.clip(y1, system.lower + 1e-9 * system.scale, system.upper - 1e-9 * system.scale)
    yd1 = np.where(system.differential, 1e-2 * system.scale * rng.uniform(-1.0, 1.0, system.n), 0.0)
    states = []
    for t, yy, yyd in ((0.0, y, yd), (0.37, y1, yd1)):
        try:
            system.residual(t, yy, yyd)
        except DomainError:
            continue
        states.append((t, yy, yyd))
    if not states:
        pytest.skip("residual undefined at the initial state")
    return states


def _jacobians(system, partial, t, y, yd, use_yd):
    system.partial_jacobians = partial
    system.batched_jacobians = False  # (the replica's columns: tests/unit/assembly/test_replica.py)
    try:
        jy, jyd = system.jacobians(t, y, yd)
        jz = system.mixed_jacobian(t, y, yd, use_yd)
    finally:
        system.partial_jacobians = True
        system.batched_jacobians = True
    return jy, jyd, jz


@pytest.mark.parametrize("path", NETWORKS, ids=lambda p: p.stem)
def test_partial_jacobians_equal_full_ones(path):
    sim = Simulation.from_file(path)
    system = sim.system
    for t, y, yd in _states(sim):
        for use_yd in (system.differential, system.differential & system.freeze):
            full = _jacobians(system, False, t, y, yd, use_yd)
            part = _jacobians(system, True, t, y, yd, use_yd)
            for a, b in zip(full, part, strict=True):
                assert np.array_equal(a.indices, b.indices)
                # the same floating-point operations: equal to the last bit
                np.testing.assert_array_equal(a.data, b.data)


@pytest.mark.parametrize("path", NETWORKS, ids=lambda p: p.stem)
def test_event_values_from_event_groups_equal_full_evaluation(path):
    sim = Simulation.from_file(path)
    system = sim.system
    for t, y, yd in _states(sim):
        g = system._component_events(t, y, yd)
        full = system.evaluate(t, y, yd, want_events=True, want_outputs=False).events
        np.testing.assert_array_equal(g, full)


FUEL = [p for p in NETWORKS if p.stem in ("fuel_thermal", "fuel_thermal_h2")]


@pytest.mark.parametrize("path", FUEL, ids=lambda p: p.stem)
def test_a_jacobian_makes_one_table_call_for_all_its_columns(path, monkeypatch):
    """The liquid properties of every column's perturbed nodes come from one table call
    (`prefetch_properties`), and the Jacobians are those computed without it, to the last bit."""
    from hitecc.assembly.partial import PartialEvaluator
    from hitecc.library.liquid.real_fluids import TabulatedFluid

    sim = Simulation.from_file(path)
    system = sim.system
    t, y, yd = _states(sim)[-1]
    calls = []
    real = TabulatedFluid.properties

    def counted(self, p, h):
        # the node properties' calls; a pump's isentropic head makes its own small call per evaluation
        if not sys._getframe(1).f_code.co_filename.endswith("isentropic.py"):
            calls.append(len(p))
        return real(self, p, h)

    monkeypatch.setattr(TabulatedFluid, "properties", counted)
    batched = _jacobians(system, True, t, y, yd, system.differential)
    # per Jacobian at most one call for its base point and one for all its columns (dF/dyd moves no
    # state; the base points' properties may be memoised already)
    assert 2 <= len(calls) <= 4
    monkeypatch.setattr(PartialEvaluator, "prefetch", lambda *args: None)
    system.layout._liquid_props_batch = None
    calls.clear()
    plain = _jacobians(system, True, t, y, yd, system.differential)
    assert len(calls) > 10  # one per column moving a liquid state
    for a, b in zip(batched, plain, strict=True):
        np.testing.assert_array_equal(a.data, b.data)


@pytest.mark.parametrize("path", FUEL + [p for p in NETWORKS if p.stem in ("liquid_loop", "pi_heater")],
                         ids=lambda p: p.stem)
def test_restart_jacobians_from_the_mixed_jacobian(path):
    """The pair assembled from a consistent initialisation's mixed Jacobian equals `jacobians` at the
    same point, to the last bit (only the differential columns of dF/dy are evaluated anew)."""
    sim = Simulation.from_file(path)
    system = sim.system
    t, y, yd = _states(sim)[-1]
    assert system.restart_jacobians(t + 1.0, y, yd) is None  # no mixed Jacobian made there
    system.batched_jacobians = False  # (a replica's columns agree to rounding: test_replica.py)
    for partial in (True, False):
        system.partial_jacobians = partial
        try:
            system.mixed_jacobian(t, y, yd, system.differential)
            start = system.restart_jacobians(t, y, yd)
            plain = system.jacobians(t, y, yd)
        finally:
            system.partial_jacobians = True
        for a, b in zip(start, plain, strict=True):
            assert np.array_equal(a.indices, b.indices) and np.array_equal(a.indptr, b.indptr)
            np.testing.assert_array_equal(a.data, b.data)

"""Partial evaluations (hitecc.assembly.partial) and event values from the event groups alone
(System._component_events) give what full evaluations give, on every example network."""

from __future__ import annotations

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
    try:
        jy, jyd = system.jacobians(t, y, yd)
        jz = system.mixed_jacobian(t, y, yd, use_yd)
    finally:
        system.partial_jacobians = True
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
        system._last_events = None  # no cached evaluation at this point
        g = system._component_events(t, y, yd)
        full = system.evaluate(t, y, yd, want_events=True, want_outputs=False).events
        np.testing.assert_array_equal(g, full)
        system.residual(t, y, yd)  # now cached: the same values again
        np.testing.assert_array_equal(system._component_events(t, y, yd), full)

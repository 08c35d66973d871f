"""Batched Jacobians (hitecc.assembly.replica): a replica's copies evaluate as the network does at their
points, and the Jacobians from one replica evaluation match the colour-by-colour ones, on every
example network."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hitecc.assembly import replica as replica_module
from hitecc.assembly.replica import Replica, replicate
from hitecc.errors import DomainError
from hitecc.simulate import Simulation

NETWORKS = sorted((Path(__file__).resolve().parents[3] / "networks").glob("*.yaml"))


def _points(system, copies: int, seed: int = 5):
    """`copies` points near the initial state, each moved differently (rates nonzero)."""
    rng = np.random.default_rng(seed)
    y0 = system.initial_y
    Y = y0 + 1e-4 * system.scale * rng.uniform(-1.0, 1.0, (copies, system.n))
    Y = np.clip(Y, system.lower + 1e-9 * system.scale, system.upper - 1e-9 * system.scale)
    YD = np.where(system.differential, 1e-3 * system.scale * rng.uniform(-1.0, 1.0, (copies, system.n)), 0.0)
    return Y, YD


def _scaled(system, jac):
    return (jac.toarray() / system.residual_scale[:, None]) * system.scale[None, :]


def test_replicate_renames_components_ports_references_and_mode_conditions():
    net = Simulation.from_file(NETWORKS[0].parent / "heater_schedule.yaml").network
    out = replicate(net, 3)
    assert [s.name for s in out.nodes] == [f"{s.name}~{c}" for c in range(3) for s in net.nodes]
    assert len(out.elements) == 3 * len(net.elements)
    for spec in out.elements:
        copy = spec.name.rsplit("~", 1)[1]
        assert all(node.endswith(f"~{copy}") for node in spec.ports.values())
        for ref in spec.inputs.values():
            if ref.kind == "variable":
                assert f"~{copy}." in ref.name
    switches = out.modes["power"].switches
    assert [sw.when.lhs for sw in switches] == ["nodes.mass~0.T", "nodes.mass~1.T", "nodes.mass~2.T"]
    assert net.nodes[0].name.count("~") == 0  # the network itself is left as it was


@pytest.mark.parametrize("path", NETWORKS, ids=lambda p: p.stem)
def test_each_copy_evaluates_as_the_network_at_its_point(path):
    sim = Simulation.from_file(path)
    system = sim.system
    rep = Replica(system, 4)
    Y, YD = _points(system, 4)
    try:
        F = rep.residuals(0.25, Y, YD)
    except DomainError:
        pytest.skip("a perturbed point is out of domain")
    for c in range(4):
        expected = system.residual(0.25, Y[c], YD[c])
        # kernels compute instance by instance; an inner iteration that runs on for another copy moves
        # only the last bits
        np.testing.assert_allclose(F[c] / system.residual_scale, expected / system.residual_scale,
                                   rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("path", NETWORKS, ids=lambda p: p.stem)
def test_batched_jacobians_match_the_colour_by_colour_ones(path):
    sim = Simulation.from_file(path)
    system = sim.system
    Y, YD = _points(system, 1, seed=11)
    t, y, yd = 0.3, Y[0], YD[0]
    try:
        system.residual(t, y, yd)
    except DomainError:
        pytest.skip("the point is out of domain")
    if system._batched() is None:  # a fully analytic Jacobian: nothing to batch
        assert "finite-difference colour" in system.batched_unavailable, system.batched_unavailable
        assert system.fd_full.n_colours + system.fd_diff.n_colours < replica_module.MIN_COLOURS
        return
    batched = (*system.jacobians(t, y, yd), system.mixed_jacobian(t, y, yd, system.differential))
    system.batched_jacobians = False
    plain = (*system.jacobians(t, y, yd), system.mixed_jacobian(t, y, yd, system.differential))
    for a, b in zip(batched, plain, strict=True):
        assert np.array_equal(a.indices, b.indices) and np.array_equal(a.indptr, b.indptr)
        A, B = _scaled(system, a), _scaled(system, b)
        # two finite-difference approximations with the same steps: they differ by the kernels' rounding
        # (and the analytic blocks' entries, measured here)
        assert np.max(np.abs(A - B), initial=0.0) <= 1e-6 * max(np.max(np.abs(B), initial=0.0), 1.0)


def test_switched_modes_are_copied_to_the_replica():
    sim = Simulation.from_file(NETWORKS[0].parent / "valve_stop.yaml")
    system = sim.system
    switched = [g for g in system.layout.groups if len(g.cls.modes) > 1]
    assert switched
    rep = Replica(system, 3)
    Y, YD = _points(system, 3)
    for g in switched:
        g.mode[:] = len(g.cls.modes) - 1  # another mode than the initial one
    F = rep.residuals(0.0, Y, YD)
    for c in range(3):
        np.testing.assert_allclose(F[c], system.residual(0.0, Y[c], YD[c]), rtol=1e-12, atol=1e-12)


def test_a_replica_too_large_is_not_built(monkeypatch):
    monkeypatch.setattr(replica_module, "MAX_REPLICA_UNKNOWNS", 10)
    system = Simulation.from_file(NETWORKS[0].parent / "turbojet.yaml").system
    assert system._batched() is None
    assert "copies" in system.batched_unavailable


def test_a_point_out_of_domain_falls_back_to_colour_by_colour(monkeypatch):
    system = Simulation.from_file(NETWORKS[0].parent / "pi_heater.yaml").system
    y, yd = system.initial_y.copy(), np.zeros(system.n)
    assert system._batched() is not None

    def out_of_domain(self, t, Y, YD):
        raise DomainError("a column's point is out of domain")

    monkeypatch.setattr(Replica, "residuals", out_of_domain)
    fallback = system.jacobians(0.0, y, yd)
    system.batched_jacobians = False
    plain = system.jacobians(0.0, y, yd)
    for a, b in zip(fallback, plain, strict=True):
        np.testing.assert_array_equal(a.data, b.data)

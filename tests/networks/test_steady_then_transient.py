"""Trim, then transient, on networks/liquid_loop.yaml with the valve held open.

The trimmed point must satisfy the equations to the Newton tolerance, and a transient
started from it must not jump. liquid_loop's tank is frozen in trim because it has no
steady state: the pump's shaft work heats the water, and the rigid, closed tank's
pressure rises with it (dp/dt = beta alpha / cp dh/dt, about 364 Pa/s, 1.8e-3 of
p over 1 s). So "the pressures stay at their trimmed values" is checked two ways:
  * as is: every pressure follows the independent drift of the heated tank
    (scipy solve_ivp of the tank energy balance with the loop re-solved by
    scipy.optimize.root at every right-hand side evaluation), to 1e-8;
  * with the tank turned into a 2 bar / 300 K boundary, so the network has a true
    steady state: every pressure stays at its trimmed value to 1e-8 over 1 s.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from hitecc.simulate import Simulation

HELD_OPEN = ["elements.valve.position=1.0", "solver.t_end=1 s"]
TANK_AS_BOUNDARY = ["nodes.tank.model=liquid-boundary", "nodes.tank.storage=null", "nodes.tank.trim=null",
                    "nodes.tank.init=null", "nodes.tank.boundary={p: 2 bar, T: 300 K}"]
PRESSURES = ("nodes.tank.p", "nodes.n1.p", "nodes.n2.p", "nodes.n3.p")
TANK_VOLUME = 2.0


def test_trim_residual_below_newton_tolerance(networks_dir):
    sim = Simulation.from_file(networks_dir / "liquid_loop.yaml")
    y, yd = sim.trim()
    F = sim.system.residual(0.0, y, yd)
    tol = sim.network.solver.newton_tol
    assert tol == pytest.approx(1e-9)  # the default
    assert np.max(np.abs(F) / sim.system.residual_scale) < tol


def test_trim_drift_of_the_frozen_tank(networks_dir, liquid_loop):
    """The frozen tank's solved drift is the closed-form heating rate; everything else is steady."""
    from hitecc.library.liquid.fluids import FLUIDS

    water = FLUIDS["water"]
    sim = Simulation.from_file(networks_dir / "liquid_loop.yaml", overrides=HELD_OPEN)
    y, yd = sim.trim()
    names = sim.layout.unknown_names
    drift = dict(zip(names, yd, strict=True))
    ref = liquid_loop.solve(2e5, liquid_loop.h_from_T(300.0), 1.0)
    k_ph = water.beta * water.alpha / water.cp
    dh_dt = ref["shaft_power"] / (TANK_VOLUME * (ref["rho_t"] - k_ph))
    assert drift["nodes.tank.h"] == pytest.approx(dh_dt, rel=1e-8)
    assert drift["nodes.tank.p"] == pytest.approx(k_ph * dh_dt, rel=1e-8)
    # the algebraic unknowns follow the tank: their rates are the derivative of the independent
    # steady solution along the tank's drift (central difference of two root solves)
    dt = 1e-3
    dp_dt = k_ph * dh_dt
    h_t = liquid_loop.h_from_T(300.0)
    hi = liquid_loop.solve(2e5 + dp_dt * dt, h_t + dh_dt * dt, 1.0)
    lo = liquid_loop.solve(2e5 - dp_dt * dt, h_t - dh_dt * dt, 1.0)
    for name, key in (("nodes.n1.p", "p1"), ("nodes.n2.p", "p2"), ("nodes.n3.p", "p3"), ("elements.pump.m_dot", "m")):
        assert drift[name] == pytest.approx((hi[key] - lo[key]) / (2 * dt), rel=1e-3, abs=1e-9), name


def tank_rhs(liquid_loop, water):
    k_ph = water.beta * water.alpha / water.cp

    def rhs(t, z):
        p, h = z
        s = liquid_loop.solve(p, h, 1.0)
        dh = s["shaft_power"] / (TANK_VOLUME * (liquid_loop.rho(p, h) - k_ph))
        return [k_ph * dh, dh]

    return rhs


def test_transient_from_trim_follows_the_tank_heating(networks_dir, tmp_path, liquid_loop):
    from hitecc.library.liquid.fluids import FLUIDS

    sim = Simulation.from_file(networks_dir / "liquid_loop.yaml", overrides=HELD_OPEN)
    r = sim.run(rrd=tmp_path / "held_open.rrd")
    assert r.status == "ok", r.error
    assert r.times[-1] == pytest.approx(1.0)
    assert np.all(r["elements.valve.opening"] == pytest.approx(1.0, abs=1e-15))
    sol = solve_ivp(tank_rhs(liquid_loop, FLUIDS["water"]), (0.0, 1.0), [2e5, liquid_loop.h_from_T(300.0)],
                    t_eval=r.times, method="DOP853", rtol=1e-12, atol=[1e-8, 1e-10])
    assert sol.success
    np.testing.assert_allclose(r["nodes.tank.p"], sol.y[0], rtol=1e-8)
    np.testing.assert_allclose(r["nodes.tank.h"], sol.y[1], rtol=1e-8)
    for k in range(len(r.times)):
        ref = liquid_loop.solve(sol.y[0][k], sol.y[1][k], 1.0)
        for name, key in zip(PRESSURES[1:], ("p1", "p2", "p3"), strict=True):
            assert r[name][k] == pytest.approx(ref[key], rel=1e-8), (name, r.times[k])
        assert r["elements.pump.m_dot"][k] == pytest.approx(ref["m"], rel=1e-8)
    # the drift is real physics, not noise: about 1.8e-3 of the tank pressure in 1 s
    assert r["nodes.tank.p"][-1] / r["nodes.tank.p"][0] - 1.0 == pytest.approx(1.82e-3, rel=0.01)


def test_truly_steady_network_stays_at_trim(networks_dir, tmp_path):
    sim = Simulation.from_file(networks_dir / "liquid_loop.yaml", overrides=TANK_AS_BOUNDARY + HELD_OPEN)
    y, yd = sim.trim()
    assert np.max(np.abs(sim.system.residual(0.0, y, yd)) / sim.system.residual_scale) < 1e-9
    trimmed = dict(zip(sim.layout.unknown_names, y, strict=True))
    r = sim.run(rrd=tmp_path / "steady.rrd")
    assert r.status == "ok", r.error
    assert r.times[-1] == pytest.approx(1.0) and len(r.times) == 21
    for name in PRESSURES + ("elements.pump.m_dot", "nodes.n3.h"):
        np.testing.assert_allclose(r[name], trimmed[name], rtol=1e-8, err_msg=name)

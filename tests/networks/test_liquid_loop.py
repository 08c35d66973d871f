"""networks/liquid_loop.yaml against an independent scipy.optimize.root solve of the loop.

The reference equations (pump head curve, Darcy-Weisbach pipes with Churchill
friction from `fluids`, equal-percentage valve, linearised water density, pump
enthalpy rise) are written out in tests/networks/conftest.py (`LiquidLoop`).
"""

from __future__ import annotations

import numpy as np
import pytest

from hitecc.simulate import Simulation

PRESSURES = {"nodes.n1.p": "p1", "nodes.n2.p": "p2", "nodes.n3.p": "p3"}
FLOWS = ("elements.pump.m_dot", "elements.pipe1.m_dot", "elements.valve.m_dot", "elements.pipe2.m_dot")


@pytest.fixture(scope="module")
def trimmed(networks_dir):
    sim = Simulation.from_file(networks_dir / "liquid_loop.yaml")
    y, yd = sim.trim()
    return sim, dict(zip(sim.layout.unknown_names, y, strict=True))


def test_trim_matches_independent_root_solve(trimmed, liquid_loop):
    sim, y = trimmed
    # the tank is frozen at its initial state: 2 bar, 300 K
    h_tank = liquid_loop.h_from_T(300.0)
    assert y["nodes.tank.p"] == pytest.approx(2e5, rel=1e-14)
    assert y["nodes.tank.h"] == pytest.approx(h_tank, rel=1e-12)
    ref = liquid_loop.solve(2e5, h_tank, 1.0)
    for name in FLOWS:
        assert y[name] == pytest.approx(ref["m"], rel=1e-8), name
    for name, key in PRESSURES.items():
        assert y[name] == pytest.approx(ref[key], rel=1e-8), name
    for node in ("n1", "n2", "n3"):
        assert y[f"nodes.{node}.h"] == pytest.approx(ref["h_hot"], rel=1e-8)


def test_pump_enthalpy_rise(trimmed, liquid_loop):
    sim, y = trimmed
    dp_pump = y["nodes.n1.p"] - y["nodes.tank.p"]
    rho_in = liquid_loop.rho(y["nodes.tank.p"], y["nodes.tank.h"])
    expected = dp_pump / (rho_in * liquid_loop.ETA)
    rise = y["nodes.n1.h"] - y["nodes.tank.h"]
    assert rise == pytest.approx(expected, rel=1e-8)
    # about 0.1 K of heating through the pump (not a vanishing term)
    from hitecc.library.liquid.fluids import FLUIDS

    assert 0.05 < rise / FLUIDS["water"].cp < 0.2


@pytest.fixture(scope="module")
def transient(networks_dir, tmp_path_factory):
    sim = Simulation.from_file(networks_dir / "liquid_loop.yaml")
    result = sim.run(rrd=tmp_path_factory.mktemp("loop") / "liquid_loop.rrd")
    assert result.status == "ok", result.error
    return result


def test_transient_final_state_matches_root_solve_at_position_0p6(transient, liquid_loop):
    r = transient
    assert r.times[-1] == pytest.approx(5.0, abs=1e-12)
    assert r.final["inputs.valve_cmd"] == pytest.approx(0.6, abs=1e-15)
    # the loop is quasi-steady: given the (integrated) tank state, the junctions obey the
    # steady loop equations with the valve at 0.6
    ref = liquid_loop.solve(r.final["nodes.tank.p"], r.final["nodes.tank.h"], 0.6)
    for name in FLOWS:
        assert r.final[name] == pytest.approx(ref["m"], rel=1e-4), name
    for name, key in PRESSURES.items():
        assert r.final[name] == pytest.approx(ref[key], rel=1e-4), name
    # and the valve closing really moved the operating point (not a trivially unchanged state)
    ref_open = liquid_loop.solve(2e5, liquid_loop.h_from_T(300.0), 1.0)
    assert r.final["elements.pump.m_dot"] < 0.7 * ref_open["m"]


def test_transient_tracks_quasi_steady_loop_at_every_output(transient, liquid_loop):
    r = transient
    worst = 0.0
    guess = None
    for k, t in enumerate(r.times):
        # the valve command table: 1.0 until 1 s, linear to 0.6 at 3 s, then 0.6
        x = float(np.interp(t, [0.0, 1.0, 3.0, 10.0], [1.0, 1.0, 0.6, 0.6]))
        assert r["inputs.valve_cmd"][k] == pytest.approx(x, abs=1e-12)
        kw = {} if guess is None else {"guess": guess}
        ref = liquid_loop.solve(r["nodes.tank.p"][k], r["nodes.tank.h"][k], x, **kw)
        guess = (ref["m"], ref["p1"], ref["p2"], ref["p3"])
        worst = max(worst, abs(r["elements.valve.m_dot"][k] / ref["m"] - 1.0),
                    *(abs(r[name][k] / ref[key] - 1.0) for name, key in PRESSURES.items()))
    assert worst < 1e-4


def test_tank_heats_at_the_shaft_power(transient, liquid_loop):
    """Energy balance of the frozen-in-trim tank: all shaft work ends up in the water.

    Rigid tank, constant mass: rho V dh/dt - V dp/dt = P_shaft and drho = 0, i.e.
    dp/dt = beta alpha / cp dh/dt. The shaft power comes from the independent loop solve at
    each recorded tank state (and must equal the recorded one); dh/dt is integrated with the
    trapezoidal rule over the 0.05 s outputs (measured agreement 9e-6 of the rise).
    """
    r = transient
    w = liquid_loop
    from hitecc.library.liquid.fluids import FLUIDS

    water = FLUIDS["water"]
    vol = 2.0
    power = r["elements.pump.shaft_power"]
    # shaft power from the independent loop solve at the recorded tank states
    p_ref = np.array([w.solve(p, h, float(np.interp(t, [0, 1, 3, 10], [1, 1, 0.6, 0.6])))["shaft_power"]
                      for t, p, h in zip(r.times, r["nodes.tank.p"], r["nodes.tank.h"], strict=True)])
    np.testing.assert_allclose(power, p_ref, rtol=1e-4)
    rho = w.rho(r["nodes.tank.p"], r["nodes.tank.h"])
    k_ph = water.beta * water.alpha / water.cp  # dp/dh at constant density
    dh_dt = p_ref / (vol * (rho - k_ph))
    h_expected = r["nodes.tank.h"][0] + np.concatenate(
        [[0.0], np.cumsum(0.5 * (dh_dt[1:] + dh_dt[:-1]) * np.diff(r.times))])
    rise = h_expected - r["nodes.tank.h"][0]
    np.testing.assert_allclose(r["nodes.tank.h"] - r["nodes.tank.h"][0], rise, rtol=1e-4, atol=1e-4 * rise[-1])
    np.testing.assert_allclose(r["nodes.tank.p"] - 2e5, k_ph * rise, rtol=1e-4, atol=1e-4 * k_ph * rise[-1])

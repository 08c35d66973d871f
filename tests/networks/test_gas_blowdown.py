"""networks/gas_blowdown.yaml: adiabatic vessel blowdown through an isentropic orifice.

Choked phase (closed form): with c = Cd A sqrt(g R T0) (2/(g+1))^((g+1)/(2(g-1))) / V,
    p/p0 = [1 + (g-1)/2 c t]^(-2g/(g-1)),   T/T0 = (p/p0)^((g-1)/g).
Subsonic phase: the same adiabatic-vessel ODE with the isentropic orifice law,
integrated by scipy's Radau from the closed-form state at the unchoking instant.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp, trapezoid

from hitecc.simulate import Simulation

G, R = 1.4, 287.05  # dry air defaults of the gas nodes
P0, T0, V = 10e5, 300.0, 0.1
P_AMB = 1e5
CD, AREA = 1.0, 1e-4
PR_CRIT = (2.0 / (G + 1.0)) ** (G / (G - 1.0))  # 0.5283
C = CD * AREA * np.sqrt(G * R * T0) * (2.0 / (G + 1.0)) ** ((G + 1.0) / (2.0 * (G - 1.0))) / V


def choked_p(t):
    return P0 * (1.0 + 0.5 * (G - 1.0) * C * t) ** (-2.0 * G / (G - 1.0))


T_UNCHOKE = ((P_AMB / PR_CRIT / P0) ** (-(G - 1.0) / (2.0 * G)) - 1.0) / (0.5 * (G - 1.0) * C)


def vessel_rhs(t, z):
    """Rigid adiabatic vessel: V/(g-1) dp/dt = -m cp T; d(pV/(RT))/dt = -m."""
    p, T = z
    pr = min(P_AMB / p, 1.0)
    pr = max(pr, PR_CRIT)
    psi_sq = 2.0 * G / (G - 1.0) * (pr ** (2.0 / G) - pr ** ((G + 1.0) / G))
    m = CD * AREA * p / np.sqrt(R * T) * np.sqrt(max(psi_sq, 0.0))
    cp = G * R / (G - 1.0)
    dp = -(G - 1.0) / V * m * cp * T
    dT = T / p * dp + m * R * T * T / (p * V)
    return [dp, dT]


@pytest.fixture(scope="module")
def result(networks_dir, tmp_path_factory):
    sim = Simulation.from_file(networks_dir / "gas_blowdown.yaml")
    r = sim.run(rrd=tmp_path_factory.mktemp("gas") / "blowdown.rrd")
    assert r.status == "ok", r.error
    return r


def test_reference_is_self_consistent():
    # the closed form solves the same ODE while choked
    sol = solve_ivp(vessel_rhs, (0.0, T_UNCHOKE), [P0, T0], method="Radau", rtol=1e-12, atol=[1e-6, 1e-10])
    assert sol.y[0, -1] == pytest.approx(choked_p(T_UNCHOKE), rel=1e-8)
    assert 6.5 < T_UNCHOKE < 7.0  # "near t = 6.7 s" (network comment)


def test_choked_phase_closed_form(result):
    r = result
    p, T = r["nodes.vessel.p"], r["nodes.vessel.T"]
    choked = p / P_AMB > 1.0 / PR_CRIT
    assert choked.sum() > 100  # 0.05 s outputs over ~6.7 s
    # the element's own flag agrees with the pressure ratio (away from the switching sample)
    far = np.abs(r.times - T_UNCHOKE) > 0.1
    assert np.all(r["elements.throat.choked"][choked & far] == 1.0)
    assert np.all(r["elements.throat.choked"][~choked & far] == 0.0)
    p_ex = choked_p(r.times[choked])
    err_p = np.max(np.abs(p[choked] / p_ex - 1.0))
    assert err_p < 1e-4
    err_T = np.max(np.abs(T[choked] / (T0 * (p[choked] / P0) ** ((G - 1.0) / G)) - 1.0))
    assert err_T < 1e-5
    # the flow is the choked mass flow of the current vessel state
    psi_crit = np.sqrt(G) * (2.0 / (G + 1.0)) ** ((G + 1.0) / (2.0 * (G - 1.0)))
    m_ex = CD * AREA * p[choked] / np.sqrt(R * T[choked]) * psi_crit
    np.testing.assert_allclose(r["elements.throat.m_dot"][choked], m_ex, rtol=1e-4)


def test_subsonic_phase_against_solve_ivp(result):
    r = result
    p_u = choked_p(T_UNCHOKE)
    T_u = T0 * (p_u / P0) ** ((G - 1.0) / G)
    sel = (r.times > T_UNCHOKE) & (r["nodes.vessel.p"] / P_AMB >= 1.01)
    assert sel.sum() > 20
    sol = solve_ivp(vessel_rhs, (T_UNCHOKE, r.times[sel][-1]), [p_u, T_u], method="Radau",
                    t_eval=r.times[sel], rtol=1e-11, atol=[1e-6, 1e-9])
    assert sol.success
    err_p = np.max(np.abs(r["nodes.vessel.p"][sel] / sol.y[0] - 1.0))
    err_T = np.max(np.abs(r["nodes.vessel.T"][sel] / sol.y[1] - 1.0))
    assert err_p < 1e-3
    assert err_T < 1e-3
    # the gauge pressure is the sensitive quantity near equalisation: it is right to 1e-3 too
    gauge = np.abs((r["nodes.vessel.p"][sel] - sol.y[0]) / (sol.y[0] - P_AMB))
    assert np.max(gauge) < 1e-3


def test_equalises_to_ambient_isentropically_and_balances_mass(result):
    r = result
    assert r.final["nodes.vessel.p"] == pytest.approx(P_AMB, rel=1e-6)
    # isentropic expansion of what remains: T_end = T0 (p_amb/p0)^((g-1)/g)
    assert r.final["nodes.vessel.T"] == pytest.approx(T0 * (P_AMB / P0) ** ((G - 1.0) / G), rel=1e-4)
    # mass balance: initial mass - final mass = integral of the recorded outflow
    m0 = P0 * V / (R * T0)
    m_end = r.final["nodes.vessel.p"] * V / (R * r.final["nodes.vessel.T"])
    assert trapezoid(r["elements.throat.m_dot"], r.times) == pytest.approx(m0 - m_end, rel=1e-4)

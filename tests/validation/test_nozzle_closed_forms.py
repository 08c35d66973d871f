"""Quasi-1-D nozzle flow (library/engine/area_mach.py, normal_shock.py, nozzle_flow.py) against the
perfect-gas closed forms, solved independently here with scipy's brentq on the textbook relations
(Anderson, Modern Compressible Flow, 3rd ed., ch. 3 and 5; NACA Report 1135):

    A/A* = (1/M) [2/(g+1) (1 + (g-1)/2 M^2)]^((g+1)/(2(g-1)))                        (5.20)
    m* = A8 Pt / sqrt(R Tt) sqrt(g) (2/(g+1))^((g+1)/(2(g-1)))                       (5.21)
    M2^2 = (1 + (g-1)/2 M1^2) / (g M1^2 - (g-1)/2),  p2/p1 = 1 + 2g/(g+1) (M1^2 - 1)   (3.51, 3.57)
    rho2/rho1 = (g+1) M1^2 / (2 + (g-1) M1^2),  T2/T1 = (p2/p1) / (rho2/rho1)          (3.53, 3.59)
    pt2/pt1 = (rho2/rho1)^(g/(g-1)) (p2/p1)^(-1/(g-1))                                  (NACA 1135 eq. 99)
    V9 = sqrt(2 cp Tt (1 - (p9/Pt)^((g-1)/g)))
    shock in the nozzle: pe Ae / (pt1 A*) = (pe/pte) (Ae/Ae*) (pte/pt1) gives Me in closed form,
    Me^2 = -1/(g-1) + sqrt(1/(g-1)^2 + 2/(g-1) (2/(g+1))^((g+1)/(g-1)) (pt1 A*/(pe Ae))^2)   (5.28)
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from hitecc.library.engine.area_mach import area_ratio_mach
from hitecc.library.engine.normal_shock import normal_shock
from hitecc.library.engine.nozzle_flow import (
    OVER_EXPANDED,
    SHOCK_INSIDE,
    UNCHOKED,
    UNDER_EXPANDED,
    flap_pressure,
    nozzle_operation,
)
from hitecc.library.gas.thermo import get_gas_model

GAMMAS = [1.4, 1.3]
CP = {1.4: 1004.5, 1.3: 1148.0}
PT, TT, A8 = 3.0e5, 1500.0, 0.1


def gas_of(g):
    return get_gas_model("perfect", cp=CP[g], gamma=g)


def R_of(g):
    return CP[g] * (g - 1.0) / g


def area_ratio(M, g):
    return (1.0 / M) * (2.0 / (g + 1.0) * (1.0 + 0.5 * (g - 1.0) * M * M)) ** ((g + 1.0) / (2.0 * (g - 1.0)))


def p_over_pt(M, g):
    return (1.0 + 0.5 * (g - 1.0) * M * M) ** (-g / (g - 1.0))


def mach_of_area(ar, g, supersonic):
    if ar == 1.0:
        return 1.0
    f = lambda M: area_ratio(M, g) - ar  # noqa: E731
    return brentq(f, 1.0, 50.0, xtol=1e-15, rtol=1e-15) if supersonic else brentq(f, 1e-9, 1.0, xtol=1e-15, rtol=1e-15)


def shock_closed(M1, g):
    m2 = M1 * M1
    M2 = np.sqrt((1.0 + 0.5 * (g - 1.0) * m2) / (g * m2 - 0.5 * (g - 1.0)))
    p_ratio = 1.0 + 2.0 * g / (g + 1.0) * (m2 - 1.0)
    rho_ratio = (g + 1.0) * m2 / (2.0 + (g - 1.0) * m2)
    pt_ratio = rho_ratio ** (g / (g - 1.0)) * p_ratio ** (-1.0 / (g - 1.0))
    return M2, p_ratio, p_ratio / rho_ratio, pt_ratio


def choked_flow(A, g):
    return A * PT / np.sqrt(R_of(g) * TT) * np.sqrt(g) * (2.0 / (g + 1.0)) ** ((g + 1.0) / (2.0 * (g - 1.0)))


# --- area-Mach relation


@pytest.mark.parametrize("g", GAMMAS)
@pytest.mark.parametrize("M", [0.05, 0.2, 0.5, 0.8, 0.95, 0.999, 1.001, 1.05, 1.5, 2.0, 3.0, 5.0, 8.0])
def test_area_ratio_mach_closed_form(g, M):
    ar = area_ratio(M, g)
    branch = "subsonic" if M < 1 else "supersonic"
    got = area_ratio_mach(gas_of(g), TT, PT, ar, 0.0, branch)
    # near M = 1, A/A* - 1 ~ (M - 1)^2: round-off eps in A/A* moves M by ~sqrt(eps / (A/A*)'')
    assert got == pytest.approx(M, rel=1e-10 if abs(M - 1.0) > 0.01 else 1e-8)
    # at low M the static T is parametrised within (1 - T/Tt) ~ M^2 of Tt: V^2 = 2 cp (Tt - T) keeps
    # ~1e-16 / M^2 relative precision
    assert area_ratio(got, g) == pytest.approx(ar, rel=1e-13 if M > 0.1 else 1e-12)


def test_area_ratio_one_is_sonic():
    assert area_ratio_mach(gas_of(1.4), TT, PT, 1.0, 0.0, "subsonic") == pytest.approx(1.0, rel=1e-14)
    assert area_ratio_mach(gas_of(1.4), TT, PT, 1.0, 0.0, "supersonic") == pytest.approx(1.0, rel=1e-14)


# --- normal shock


@pytest.mark.parametrize("g", GAMMAS)
def test_normal_shock_closed_forms(g):
    M1 = np.array([1.0001, 1.01, 1.1, 1.3, 1.5, 2.0, 2.5, 3.0, 4.0, 6.0, 10.0])
    T1, p1 = 400.0, 5.0e4
    jump = normal_shock(gas_of(g), T1, p1, M1)
    M2, p_ratio, T_ratio, pt_ratio = shock_closed(M1, g)
    tol = 1e-10
    assert np.allclose(jump.M2, M2, rtol=tol, atol=0)
    assert np.allclose(jump.p2 / p1, p_ratio, rtol=tol, atol=0)
    assert np.allclose(jump.T2 / T1, T_ratio, rtol=tol, atol=0)
    assert np.allclose(jump.pt_ratio, pt_ratio, rtol=tol, atol=0)


def test_normal_shock_table_values():
    """NACA 1135 normal-shock table, gamma 1.4, M1 = 2: M2 0.57735, p2/p1 4.5000, T2/T1 1.6875, pt2/pt1 0.72087."""
    jump = normal_shock(gas_of(1.4), 300.0, 1e5, 2.0)
    assert jump.M2 == pytest.approx(0.57735, abs=5e-6)
    assert jump.p2 / 1e5 == pytest.approx(4.5, rel=1e-12)
    assert jump.T2 / 300.0 == pytest.approx(1.6875, rel=1e-12)
    assert jump.pt_ratio == pytest.approx(0.72087, abs=5e-6)


def test_no_shock_in_subsonic_flow():
    jump = normal_shock(gas_of(1.4), 300.0, 1e5, np.array([0.3, 1.0]))
    assert np.array_equal(jump.M2, [0.3, 1.0]) and np.array_equal(jump.p2, [1e5, 1e5])
    assert np.array_equal(jump.pt_ratio, [1.0, 1.0])


# --- nozzle regimes


def boundaries_closed(ar, g):
    M_sub, M_sup = mach_of_area(ar, g, False), mach_of_area(ar, g, True)
    p_sub, p_sup = p_over_pt(M_sub, g), p_over_pt(M_sup, g)
    p_shock = p_sup * shock_closed(M_sup, g)[1]
    return 1.0 / p_sub, 1.0 / p_shock, 1.0 / p_sup, M_sup


@pytest.mark.parametrize("g", GAMMAS)
@pytest.mark.parametrize("ar", [1.0, 1.2, 2.0, 3.5])
def test_regime_boundaries(g, ar):
    npr_choke, npr_shock, npr_design, _ = boundaries_closed(ar, g)
    op = nozzle_operation(gas_of(g), PT, TT, 0.0, A8, ar * A8, PT / 2.0)
    assert op.npr_choke == pytest.approx(npr_choke, rel=1e-11)
    assert op.npr_shock_at_exit == pytest.approx(npr_shock, rel=1e-11)
    assert op.npr_design == pytest.approx(npr_design, rel=1e-11)
    if ar == 2.0 and g == 1.4:  # Anderson's classic A_e/A* = 2 nozzle: M_e 0.3059 and 2.197
        assert 1.0 / op.npr_choke == pytest.approx(0.9372, abs=1e-4)
        assert 1.0 / op.npr_design == pytest.approx(0.09393, abs=1e-5)


@pytest.mark.parametrize("g", GAMMAS)
@pytest.mark.parametrize("npr", [1.001, 1.01, 1.03])
def test_unchoked(g, npr):
    ar = 2.0
    p0 = PT / npr
    op = nozzle_operation(gas_of(g), PT, TT, 0.0, A8, ar * A8, p0)
    assert op.regime == UNCHOKED
    M9 = np.sqrt(2.0 / (g - 1.0) * (npr ** ((g - 1.0) / g) - 1.0))
    T9 = TT / (1.0 + 0.5 * (g - 1.0) * M9 * M9)
    V9 = M9 * np.sqrt(g * R_of(g) * T9)
    m = ar * A8 * p0 / (R_of(g) * T9) * V9
    assert op.p_exit == p0
    assert op.mach_exit == pytest.approx(M9, rel=1e-9)
    assert op.m_dot == pytest.approx(m, rel=1e-9)
    M8 = mach_of_area(area_ratio(M9, g) / ar, g, False)  # A8/A* = (A9/A*) (A8/A9)
    assert op.mach_throat == pytest.approx(M8, rel=1e-8)
    assert op.thrust_gross == pytest.approx(m * V9, rel=1e-9)  # p9 = p0


@pytest.mark.parametrize("g", GAMMAS)
@pytest.mark.parametrize("ar", [1.5, 2.5])
@pytest.mark.parametrize("where", [1e-6, 0.05, 0.3, 0.6, 0.95, 0.999999])
def test_shock_position(g, ar, where):
    """Back pressure between the two shock boundaries: the shock area from Anderson's eq. 5.28 route."""
    npr_choke, npr_shock, _, _ = boundaries_closed(ar, g)
    npr = npr_choke + where * (npr_shock - npr_choke)
    p0 = PT / npr
    op = nozzle_operation(gas_of(g), PT, TT, 0.0, A8, ar * A8, p0)
    assert op.regime == SHOCK_INSIDE
    # exit: pe Ae / (pt1 A*) known (A* = A8) -> Me in closed form
    c = PT * A8 / (p0 * ar * A8)
    sonic_term = (2.0 / (g + 1.0)) ** ((g + 1.0) / (g - 1.0))
    Me2 = -1.0 / (g - 1.0) + np.sqrt(1.0 / (g - 1.0) ** 2 + 2.0 / (g - 1.0) * sonic_term * c * c)
    Me = np.sqrt(Me2)
    pte = p0 / p_over_pt(Me, g)
    M1 = brentq(lambda M: shock_closed(M, g)[3] - pte / PT, 1.0 + 1e-12, 50.0, xtol=1e-15, rtol=1e-15)
    As = area_ratio(M1, g)
    assert op.mach_exit == pytest.approx(Me, rel=1e-10)
    assert op.pt_exit == pytest.approx(pte, rel=1e-11)
    assert op.shock_area_ratio == pytest.approx(As, rel=1e-10)
    assert op.shock_p_upstream == pytest.approx(PT * p_over_pt(M1, g), rel=1e-10)
    assert op.m_dot == pytest.approx(choked_flow(A8, g), rel=1e-12)
    T9 = TT / (1.0 + 0.5 * (g - 1.0) * Me2)
    V9 = Me * np.sqrt(g * R_of(g) * T9)
    assert op.thrust_gross == pytest.approx(choked_flow(A8, g) * V9, rel=1e-10)


@pytest.mark.parametrize("g", GAMMAS)
@pytest.mark.parametrize("ar", [1.0, 1.8, 4.0])
def test_supersonic_exit_and_choked_flow(g, ar):
    _, npr_shock, npr_design, M_sup = boundaries_closed(ar, g)
    gas = gas_of(g)
    for npr, regime in [(0.5 * (npr_shock + npr_design), OVER_EXPANDED), (1.5 * npr_design, UNDER_EXPANDED)]:
        if ar == 1.0 and regime == OVER_EXPANDED:
            continue  # a convergent nozzle has no over-expanded range
        p0 = PT / npr
        op = nozzle_operation(gas, PT, TT, 0.0, A8, ar * A8, p0)
        assert op.regime == regime
        m = choked_flow(A8, g)
        assert op.m_dot == pytest.approx(m, rel=1e-12)
        p9 = PT * p_over_pt(M_sup, g)
        V9 = np.sqrt(2.0 * CP[g] * TT * (1.0 - (p9 / PT) ** ((g - 1.0) / g)))
        assert op.mach_exit == pytest.approx(M_sup, rel=1e-10)
        assert op.p_exit == pytest.approx(p9, rel=1e-10)
        assert op.V_exit == pytest.approx(V9, rel=1e-10)
        assert op.thrust_gross == pytest.approx(m * V9 + (p9 - p0) * ar * A8, rel=1e-10)


@pytest.mark.parametrize("g", GAMMAS)
@pytest.mark.parametrize("ar", [1.0, 1.3, 2.0, 3.0])
def test_ideally_expanded_velocity(g, ar):
    _, _, npr_design, _ = boundaries_closed(ar, g)
    p0 = PT / npr_design
    op = nozzle_operation(gas_of(g), PT, TT, 0.0, A8, ar * A8, p0)
    V9 = np.sqrt(2.0 * CP[g] * TT * (1.0 - (p0 / PT) ** ((g - 1.0) / g)))
    assert op.p_exit == pytest.approx(p0, rel=1e-10)
    assert op.V_exit == pytest.approx(V9, rel=1e-10)
    assert op.thrust_gross == pytest.approx(choked_flow(A8, g) * V9, rel=1e-9)


@pytest.mark.parametrize("g", GAMMAS)
@pytest.mark.parametrize("ar", [1.0, 1.5, 2.5])
def test_continuity_across_boundaries(g, ar):
    gas = gas_of(g)
    op = nozzle_operation(gas, PT, TT, 0.0, A8, ar * A8, PT / 2.0)
    eps = 1e-9
    for name in ("npr_choke", "npr_shock_at_exit", "npr_design"):
        npr_b = float(getattr(op, name))
        below = nozzle_operation(gas, PT, TT, 0.0, A8, ar * A8, PT / (npr_b * (1.0 - eps)))
        above = nozzle_operation(gas, PT, TT, 0.0, A8, ar * A8, PT / (npr_b * (1.0 + eps)))
        assert below.m_dot == pytest.approx(above.m_dot, rel=1e-6), name
        # Fg across the shock-at-exit boundary: m V + p A is conserved by the normal shock
        assert below.thrust_gross == pytest.approx(above.thrust_gross, rel=1e-6), name
    # the shock enters at the throat and leaves at the exit plane
    near_choke = nozzle_operation(gas, PT, TT, 0.0, A8, ar * A8, PT / (float(op.npr_choke) * (1.0 + 1e-9)))
    near_exit = nozzle_operation(gas, PT, TT, 0.0, A8, ar * A8, PT / (float(op.npr_shock_at_exit) * (1.0 - 1e-9)))
    if ar > 1.0:
        assert near_choke.regime == SHOCK_INSIDE and near_exit.regime == SHOCK_INSIDE
        assert near_choke.shock_area_ratio == pytest.approx(1.0, abs=1e-4)
        assert near_exit.shock_area_ratio == pytest.approx(ar, rel=1e-6)


def test_flap_pressure_closed_form():
    g, ar = 1.4, 2.0
    npr_choke, npr_shock, _, _ = boundaries_closed(ar, g)
    npr = 0.5 * (npr_choke + npr_shock)
    x = np.linspace(0.0, 1.0, 21)
    fp = flap_pressure(gas_of(g), PT, TT, 0.0, A8, ar * A8, PT / npr, x, lambda s: A8 * (1.0 + (ar - 1.0) * s))
    op = nozzle_operation(gas_of(g), PT, TT, 0.0, A8, ar * A8, PT / npr)
    xs = (op.shock_area_ratio - 1.0) / (ar - 1.0)
    assert fp.x_shock == pytest.approx(xs, rel=1e-12)
    for xi, p in zip(x, fp.p, strict=True):
        A = 1.0 + (ar - 1.0) * xi
        if xi < xs:
            expected = PT * p_over_pt(mach_of_area(A, g, True), g)
        else:  # behind the shock: subsonic with A2* = A8 Pt / pte
            expected = op.pt_exit * p_over_pt(mach_of_area(A * op.pt_exit / PT, g, False), g)
        assert p == pytest.approx(expected, rel=1e-8 if xi > 0 else 1e-7)
    assert fp.p[-1] == pytest.approx(PT / npr, rel=1e-10)
    M1 = mach_of_area(op.shock_area_ratio, g, True)
    assert fp.p_after_shock / fp.p_before_shock == pytest.approx(shock_closed(M1, g)[1], rel=1e-9)

"""Nozzle flow with variable cp (nasa-frozen): internal consistency with the gas library's own Mach
relations, conservation across shocks, regimes and events, vectorisation, flap pressures, bad input.
The perfect-gas closed forms are in tests/validation/test_nozzle_closed_forms.py."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import fsolve, minimize_scalar

from hitecc.errors import InputError
from hitecc.library.engine.area_mach import area_ratio_mach, area_ratio_of_mach
from hitecc.library.engine.normal_shock import normal_shock
from hitecc.library.engine.nozzle_flow import (
    OVER_EXPANDED,
    SHOCK_INSIDE,
    UNCHOKED,
    UNDER_EXPANDED,
    flap_pressure,
    nozzle_operation,
    regime_boundaries,
)
from hitecc.library.engine.roots import bracketed_newton, illinois
from hitecc.library.gas.thermo import get_gas_model

NASA = get_gas_model("nasa-frozen", fuel="jet-a")
PT, A8, AR = 3.0e5, 0.1, 2.2
CASES = [(1900.0, 0.05), (900.0, 0.0), (2200.0, 0.068)]  # (Tt, far): afterburner lit, cold, near stoichiometric


def _operation(Tt, far, npr, ar=AR):
    return nozzle_operation(NASA, PT, Tt, far, A8, ar * A8, PT / np.asarray(npr, dtype=float))


def _npr_sweep(Tt, far, ar=AR):
    op = _operation(Tt, far, 2.0, ar)
    b = [float(op.npr_choke), float(op.npr_shock_at_exit), float(op.npr_design)]
    return np.array([1.0 + 0.5 * (b[0] - 1.0), 0.5 * (b[0] + b[1]), 0.5 * (b[1] + b[2]), 1.5 * b[2]]), b


@pytest.mark.parametrize(("Tt", "far"), CASES)
def test_choked_flow_is_the_mass_flux_maximum(Tt, far):
    best = minimize_scalar(lambda M: -NASA.mass_flux(Tt, PT, M, far), bounds=(0.9, 1.1), method="bounded",
                           options={"xatol": 1e-10})
    op = _operation(Tt, far, 5.0)
    assert op.regime != UNCHOKED
    assert op.m_dot == pytest.approx(A8 * -best.fun, rel=1e-9)
    assert best.x == pytest.approx(1.0, abs=1e-5)  # the maximum is at M = 1 for variable cp too
    assert op.m_dot == pytest.approx(A8 * NASA.mass_flux(Tt, PT, 1.0, far), rel=1e-12)


@pytest.mark.parametrize(("Tt", "far"), CASES)
def test_exit_state_consistent_with_the_gas_library(Tt, far):
    nprs, _ = _npr_sweep(Tt, far)
    op = _operation(Tt, far, nprs)
    assert list(op.regime) == [UNCHOKED, SHOCK_INSIDE, OVER_EXPANDED, UNDER_EXPANDED]
    flux = NASA.mass_flux(Tt, op.pt_exit, op.mach_exit, far)
    assert np.allclose(AR * A8 * flux, op.m_dot, rtol=1e-9, atol=0)
    T9, p9 = NASA.static_from_total(Tt, op.pt_exit, op.mach_exit, far)
    assert np.allclose(T9, op.T_exit, rtol=1e-11, atol=0) and np.allclose(p9, op.p_exit, rtol=1e-10, atol=0)
    ht = NASA.h(Tt, far)
    assert np.allclose(NASA.h(op.T_exit, far) + 0.5 * op.V_exit ** 2, ht, rtol=0, atol=1e-9 * abs(ht) + 1e-6)
    assert np.allclose(op.thrust_gross, op.m_dot * op.V_exit + (op.p_exit - PT / nprs) * AR * A8, rtol=1e-14)
    # throat: unchoked flow passes A8 at the throat Mach number
    assert A8 * NASA.mass_flux(Tt, PT, op.mach_throat[0], far) == pytest.approx(op.m_dot[0], rel=1e-9)
    assert np.array_equal(op.mach_throat[1:], [1.0, 1.0, 1.0])
    assert op.p_exit[0] == PT / nprs[0] and op.p_exit[1] == PT / nprs[1]


@pytest.mark.parametrize(("Tt", "far"), CASES)
def test_internal_shock_conserves_mass_momentum_energy(Tt, far):
    nprs, _ = _npr_sweep(Tt, far)
    op = _operation(Tt, far, nprs[1])
    M1 = area_ratio_mach(NASA, Tt, PT, op.shock_area_ratio, far, "supersonic")
    T1, p1 = NASA.static_from_total(Tt, PT, M1, far)
    assert p1 == pytest.approx(op.shock_p_upstream, rel=1e-10)
    jump = normal_shock(NASA, T1, p1, M1, far)
    assert jump.p2 == pytest.approx(op.shock_p_downstream, rel=1e-10)
    assert jump.pt_ratio == pytest.approx(op.pt_exit / PT, rel=1e-10)
    # the shocked flow's sonic area A2* = A8 Pt / pt2 and its subsonic exit at A9 / A2*
    M9 = area_ratio_mach(NASA, Tt, op.pt_exit, AR * op.pt_exit / PT, far, "subsonic")
    assert M9 == pytest.approx(op.mach_exit, rel=1e-9)


@pytest.mark.parametrize("far", [0.0, 0.05])
@pytest.mark.parametrize("T1", [220.0, 600.0, 1400.0])
def test_variable_cp_normal_shock(far, T1):
    M1 = np.array([1.0001, 1.05, 1.5, 2.0, 3.0, 5.0])
    p1 = 4.0e4
    jump = normal_shock(NASA, T1, p1, M1, far)
    R = NASA.R(T1, far)
    V1 = M1 * np.sqrt(NASA.gamma(T1, far) * R * T1)
    V2 = jump.M2 * np.sqrt(NASA.gamma(jump.T2, far) * R * jump.T2)
    rho1, rho2 = p1 / (R * T1), jump.p2 / (R * jump.T2)
    G = rho1 * V1
    assert np.allclose(rho2 * V2, G, rtol=1e-12, atol=0)
    assert np.allclose(jump.p2 + G * V2, p1 + G * V1, rtol=1e-12, atol=0)
    ht = NASA.h(T1, far) + 0.5 * V1 ** 2
    assert np.allclose(NASA.h(jump.T2, far) + 0.5 * V2 ** 2, ht, rtol=0, atol=1e-12 * np.abs(ht) + 1e-7)
    assert np.all(jump.M2 < 1.0) and np.all(np.diff(jump.pt_ratio) < 0.0)
    # an independent solve of the three conservation equations in (T2, p2, V2)
    for i in (2, 4):
        def equations(z, i=i):
            T2, p2, v2 = z[0] * T1, z[1] * p1, z[2] * V1[i]
            rho = p2 / (R * T2)
            return [rho * v2 / G[i] - 1.0, (p2 + G[i] * v2) / (p1 + G[i] * V1[i]) - 1.0,
                    (NASA.h(T2, far) + 0.5 * v2 ** 2 - ht[i]) / (R * T1)]
        z = fsolve(equations, [jump.T2[i] / T1 * 1.01, jump.p2[i] / p1 * 0.99, 0.5], xtol=1e-12)
        assert z[0] * T1 == pytest.approx(jump.T2[i], rel=1e-10)
        assert z[1] * p1 == pytest.approx(jump.p2[i], rel=1e-10)


def test_variable_cp_area_ratio_round_trip():
    ar = np.array([1.0, 1.0001, 1.01, 1.5, 3.0, 10.0, 60.0])
    for branch in ("subsonic", "supersonic"):
        M = area_ratio_mach(NASA, 1800.0, 2e5, ar, 0.04, branch)
        # A/A* = 60 subsonic is M ~ 0.01, where M^2 ~ Tt - T ~ 3e-5 K/K: the root finder's last step in
        # ln T (tolerance 1e-14) and the round-off of h leave ~1e-11 in A/A* (round-off, whichever side)
        assert np.allclose(area_ratio_of_mach(NASA, 1800.0, 2e5, M, 0.04), ar, rtol=3e-11, atol=0)
        assert np.all(np.diff(M) < 0) if branch == "subsonic" else np.all(np.diff(M) > 0)


@pytest.mark.parametrize(("Tt", "far"), CASES[:2])
def test_events_change_sign_with_the_regime(Tt, far):
    _, b = _npr_sweep(Tt, far)
    npr = np.geomspace(1.001, 2.0 * b[2], 400)
    op = _operation(Tt, far, npr)
    events = op.events()
    assert np.array_equal(events["choke"] > 0.0, op.regime >= SHOCK_INSIDE)
    assert np.array_equal(events["shock_at_exit"] > 0.0, op.regime >= OVER_EXPANDED)
    assert np.array_equal(events["design"] >= 0.0, op.regime == UNDER_EXPANDED)
    assert np.all(np.diff(op.regime) >= 0)
    assert np.all(np.diff(op.m_dot) >= -1e-12 * op.m_dot[1:])  # m rises to the choked value, then stays
    assert np.all(np.diff(op.thrust_gross) > 0.0)


def test_mass_flow_kink_at_choking():
    """m is C1 in the throat Mach number but not in the back pressure: d ln m / d ln p0 jumps from
    -(1 - M9^2)/(gamma M9^2) (perfect gas; M9 the subsonic exit Mach number at choking) to 0."""
    gas = get_gas_model("perfect")
    op = nozzle_operation(gas, PT, 1500.0, 0.0, A8, AR * A8, PT / 2.0)
    npr_c, h = float(op.npr_choke), 1e-6
    below = nozzle_operation(gas, PT, 1500.0, 0.0, A8, AR * A8, PT / (npr_c * np.exp(-np.array([2 * h, h]))))
    slope = (np.log(below.m_dot[1]) - np.log(below.m_dot[0])) / -h  # d ln m / d ln p0
    M9 = float(op.mach_exit) if op.regime == UNCHOKED else area_ratio_mach(gas, 1500.0, PT, AR, 0.0, "subsonic")
    assert slope == pytest.approx(-(1.0 - M9 ** 2) / (1.4 * M9 ** 2), rel=1e-3)
    above = nozzle_operation(gas, PT, 1500.0, 0.0, A8, AR * A8, PT / (npr_c * np.exp(np.array([h, 2 * h]))))
    assert above.m_dot[0] == above.m_dot[1]


def test_vectorised_equals_pointwise():
    Tt = np.array([[1200.0], [1900.0]])
    npr = np.array([1.05, 1.5, 4.0, 20.0])
    far = np.array([[0.02], [0.05]])
    op = nozzle_operation(NASA, PT, Tt, far, A8, AR * A8, PT / npr)
    assert op.m_dot.shape == (2, 4)
    for i in range(2):
        for j in range(4):
            one = nozzle_operation(NASA, PT, Tt[i, 0], float(far[i, 0]), A8, AR * A8, PT / npr[j])
            assert one.regime == op.regime[i, j]
            for name in ("m_dot", "mach_exit", "p_exit", "thrust_gross", "pt_exit"):
                assert getattr(one, name) == pytest.approx(getattr(op, name)[i, j], rel=1e-12), name


def test_two_gas_hot_section_and_no_flow():
    hot = get_gas_model("two-gas").section("hot")
    op = nozzle_operation(hot, PT, 1500.0, 0.0, A8, AR * A8, np.array([PT, 1.2 * PT, 0.1 * PT]))
    assert np.array_equal(op.m_dot[:2], [0.0, 0.0]) and np.array_equal(op.thrust_gross[:2], [0.0, 0.0])
    assert op.mach_throat[0] == 0.0 and op.regime[2] == OVER_EXPANDED


def test_flap_pressure_profiles():
    Tt, far = 1900.0, 0.05
    nprs, _ = _npr_sweep(Tt, far)
    x = np.linspace(0.0, 1.0, 41)
    law = lambda s: A8 * (1.0 + (AR - 1.0) * s * s * (3.0 - 2.0 * s))  # noqa: E731  a smooth flap contour
    fp = flap_pressure(NASA, PT, Tt, far, A8, AR * A8, PT / nprs, x, law)
    op = _operation(Tt, far, nprs)
    assert fp.p.shape == (4, 41)
    p_star = NASA.static_from_total(Tt, PT, 1.0, far)[1]
    assert np.allclose(fp.p[1:, 0], p_star, rtol=1e-12)  # sonic throat
    assert np.allclose(fp.p[:, -1], op.p_exit, rtol=1e-9)
    assert np.all(np.diff(fp.p[0]) > 0.0)  # subsonic diffuser
    assert np.all(np.diff(fp.p[2]) < 0.0) and np.all(np.diff(fp.p[3]) < 0.0)  # supersonic expansion
    xs = fp.x_shock[1]
    assert law(xs) == pytest.approx(op.shock_area_ratio[1] * A8, rel=1e-12)
    ahead, behind = fp.p[1][x < xs], fp.p[1][x > xs]
    assert np.all(np.diff(ahead) < 0.0) and np.all(np.diff(behind) > 0.0)
    assert ahead[-1] > fp.p_before_shock[1] and behind[0] > fp.p_after_shock[1] > fp.p_before_shock[1]
    assert np.isnan(fp.x_shock[[0, 2, 3]]).all()
    # the same law as an array of station areas: same pressures, the shock placed by interpolation
    fa = flap_pressure(NASA, PT, Tt, far, A8, AR * A8, PT / nprs, x, law(x))
    assert np.allclose(fa.p, fp.p, rtol=1e-13)
    assert fa.x_shock[1] == pytest.approx(xs, abs=1e-3)


def test_bad_input():
    with pytest.raises(InputError, match="A9"):
        nozzle_operation(NASA, PT, 1500.0, 0.0, A8, 0.9 * A8, 1e5)
    with pytest.raises(InputError, match="A8"):
        nozzle_operation(NASA, PT, 1500.0, 0.0, -A8, A8, 1e5)
    with pytest.raises(InputError, match="p0"):
        nozzle_operation(NASA, PT, 1500.0, 0.0, A8, A8, 0.0)
    with pytest.raises(InputError, match="frozen"):
        nozzle_operation(get_gas_model("equilibrium"), PT, 1500.0, 0.0, A8, A8, 1e5)
    with pytest.raises(InputError, match="branch"):
        area_ratio_mach(NASA, 1500.0, PT, 2.0, 0.0, "transonic")
    with pytest.raises(InputError, match="below 1"):
        area_ratio_mach(NASA, 1500.0, PT, 0.5, 0.0, "subsonic")
    x = np.linspace(0.0, 1.0, 5)
    with pytest.raises(InputError, match="non-decreasing"):
        flap_pressure(NASA, PT, 1500.0, 0.0, A8, 2 * A8, 1e5, x, A8 * (2.0 - x))
    with pytest.raises(InputError, match="increasing"):
        flap_pressure(NASA, PT, 1500.0, 0.0, A8, 2 * A8, 1e5, x[::-1], A8 * (1.0 + x))


def test_root_finders_near_a_double_root():
    eps = np.array([1e-30, 1e-20, 1e-12, 1e-4, 1.0])
    x = bracketed_newton(lambda x: (x * x * x - eps, 3 * x * x), np.full(5, 0.5), np.zeros(5), np.full(5, 2.0))
    assert np.allclose(x, np.cbrt(eps), rtol=1e-12, atol=1e-15)
    y = illinois(lambda x: x ** 3 - eps, np.zeros(5), np.full(5, 2.0), -eps, 8.0 - eps)
    assert np.allclose(y, np.cbrt(eps), rtol=1e-9, atol=1e-12)


def test_regime_boundaries_alone():
    Tt, ar = np.array([900.0, 1900.0]), np.array([1.0, 2.2])
    b = regime_boundaries(NASA, Tt, 0.05, ar)
    op = nozzle_operation(NASA, 4.0e5, Tt, 0.05, A8, ar * A8, 1e5)
    for name in ("npr_choke", "npr_shock_at_exit", "npr_design"):
        assert np.allclose(getattr(b, name), getattr(op, name), rtol=1e-12, atol=0)  # independent of Pt
    assert b.npr_choke[0] == pytest.approx(b.npr_design[0], rel=1e-12)  # convergent: one boundary
    assert b.npr_shock_at_exit[0] == pytest.approx(b.npr_design[0], rel=1e-12)

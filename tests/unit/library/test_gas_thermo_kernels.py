"""The fused nasa-frozen kernel, Halley inversions and gas-path memos against the reference paths.

Reference: the NASA polynomials of species.py (h_poly, cp_poly, s_poly) on the mixed coefficients
of mixture.py, inverted by the safeguarded Newton of newton.solve_T to its own tolerance. The fast
paths must agree to round-off (1e-13), and the memoised engine steps must return the very numbers
of a fresh evaluation.
"""

from __future__ import annotations

import numpy as np
import pytest

from hitecc.library.engine import area_mach, turbomachines
from hitecc.library.engine.area_mach import Isentrope
from hitecc.library.engine.nozzle import nozzle_flows
from hitecc.library.gas.thermo import get_gas_model
from hitecc.library.gas.thermo.models import _select
from hitecc.library.gas.thermo.newton import solve_T
from hitecc.library.gas.thermo.species import cp_poly, h_poly, s_poly

RNG = np.random.default_rng(7)
N = 400


@pytest.fixture(scope="module", params=["jet-a", "h2"])
def gas(request):
    return get_gas_model("nasa-frozen", fuel=request.param)


def reference(gas, T, p, far):
    """h, cp, s, R by the species polynomials on mixture.coeffs (the pre-kernel formulas)."""
    mix = gas.mixture
    a = _select(mix.coeffs(far), mix.range_index(T))
    R = mix.R(far)
    s = s_poly(a, T) - R * np.log(p / gas.p0) + mix.mixing_entropy(far)
    return h_poly(a, T), cp_poly(a, T), s, R


def samples(gas, n=N):
    T = RNG.uniform(200.0, 5000.0, n)
    T[:6] = [200.0, 999.999999, 1000.0, 1000.000001, 2999.0, 6000.0]
    far = RNG.uniform(0.0, 2.0 * gas.far_stoich, n)
    far[:3] = [0.0, gas.far_stoich, 1.5 * gas.far_stoich]
    p = RNG.uniform(1e3, 5e6, n)
    return T, p, far


def scale_h(h, cp, T):
    return np.abs(h) + cp * T  # the size of the terms h is the sum of


@pytest.mark.parametrize("layout", ["far per point", "scalar far", "one point"])
def test_properties_equal_the_species_polynomials(gas, layout):
    T, p, far = samples(gas)
    if layout == "scalar far":
        far = float(far[1])
    for sl in ([slice(None)] if layout != "one point" else [slice(i, i + 1) for i in range(40)]):
        Ts, ps = T[sl], p[sl]
        fs = far if np.ndim(far) == 0 else far[sl]
        h, cp, s, R = reference(gas, Ts, ps, fs)
        assert np.all(np.abs(gas.h(Ts, fs) - h) <= 1e-13 * scale_h(h, cp, Ts))
        np.testing.assert_allclose(gas.cp(Ts, fs), cp, rtol=1e-13, atol=0)
        np.testing.assert_allclose(gas.s(Ts, ps, fs), s, rtol=1e-13, atol=0)
        np.testing.assert_allclose(gas.R(Ts, fs), np.broadcast_to(R, np.shape(Ts)), rtol=1e-14, atol=0)
        np.testing.assert_allclose(gas.gamma(Ts, fs), cp / (cp - R), rtol=1e-13, atol=0)
        h2, cp2, R2 = gas.h_cp_R(Ts, fs)
        assert np.all(np.abs(h2 - h) <= 1e-13 * scale_h(h, cp, Ts))
        np.testing.assert_allclose(cp2, cp, rtol=1e-13, atol=0)
        np.testing.assert_allclose(R2, np.broadcast_to(R, np.shape(Ts)), rtol=1e-14, atol=0)


def test_scalar_arguments_give_scalars(gas):
    for value in (gas.h(900.0, 0.02), gas.cp(900.0), gas.s(900.0, 1e5, 0.01), gas.T_from_h(gas.h(900.0)),
                  gas.isentropic_T(900.0, 1e5, 3e5, 0.02)):
        assert np.ndim(value) == 0


def reference_T_from_h(gas, h, far):
    mix = gas.mixture
    coeffs = mix.coeffs(far)

    def residual(T):
        a = _select(coeffs, mix.range_index(T))
        return h_poly(a, T) - h, cp_poly(a, T)

    return solve_T(residual, np.full(np.shape(h), 1000.0))


def reference_T_from_s(gas, s, p, far):
    mix = gas.mixture
    coeffs = mix.coeffs(far)
    s0 = s + mix.R(far) * np.log(p / gas.p0) - mix.mixing_entropy(far)

    def residual(T):
        a = _select(coeffs, mix.range_index(T))
        return s_poly(a, T) - s0, cp_poly(a, T)

    return solve_T(residual, np.full(np.shape(s), 1000.0), log_space=True)


def test_inversions_equal_the_reference_newton(gas):
    T, p, far = samples(gas)
    # a target within the fits' jump at 1000 K (h and s0 of the two ranges differ by ~1e-9 and ~6e-8 R
    # there) has no root or two: either side is an answer; compare the others to round-off
    away = np.abs(T / 1000.0 - 1.0) > 1e-6
    h, _, s, _ = reference(gas, T, p, far)
    for got, ref in ((gas.T_from_h(h, far), reference_T_from_h(gas, h, far)),
                     (gas.T_from_s(s, p, far), reference_T_from_s(gas, s, p, far))):
        np.testing.assert_allclose(got[away], ref[away], rtol=1e-13, atol=0)
        np.testing.assert_allclose(got, ref, rtol=1e-7, atol=0)
        np.testing.assert_allclose(got[away], T[away], rtol=2e-13, atol=0)  # round trip
    T, p, far = T[T < 2500.0], p[T < 2500.0], far[T < 2500.0]
    for pr in (0.2, 0.5, 2.0, 30.0):
        _, _, s1, _ = reference(gas, T, p, far)
        expected = reference_T_from_s(gas, s1, pr * p, far)
        away = np.abs(expected / 1000.0 - 1.0) > 1e-6
        for got in (gas.isentropic_T(T, p, pr * p, far), gas.isentropic_T(T, 1.0, pr, far)):
            np.testing.assert_allclose(got[away], expected[away], rtol=1e-13, atol=0)


def test_targets_at_the_range_break_converge(gas):
    T = 1000.0 * (1.0 + np.array([-1e-6, -1e-9, -1e-12, 0.0, 1e-12, 1e-9, 1e-6]))
    h = gas.h(T, 0.02)
    np.testing.assert_allclose(gas.T_from_h(h, 0.02), T, rtol=1e-8, atol=0)
    s = gas.s(T, 2e5, 0.02)
    np.testing.assert_allclose(gas.T_from_s(s, 2e5, 0.02), T, rtol=5e-8, atol=0)


def test_static_from_total_solves_the_energy_equation(gas):
    Tt = RNG.uniform(300.0, 2500.0, 50)
    far = RNG.uniform(0.0, gas.far_stoich, 50)
    pt = RNG.uniform(1e4, 3e6, 50)
    for mach in (0.05, 0.5, 1.0, 2.5):
        T, p = gas.static_from_total(Tt, pt, mach, far)
        h, cp, _, R = reference(gas, T, p, far)
        ht = reference(gas, Tt, pt, far)[0]
        gamma = cp / (cp - R)
        assert np.all(np.abs(h + 0.5 * mach * mach * gamma * R * T - ht) <= 1e-13 * scale_h(ht, cp, Tt))
        s_t = reference(gas, Tt, pt, far)[2]
        assert np.all(np.abs(reference(gas, T, p, far)[2] - s_t) <= 1e-13 * np.abs(s_t))
        np.testing.assert_array_equal(gas.static_T(Tt, mach, far), T)


def test_memoised_nozzle_and_isentropic_steps_are_identical():
    gas = get_gas_model("nasa-frozen")
    Pt, Tt, far = np.array([3e5, 2.5e5]), np.array([1330.0, 1500.0]), np.array([0.022, 0.03])
    A8, A9, p0 = np.array([0.03, 0.03]), np.array([0.09, 0.031]), np.array([1.09e4, 2.4e5])
    first = nozzle_flows(gas, Pt, Tt, far, A8, A9, p0)
    area_mach._sonic_memo.clear()
    fresh = nozzle_flows(gas, Pt, Tt, far, A8, A9, p0)
    again = nozzle_flows(gas, Pt, Tt, far, A8, A9, p0)  # from the memo
    for a, b, c in zip(first, fresh, again, strict=True):
        np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(a, c)
    # the sonic state does not depend on Pt: a Pt-only change reuses it and matches a fresh Isentrope
    moved = Isentrope(gas, Tt, 1.5 * Pt, far)
    area_mach._sonic_memo.clear()
    cold = Isentrope(gas, Tt, 1.5 * Pt, far)
    np.testing.assert_array_equal(moved.ln_flux_sonic, cold.ln_flux_sonic)
    np.testing.assert_array_equal(moved.T_sonic, cold.T_sonic)
    # and equals the states' definition: mass_flux at M = 1
    np.testing.assert_allclose(cold.flux_sonic, gas.mass_flux(Tt, 1.5 * Pt, 1.0, far), rtol=1e-13)

    T1, pr = np.array([487.5]), np.array([5.0])
    h = turbomachines._isentropic_h(gas, T1, np.array([1.6e5]), pr, np.array([0.0]))
    turbomachines._isentropic_memo.clear()
    fresh = turbomachines._isentropic_h(gas, T1, np.array([2.0e5]), pr, np.array([0.0]))  # other p1: same T2
    np.testing.assert_array_equal(h, fresh)
    np.testing.assert_allclose(h, gas.h(gas.isentropic_T(T1, 1.6e5, 8e5, 0.0), 0.0), rtol=1e-14)


def test_unchoked_nozzle_flow_is_the_isentropic_exit_flux():
    gas = get_gas_model("nasa-frozen")
    Pt, Tt, far = np.array([2e5, 2e5]), np.array([900.0, 900.0]), 0.01
    flow = Isentrope(gas, Tt, Pt, far)
    p0 = np.array([0.99 * Pt[0], 0.5 * flow.p_sonic[1]])  # unchoked, and choked (p0 below p*)
    m_un, m_ch = nozzle_flows(gas, Pt, Tt, far, np.ones(2), np.ones(2), p0)
    mach = gas.mach_from_pressure(Tt[0], Pt[0], p0[0], far)
    T9, p9 = gas.static_from_total(Tt[0], Pt[0], mach, far)
    np.testing.assert_allclose(p9, p0[0], rtol=1e-12)
    np.testing.assert_allclose(m_un[0], gas.mass_flux(Tt[0], Pt[0], mach, far), rtol=1e-12)
    np.testing.assert_allclose(m_un[1], m_ch[1], rtol=1e-14)


def test_under_expanded_outputs_equal_the_regime_model():
    from hitecc.library.engine.nozzle import UNDER_EXPANDED_OUTPUTS, under_expanded
    from hitecc.library.engine.nozzle_flow import nozzle_operation

    gas = get_gas_model("nasa-frozen")
    Pt, Tt, far = np.array([3e5, 2.5e5, 4e5]), np.array([1330.0, 1500.0, 900.0]), np.array([0.022, 0.03, 0.0])
    A8, A9, p0 = np.array([0.03, 0.03, 0.02]), np.array([0.09, 0.031, 0.02]), np.array([1.09e4, 0.9e5, 1e5])
    light = under_expanded(gas, Pt, Tt, far, A8, A9, p0)
    op = nozzle_operation(gas, Pt, Tt, far, A8, A9, p0)
    assert np.all(op.regime == 3) and set(light) == UNDER_EXPANDED_OUTPUTS
    for k, values in light.items():
        expected = op.events()["design"] if k == "design_margin" else getattr(op, k, np.full(3, np.nan))
        np.testing.assert_array_equal(values, expected, err_msg=k)
    assert under_expanded(gas, Pt, Tt, far, A8, A9, np.array([1.09e4, 2.4e5, 1e5])) is None  # over-expanded

"""The nasa-frozen compiled kernels (kernels.py): one-point and array paths, types, building blocks.

A call whose arguments have one element each goes to kernels.point with floats; any other to
kernels.points, which runs the same per-point code on the columns of one block: a point must give
the same numbers, bit for bit, in either (and within an array of any length). The per-far pieces
(weights, R, mixing entropy, range index) are checked against mixture.py's numpy formulas.
"""

from __future__ import annotations

import numpy as np
import pytest

from hitecc.errors import DomainError
from hitecc.library.gas.thermo import get_gas_model, kernels
from hitecc.library.gas.thermo.newton import solve_T

RNG = np.random.default_rng(11)


@pytest.fixture(scope="module", params=["jet-a", "h2"])
def gas(request):
    return get_gas_model("nasa-frozen", fuel=request.param)


def all_outputs(gas, T, p, far, x):
    """Every nasa-frozen method on (T, p, far), x in [0, 1) setting the pressure ratio, Mach number, Tt/T."""
    h, s = gas.h(T, far), gas.s(T, p, far)
    hc = gas.hcsg(T, far)
    return [h, gas.cp(T, far), gas.gamma(T, far), gas.R(T, far), s, *gas.h_cp_R(T, far), *hc,
            gas.h_drop(T, T * (1.0 + 0.3 * x), far), gas.h_drop(T, T * (1.0 + 1e-5 * x), far),
            gas.T_from_h(h, far), gas.T_from_h(h, far, T_guess=T * 1.05), gas.T_from_s(s, p, far),
            gas.T_from_s(s, p, far, T_guess=T * 0.95), gas.isentropic_T(T, p, p * (0.1 + 40.0 * x), far),
            gas.static_T(T, 3.0 * x, far), gas.static_T(T, 3.0 * x, far, totals=(hc[0], hc[1])),
            *gas.static_from_total(T, p, 3.0 * x, far)]


def samples(gas, n):
    T = RNG.uniform(200.0, 3500.0, n)
    T[:4] = [1000.0, 999.9999, 1000.0001, 298.15]
    p = RNG.uniform(1e3, 5e6, n)
    far = RNG.uniform(0.0, 2.0 * gas.far_stoich, n)
    far[:3] = [0.0, gas.far_stoich, 1.7 * gas.far_stoich]
    return T, p, far, RNG.uniform(0.0, 1.0, n)


def test_one_point_equals_the_same_point_of_an_array(gas):
    T, p, far, x = samples(gas, 40)
    arrays = all_outputs(gas, T, p, far, x)
    for i in range(40):
        one = all_outputs(gas, T[i:i + 1], p[i:i + 1], far[i:i + 1], x[i:i + 1])
        floats = all_outputs(gas, float(T[i]), float(p[i]), float(far[i]), float(x[i]))
        for a, b, c in zip(arrays, one, floats, strict=True):
            assert b.shape == (1,) and type(c) is np.float64
            assert a[i] == b[0] == c or np.isnan(a[i]) and np.isnan(b[0]) and np.isnan(c)


def test_scalar_far_equals_a_far_array(gas):
    T, p, _, x = samples(gas, 20)
    f = 0.6 * gas.far_stoich
    for a, b in zip(all_outputs(gas, T, p, f, x), all_outputs(gas, T, p, np.full(20, f), x), strict=True):
        np.testing.assert_array_equal(a, b)


def test_types_and_broadcast_shapes(gas):
    T = np.linspace(300.0, 2500.0, 12).reshape(3, 4)
    cases = [((), 900.0, 1e5, 0.02), ((), np.array(900.0), np.array(1e5), np.float64(0.02)),
             ((1,), np.array([900.0]), 1e5, 0.02), ((1, 1), np.array([[900.0]]), 1e5, np.array([0.02])),
             ((3, 4), T, 2e5, 0.01),
             ((3, 4), T[:, :1], 2e5, np.linspace(0.0, 0.06, 4)),
             ((2, 3, 4), T, np.array([[[1e5]], [[2e5]]]), np.array([[[0.0]], [[0.02]]]))]
    for shape, Ti, pi, fi in cases:
        for out in all_outputs(gas, Ti, pi, fi, 0.5):
            assert np.shape(out) == shape
            assert type(out) is (np.float64 if shape == () else np.ndarray)
            assert out.dtype == np.float64
    # integers and lists are numbers too
    assert gas.h([900, 1000], [0, 0.01]).shape == gas.isentropic_T([900, 1000], 1, 2, 0).shape == (2,)
    assert type(gas.T_from_s(7000, 100000, 0)) is np.float64


def test_outputs_are_fresh_writable_arrays(gas):
    T, far = np.array([900.0, 1000.0]), np.array([0.01, 0.02])
    R = gas.R(T, far)
    expected = R.copy()
    R[0] = 1.0
    np.testing.assert_array_equal(gas.h_cp_R(T, far)[2], expected)
    np.testing.assert_array_equal(gas.R(T, far), expected)


def test_weights_R_and_mixing_entropy_equal_the_mixture(gas):
    for far in (0.0, 0.01, gas.far_stoich, 1.5 * gas.far_stoich, 0.2):
        w = kernels.weights(far, gas._data)
        y = (gas.mixture.y_air * w[0] + gas.mixture.dy_burn * w[1] + gas.mixture.dy_fuel * w[2])
        # atol: O2 at stoichiometric is 0 to round-off
        np.testing.assert_allclose(y, gas.mixture.mass_fractions(far), rtol=1e-15, atol=1e-16)
        assert kernels.gas_R(*w, gas._data) == pytest.approx(gas.mixture.R(far), rel=1e-15)
        assert kernels.mixing_entropy(*w, gas._data) == pytest.approx(gas.mixture.mixing_entropy(far), rel=1e-13)


def test_fit_range_is_the_searchsorted_index(gas):
    T = np.concatenate([RNG.uniform(100.0, 7000.0, 200), gas.mixture.breaks, np.nextafter(gas.mixture.breaks, 0)])
    got = [kernels.fit_range(t, gas._data) for t in T]
    np.testing.assert_array_equal(got, gas.mixture.range_index(T))


def kernel_rows(gas, T, far):
    w = kernels.weights(far, gas._data)
    return np.array([kernels.rows(t, *w, gas._data) for t in T])


def test_derivative_rows_are_the_derivatives(gas):
    T = np.linspace(300.0, 3000.0, 50)
    T = T[np.abs(T - 1000.0) > 5.0]
    q = kernel_rows(gas, T, 0.03)
    step = 1e-4 * T
    up, dn = kernel_rows(gas, T + step, 0.03), kernel_rows(gas, T - step, 0.03)
    for row in range(3):  # d h/dT = cp, d cp/dT = dcp, d dcp/dT = d2cp
        np.testing.assert_allclose((up[:, row] - dn[:, row]) / (2 * step), q[:, row + 1], rtol=1e-6,
                                   atol=1e-6 * np.max(np.abs(q[:, row + 1])))
    # d s0/dT = cp/T
    s0_up, s0_dn = (r[:, 4] + r[:, 5] * np.log(t) for r, t in ((up, T + step), (dn, T - step)))
    np.testing.assert_allclose((s0_up - s0_dn) / (2 * step), q[:, 1] / T, rtol=1e-6)


def test_halley_hands_over_to_the_bracketed_newton(gas):
    """From a guess at 10 K the capped Halley steps (a factor e^0.5 each) reach only 546 K in 8 steps:
    solve_T finishes, to the root of the reference Newton."""
    far = 0.02
    h = gas.h(np.array([2000.0, 700.0]), far)
    T, ok = kernels.point(kernels.K_T_OF_H_GUESS, float(h[0]), far, 10.0, 0.0, 0.0, gas._data)[:2]
    assert ok == 0.0 and T < 600.0  # not converged: handed over

    def residual(T):
        return gas.h(T, far) - h, gas.cp(T, far)

    expected = solve_T(residual, np.array([1000.0, 1000.0]))
    for got in (gas.T_from_h(h, far, T_guess=np.array([10.0, 700.0])),
                np.concatenate([gas.T_from_h(h[:1], far, T_guess=10.0), gas.T_from_h(h[1:], far)])):
        np.testing.assert_allclose(got, expected, rtol=1e-13)
    with pytest.raises(DomainError, match="T\\(h\\)"):
        gas.T_from_h(np.array([1e12, h[0]]), far)
    with pytest.raises(DomainError, match="static T from total"):
        gas.static_from_total(1500.0, 1e5, 60.0, far)

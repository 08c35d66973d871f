"""The nasa-frozen one-point and few-point paths compute what the array paths compute, bit for bit.

A single point runs the Halley inversions on float64 scalars (newton._halley_one_point) and picks its
fit range by a slice instead of np.where; up to models.SMALL points build the kernel's products from
18 powers instead of a broadcast outer product. (A one-point matmul is a BLAS gemv and a many-point
one a gemm, which may round differently: one point need not equal the same point of a long array,
before these paths as now. helpers/thermo_compare.py checked old against new code to the bit.)
"""

from __future__ import annotations

import numpy as np
import pytest

from hitecc.library.gas.thermo import get_gas_model
from hitecc.library.gas.thermo.models import POWERS, ROWS_ALL, SMALL, _products
from hitecc.library.gas.thermo.newton import _halley_one_point, _halley_points

RNG = np.random.default_rng(11)


@pytest.fixture(scope="module", params=["jet-a", "h2"])
def gas(request):
    return get_gas_model("nasa-frozen", fuel=request.param)


@pytest.mark.parametrize("n", [0, 1, 2, SMALL])
def test_few_point_products_equal_the_outer_product(gas, n):
    shape = () if n == 0 else (n,)
    T = RNG.uniform(200.0, 3500.0, shape)
    for far in (RNG.uniform(0.0, 2.0 * gas.far_stoich, shape), 0.03):
        state = gas._state(far)
        few = _products(lambda k: np.power(T[..., None], k), 1, state)
        many = _products(lambda k: np.power(T[..., None], k), SMALL + 1, state)
        outer = (np.power(T[..., None], POWERS)[..., :, None] * state.w[..., None, :])
        np.testing.assert_array_equal(few, many)
        np.testing.assert_array_equal(few, outer.reshape(outer.shape[:-2] + (18,)))


def test_one_point_range_slice_equals_the_where(gas):
    k = ROWS_ALL[1] - ROWS_ALL[0]
    for t in (300.0, 999.999, 1000.0, 1000.001, 3000.0, np.nan):
        T = np.array([t])
        q = RNG.standard_normal((1, 2 * k))
        pairs = q.reshape(1, k, 2)
        np.testing.assert_array_equal(gas._on_range(q, T, k),
                                      np.where((T >= gas._T_break)[..., None], pairs[..., 1], pairs[..., 0]))


def test_one_point_inversions_equal_the_array_loop(gas, monkeypatch):
    """The scalar Halley loop on the models' own residuals against the array loop on them."""
    from hitecc.library.gas.thermo import newton

    T = RNG.uniform(200.0, 3500.0, 40)
    T[:3] = [1000.0, 999.9999, 1000.0001]
    p, far, x = RNG.uniform(1e3, 5e6, 40), RNG.uniform(0.0, 2.0 * gas.far_stoich, 40), RNG.uniform(0, 1, 40)

    def solve_all():
        out = []
        for i in range(40):
            Ti, pi, fi = T[i:i + 1], p[i:i + 1], far[i:i + 1]
            h, s = gas.h(Ti, fi), gas.s(Ti, pi, fi)
            out += [gas.T_from_h(h, fi), gas.T_from_h(h, float(fi[0]), T_guess=1.05 * Ti), gas.T_from_s(s, pi, fi),
                    gas.isentropic_T(Ti, pi, (0.1 + 40 * x[i]) * pi, fi), gas.static_T(Ti, 3 * x[i], fi),
                    gas.isentropic_T(float(Ti[0]), 1.0, 5.0, 0.0)]
        return out

    scalar = solve_all()
    monkeypatch.setattr(newton, "_halley_one_point", newton._halley_points)
    for a, b in zip(scalar, solve_all(), strict=True):
        assert type(a) is type(b) and np.shape(a) == np.shape(b)
        np.testing.assert_array_equal(a, b)


def test_one_point_halley_loop_equals_the_array_loop():
    def smooth(T):
        return np.log(T / 1234.5) * 1e3 + (T - 1234.5) * 0.1, 1e3 / T + 0.1, -1e3 / (T * T)

    def overshooting(T):  # every Halley step twice Newton's: the point is handed over unconverged
        r = T - 1234.5
        return r, np.ones_like(T), 1e6 * np.sign(r)

    for residual in (smooth, overshooting):
        for log_space in (False, True):
            for T0 in (300.0, 999.0, 1000.5, 6000.0):
                T = np.array([T0])
                one = _halley_one_point(residual, T, log_space, 1000.0, 2e-6)
                arr = _halley_points(residual, T, log_space, 1000.0, 2e-6)
                assert one[1] == arr[1]
                np.testing.assert_array_equal(one[0], arr[0])


def test_cached_R_is_read_only(gas):
    far = np.array([0.01, 0.02])
    R = gas.R(np.array([900.0, 1000.0]), far)
    with pytest.raises(ValueError):
        R[0] = 1.0
    _, _, R2 = gas.h_cp_R(np.array([900.0, 1000.0]), far)
    np.testing.assert_array_equal(R2, R)

"""Smooth building blocks of the element laws (hitecc.model.smooth)."""

from __future__ import annotations

import numpy as np
import pytest

from hitecc.model.smooth import signed_sqrt, smooth_max, smooth_min, upwind


def test_upwind_takes_the_upstream_value_away_from_zero_flow():
    h_a, h_b, m_eps = 1.0e5, 3.0e5, 1e-6
    m = np.array([0.1, 0.5, 10.0])  # >= 1e5 m_eps
    np.testing.assert_allclose(upwind(m, h_a, h_b, m_eps), m * h_a, rtol=1e-9)
    np.testing.assert_allclose(upwind(-m, h_a, h_b, m_eps), -m * h_b, rtol=1e-9)


def test_upwind_at_zero_flow_is_a_small_conductance():
    h_a, h_b, m_eps = 2.0, 5.0, 1e-3
    assert upwind(0.0, h_a, h_b, m_eps) == pytest.approx(0.5 * m_eps * (h_a - h_b))
    assert upwind(np.zeros(3), np.full(3, 4.0), np.full(3, 4.0), m_eps) == pytest.approx(np.zeros(3))


def test_upwind_is_smooth_and_monotone_through_zero():
    h_a, h_b, m_eps = 1.0, 3.0, 1e-2
    m = np.linspace(-0.1, 0.1, 2001)
    f = upwind(m, h_a, h_b, m_eps)
    slope = np.gradient(f, m)
    assert np.all(np.isfinite(slope))
    assert np.max(np.abs(np.diff(slope))) < 0.05  # no kink at zero flow
    assert slope[0] == pytest.approx(h_b, rel=1e-2) and slope[-1] == pytest.approx(h_a, rel=1e-2)


def test_upwind_carries_equal_states_exactly():
    m = np.linspace(-3, 3, 7)
    np.testing.assert_allclose(upwind(m, 7.0, 7.0, 1e-9), 7.0 * m, rtol=1e-15)


def test_upwind_vectorised_m_eps():
    m = np.array([2.0, -2.0])
    out = upwind(m, np.array([1.0, 1.0]), np.array([5.0, 5.0]), np.array([1e-9, 1e-9]))
    np.testing.assert_allclose(out, [2.0, -10.0], rtol=1e-12)


def test_signed_sqrt_far_from_zero():
    x_lam = 10.0
    x = np.array([1e4, 1e6, 1e8])
    np.testing.assert_allclose(signed_sqrt(x, x_lam), np.sqrt(x), rtol=1e-6)
    np.testing.assert_allclose(signed_sqrt(-x, x_lam), -np.sqrt(x), rtol=1e-6)
    # relative deviation from sqrt is x_lam^2 / (4 x^2) to first order
    assert signed_sqrt(1e6, x_lam) / 1e3 == pytest.approx(1.0 - x_lam**2 / (4 * 1e12), rel=1e-12)


def test_signed_sqrt_is_linear_near_zero():
    x_lam = 100.0
    x = np.array([-1e-3, -1e-6, 0.0, 1e-6, 1e-3])
    np.testing.assert_allclose(signed_sqrt(x, x_lam), x / np.sqrt(x_lam), rtol=1e-9, atol=1e-300)
    h = 1e-7
    slope = (signed_sqrt(h, x_lam) - signed_sqrt(-h, x_lam)) / (2 * h)
    assert slope == pytest.approx(1.0 / np.sqrt(x_lam), rel=1e-9)
    assert signed_sqrt(0.0, x_lam) == 0.0


def test_signed_sqrt_is_odd_and_monotone():
    x = np.linspace(-50.0, 50.0, 1001)
    f = signed_sqrt(x, 1.0)
    np.testing.assert_allclose(f, -signed_sqrt(-x, 1.0), rtol=1e-15)
    assert np.all(np.diff(f) > 0)


@pytest.mark.parametrize("a, b", [(0.0, 0.0), (1.0, 2.0), (5.0, -3.0), (-1e3, 1e3), (2.0, 2.0 + 1e-9)])
@pytest.mark.parametrize("width", [1e-6, 0.1, 1.0])
def test_smooth_min_max_within_width(a, b, width):
    lo, hi = smooth_min(a, b, width), smooth_max(a, b, width)
    assert min(a, b) - width / 2 - 1e-12 <= lo <= min(a, b) + 1e-12
    assert max(a, b) - 1e-12 <= hi <= max(a, b) + width / 2 + 1e-12
    assert lo + hi == pytest.approx(a + b, abs=1e-9)


def test_smooth_min_max_converge_to_min_max_far_apart():
    a = np.array([0.0, 10.0, -7.0])
    b = np.array([100.0, -90.0, 3.0])
    np.testing.assert_allclose(smooth_min(a, b, 1e-3), np.minimum(a, b), atol=1e-8)
    np.testing.assert_allclose(smooth_max(a, b, 1e-3), np.maximum(a, b), atol=1e-8)


def test_smooth_min_at_a_tie_is_half_a_width_below():
    assert smooth_min(3.0, 3.0, 0.2) == pytest.approx(2.9)
    assert smooth_max(3.0, 3.0, 0.2) == pytest.approx(3.1)

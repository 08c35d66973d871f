"""Smooth building blocks that keep element laws C1 (see docs/element-rules.md)."""

from __future__ import annotations

import numpy as np


def upwind_weights(m: np.ndarray, m_eps: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
    """(m/2, sqrt(m^2 + m_eps^2)/2): the two weights of `upwind`, shared by the quantities one flow
    carries (enthalpy and fuel fraction: computed once, the same numbers)."""
    return 0.5 * m, 0.5 * np.sqrt(m * m + m_eps * m_eps)


def upwind(m: np.ndarray, h_a: np.ndarray, h_b: np.ndarray, m_eps: np.ndarray | float,
           weights: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """Smoothed upwind transport m*h_up of a quantity carried from a to b by flow m.

    m (h_a + h_b)/2 + sqrt(m^2 + m_eps^2) (h_a - h_b)/2: equals m h_a for m >> m_eps,
    m h_b for m << -m_eps, and at zero flow behaves like a small conductance
    m_eps/2 (h_a - h_b), so the junction energy equations stay nonsingular.
    `weights`: upwind_weights(m, m_eps) when the caller has them.
    """
    half_m, half_magnitude = upwind_weights(m, m_eps) if weights is None else weights
    return half_m * (h_a + h_b) + half_magnitude * (h_a - h_b)


def signed_sqrt(x: np.ndarray, x_lam: np.ndarray | float) -> np.ndarray:
    """x / (x^2 + x_lam^2)^(1/4): sign(x) sqrt(|x|) for |x| >> x_lam, linear through zero."""
    return x / (x * x + x_lam * x_lam) ** 0.25


def smooth_min(a, b, width):
    return 0.5 * (a + b - np.sqrt((a - b) ** 2 + width * width))


def smooth_max(a, b, width):
    return 0.5 * (a + b + np.sqrt((a - b) ** 2 + width * width))

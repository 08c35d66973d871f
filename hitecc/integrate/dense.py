"""Dense output of one BDF step: the interpolating polynomial held in the difference array.

After a step of size h and order k ending at t, the rows D[0..k] of the
(modified) divided-difference array describe the polynomial through
y(t), y(t - h), ..., y(t - k h):

    y(s) = D[0] + sum_{j=1..k} D[j] * prod_{i<j} (s - (t - i h)) / ((i + 1) h)

This is scipy's BdfDense output (see bdf.py for the licence note) extended
with the derivative of the polynomial, which the DAE needs for yd.
"""

from __future__ import annotations

import numpy as np


class BdfDense:
    """Interpolant y(s), yd(s) of one accepted step on [t_old, t]."""

    def __init__(self, t_old: float, t: float, h: float, order: int, D: np.ndarray):
        self.t_old = t_old
        self.t = t
        self.order = order
        self.t_shift = t - h * np.arange(order)
        self.denom = h * (1 + np.arange(order))
        self.D = D

    def __call__(self, s: float) -> tuple[np.ndarray, np.ndarray]:
        """(y(s), dy/ds(s)) of the step polynomial; meant for s in [t_old, t]."""
        x = (s - self.t_shift) / self.denom
        y = self.D[0].copy()
        yd = np.zeros_like(y)
        p = 1.0  # prod_{i<j} x_i
        dp = 0.0  # its derivative, by the product rule
        for j in range(self.order):
            dp = dp * x[j] + p / self.denom[j]
            p = p * x[j]
            y += self.D[j + 1] * p
            yd += self.D[j + 1] * dp
        return y, yd

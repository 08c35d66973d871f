"""Locating zero crossings of event functions on a step's dense output.

An event k fires when g_k goes from < 0 to >= 0. Once a step has shown such
a sign change, `locate_crossing` narrows the bracket [a, b] (g(a) < 0 <= g(b))
with the Illinois variant of regula falsi, safeguarded so that it always
closes: every trial point stays at least tol/2 inside the bracket, and a
bisection is forced whenever two trials in a row failed to halve it. It
returns the right end b of the final bracket, i.e. a time at which g has
already reached zero, so that the state at that time is on the far side of
the switching surface (up to interpolation error) and a reset of the state
does not immediately see the same crossing again.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np


def crossed(g_old: np.ndarray, g_new: np.ndarray) -> list[int]:
    """Indices of the event functions that went from < 0 to >= 0."""
    if len(g_old) != len(g_new):
        raise ValueError("the number of event functions changed within a step")
    return [int(k) for k in np.flatnonzero((g_old < 0) & (g_new >= 0))]


def locate_crossing(g: Callable[[float], float], a: float, b: float, tol: float,
                    max_iter: int = 200) -> float:
    """Earliest-found upward crossing of the scalar g in [a, b], to within tol (returns the right end).

    If g(a) >= 0 already, a is returned; if g(b) < 0 (the interpolant disagrees with the exact end
    state), b is returned.
    """
    ga = g(a)
    if ga >= 0:
        return a
    gb = g(b)
    if gb < 0:
        return b
    side = 0  # which end moved last: -1 left, +1 right (Illinois halves the value at the stuck end)
    slow = 0  # consecutive trials that did not halve the bracket
    for _ in range(max_iter):
        width = b - a
        if width <= tol:
            break
        if slow >= 2:
            m = 0.5 * (a + b)
            slow = 0
        else:
            m = b - gb * width / (gb - ga)
            if not math.isfinite(m):
                m = 0.5 * (a + b)
            m = min(max(m, a + 0.5 * tol), b - 0.5 * tol)
        gm = g(m)
        if gm >= 0:
            b, gb = m, gm
            if side == 1:
                ga *= 0.5
            side = 1
        else:
            a, ga = m, gm
            if side == -1:
                gb *= 0.5
            side = -1
        slow = slow + 1 if b - a > 0.5 * width else 0
    return b

"""Vectorised bracketed scalar root finders for the quasi-1-D flow relations (area-Mach, shocks).

Each point has its own bracket [lo, hi] on which its residual is monotone and changes sign; an
iterate never leaves it. `bracketed_newton` takes the residual's slope (Newton, with bisection when
a step would leave the bracket, the slope is unusable or the step does not halve); `illinois` needs only values (the
Illinois variant of regula falsi, superlinear, Dowell & Jarratt, BIT 11 (1971) 168). Both run until
the step is below tol (1 + |x|): the flow functions are differenced by the network's
finite-difference Jacobians, so they must converge to round-off, not to an engineering tolerance.
A point that does not converge raises DomainError (the network Newton solvers shorten their step).
"""

from __future__ import annotations

import numpy as np

from hitecc.errors import DomainError

TOL = 1e-14
MAX_ITER = 100


def bracketed_newton(residual_and_slope, x0, lo, hi, increasing: bool = True, tol: float = TOL,
                     max_iter: int = MAX_ITER, what: str = "root"):
    """x in [lo, hi] with r(x) = 0, r monotone (increasing or not), residual_and_slope(x) -> (r, dr/dx)."""
    lo, hi = np.array(lo, dtype=float), np.array(hi, dtype=float)
    x = np.array(np.broadcast_to(x0, lo.shape), dtype=float)
    mid = 0.5 * (lo + hi)
    x = np.where((x > lo) & (x < hi), x, mid)
    sign = 1.0 if increasing else -1.0
    done = np.zeros(x.shape, dtype=bool)
    last_step = np.full(x.shape, np.inf)
    for _ in range(max_iter):
        r, slope = residual_and_slope(x)
        r = sign * np.asarray(r, dtype=float)
        slope = sign * np.asarray(slope, dtype=float)
        lo = np.where(r < 0.0, x, lo)
        hi = np.where(r > 0.0, x, hi)
        with np.errstate(divide="ignore", invalid="ignore"):
            x_new = np.where(r == 0.0, x, x - r / slope)
        # a step that leaves the bracket, or does not halve the last one (a residual at its round-off
        # level, as near a double root), is replaced by bisection
        stalled = np.abs(x_new - x) > 0.5 * last_step
        unusable = ~np.isfinite(x_new) | (x_new < lo) | (x_new > hi) | ~(slope > 0.0) & (r != 0.0) | stalled
        x_new = np.where(unusable, 0.5 * (lo + hi), x_new)
        last_step = np.abs(x_new - x)
        scale = tol * (1.0 + np.abs(x))
        x_new = np.where(done, x, x_new)  # a converged point stays put (round-off could move it again)
        done = done | (np.abs(x_new - x) <= scale) & ~unusable | (hi - lo <= scale) | (r == 0.0)
        x = x_new
        if done.all():
            return x
    raise DomainError(f"{what}: bracketed Newton did not converge at {int(np.count_nonzero(~done))} point(s)")


def illinois(residual, lo, hi, r_lo, r_hi, tol: float = TOL, max_iter: int = MAX_ITER, what: str = "root"):
    """x in [lo, hi] with r(x) = 0 given r(lo) and r(hi) of opposite signs (or zero)."""
    a, b = np.array(lo, dtype=float), np.array(hi, dtype=float)
    fa, fb = np.array(r_lo, dtype=float), np.array(r_hi, dtype=float)
    x = np.where(fa == 0.0, a, b)
    done = (fa == 0.0) | (fb == 0.0) | (np.abs(b - a) <= tol * (1.0 + np.abs(b)))
    for _ in range(max_iter):
        if done.all():
            return x
        with np.errstate(divide="ignore", invalid="ignore"):
            c = b - fb * (b - a) / (fb - fa)
        c = np.where(np.isfinite(c) & (c >= np.minimum(a, b)) & (c <= np.maximum(a, b)), c, 0.5 * (a + b))
        c = np.where(done, x, c)
        fc = np.asarray(residual(c), dtype=float)
        crossed = fc * fb < 0.0
        a, fa = np.where(crossed, b, a), np.where(crossed, fb, 0.5 * fa)  # Illinois: halve the stale end
        b, fb = np.where(done, b, c), np.where(done, fb, fc)
        x = np.where(done, x, c)
        done = done | (fc == 0.0) | (np.abs(b - a) <= tol * (1.0 + np.abs(b)))  # a small step alone is no proof
    if done.all():
        return x
    raise DomainError(f"{what}: Illinois iteration did not converge at {int(np.count_nonzero(~done))} point(s)")

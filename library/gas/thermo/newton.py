"""Vectorised, safeguarded scalar Newton iteration for inverting monotone property functions.

T(h) and T(s) invert h(T) (slope cp > 0) and s(T) (slope cp/T > 0). Newton on the polynomial
converges quadratically from the guesses the models give (3-5 steps to 1e-13). The safeguards are
a cap on each step (no more than a factor e^0.5 in T), a clip of T to [T_FLOOR, T_CEILING], so a
wild target cannot send an iterate to T <= 0, and a bracket narrowed by every evaluation, with
bisection (in ln T) replacing any step that leaves it, so a cp that varies wildly (the equilibrium
dissociation peak) cannot make Newton cycle. All points iterate until the last has converged (a
converged point's Newton step is ~0, so it stays put); a point that has not converged after
MAX_ITER steps raises DomainError, which the network Newton solvers treat as "shorten the step".

The fast path for smooth fits (nasa-frozen) is Halley's cubically convergent step from the exact
first and second derivatives, compiled per point with the property kernels (kernels.halley): it
returns after the step that falls below 2e-6 (two property evaluations from a perfect-gas guess
instead of 4-6) and hands any point it has not converged in HALLEY_MAX_ITER steps to solve_T.
The safeguards' constants are defined in kernels.py, with the compiled code that uses them (numba's
on-disk cache would not see a change to a constant imported from another file), and shared here."""

from __future__ import annotations

import numpy as np

from hitecc.errors import DomainError

from .kernels import DOWN as _DOWN
from .kernels import HALLEY_MAX_ITER, HALLEY_TOL, MAX_LOG_STEP, REL_TOL, T_CEILING, T_FLOOR  # noqa: F401
from .kernels import UP as _UP

MAX_ITER = 40


def solve_T(residual_and_slope, T0, log_space: bool = False, what: str = "T", rel_tol: float = REL_TOL,
            lower: float = T_FLOOR, upper: float = T_CEILING):
    """Solve residual(T) = 0 elementwise for a residual increasing in T (h - h_target, s - s_target).

    residual_and_slope(T) -> (r, dr/dT) if not log_space, else (r, dr/dlnT). Returns T with the
    shape of T0 (a float array; a 0-d input gives a numpy scalar). Converged when the step is below
    rel_tol T (the residual's own round-off sets how small rel_tol may be). Every evaluated point narrows a
    bracket [lo, hi] around the root; a Newton step that leaves it is replaced by bisection (in ln T),
    which only happens where cp varies wildly (the dissociation peak of the equilibrium model).
    [lower, upper] bounds the iterate (any positive variable will do: the Mach relations solve for p).
    """
    # plain minimum/maximum rather than np.clip: this loop is the cost of a scalar call
    T = np.maximum(np.minimum(np.array(T0, dtype=float), upper), lower)
    lo = np.zeros(T.shape)  # largest T seen with r < 0 (0: none yet)
    hi = np.full(T.shape, np.inf)  # smallest T seen with r > 0 (inf: none yet)
    for _ in range(MAX_ITER):
        r, slope = residual_and_slope(T)
        lo = np.where(r < 0.0, np.maximum(lo, T), lo)
        hi = np.where(r > 0.0, np.minimum(hi, T), hi)
        if log_space:
            T_new = T * np.exp(np.maximum(np.minimum(-r / slope, MAX_LOG_STEP), -MAX_LOG_STEP))
        else:
            T_new = T + np.maximum(np.minimum(-r / slope, _UP * T), -_DOWN * T)
        # converged: a negligible step, or a bracket narrower than the tolerance (a target that falls in
        # the ~1e-9 relative jump of the NASA fits at their 1000 K break has no exact root)
        done = (np.abs(T_new - T) <= rel_tol * T) | (hi - lo <= rel_tol * T)
        outside = ((T_new <= lo) | (T_new >= hi)) & ~done & (lo > 0.0) & (hi < np.inf)
        if outside.any():
            T_new = np.where(outside, np.sqrt(np.where(outside, lo, 1.0) * np.where(outside, hi, 1.0)), T_new)
        # the clip comes after the convergence test: an iterate held at a limit is not a root
        T = np.maximum(np.minimum(T_new, upper), lower)
        if done.all():
            return T[()] if T.ndim == 0 else T
    bad = ~np.atleast_1d(done)
    raise DomainError(f"{what}: Newton inversion did not converge at {int(np.count_nonzero(bad))} point(s) "
                      f"(last iterate {np.atleast_1d(T)[bad][:3]})")

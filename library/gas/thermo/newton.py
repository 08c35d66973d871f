"""Vectorised, safeguarded scalar Newton iteration for inverting monotone property functions.

T(h) and T(s) invert h(T) (slope cp > 0) and s(T) (slope cp/T > 0). Newton on the polynomial
converges quadratically from the guesses the models give (3-5 steps to 1e-13). The safeguards are
a cap on each step (no more than a factor e^0.5 in T), a clip of T to [T_FLOOR, T_CEILING], so a
wild target cannot send an iterate to T <= 0, and a bracket narrowed by every evaluation, with
bisection (in ln T) replacing any step that leaves it, so a cp that varies wildly (the equilibrium
dissociation peak) cannot make Newton cycle. All points iterate until the last has converged (a
converged point's Newton step is ~0, so it stays put); a point that has not converged after
MAX_ITER steps raises DomainError, which the network Newton solvers treat as "shorten the step".

solve_T_halley is the fast path for smooth fits (nasa-frozen): Halley's cubically convergent step
from the exact first and second derivatives, returning after the step that falls below 2e-6
(two property evaluations from a perfect-gas guess instead of 4-6), and handing any point it has
not converged in HALLEY_MAX_ITER steps to solve_T. A single point (what a network element solves)
iterates on float64 scalars instead of one-element arrays: the same operations, so the same numbers,
at a fraction of numpy's per-call cost."""

from __future__ import annotations

import numpy as np

from hitecc.errors import DomainError

T_FLOOR = 10.0  # K
T_CEILING = 20000.0  # K
REL_TOL = 1e-13
MAX_ITER = 40
MAX_LOG_STEP = 0.5


_UP = float(np.exp(MAX_LOG_STEP) - 1.0)  # largest relative rise of T per step
_DOWN = float(1.0 - np.exp(-MAX_LOG_STEP))  # largest relative fall of T per step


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


HALLEY_TOL = 2e-6  # relative step below which a Halley step is the last one (its error ~ step^3 < 1e-17)
HALLEY_MAX_ITER = 8  # then the safeguarded solve_T takes over from the last iterate


def solve_T_halley(residual_and_derivatives, T0, log_space: bool = False, what: str = "T",
                   T_break: float | None = None, accept_tol: float = HALLEY_TOL):
    """Solve r(T) = 0 elementwise by Halley's method; for smooth fits (the frozen NASA polynomials).

    residual_and_derivatives(T) -> (r, r', r'') with derivatives in T (or in ln T if log_space), each
    of T's shape (for a single point, float64 scalars will do). The step is Halley's

        dx = (r / r') / (c - 1),    c = r r'' / (2 r'^2)   (c limited to [-1, 1/2]),

    which converges cubically: once every point's step is below accept_tol (2e-6) relative, the
    stepped iterate is the root to ~(2e-6)^3 relative, below round-off, so it is returned without
    another evaluation (two evaluations from a guess within a few per cent). The limits on c keep the
    step in the Newton direction, between half and twice Newton's (an undefined c, where r' = 0, counts
    as 1/2, so the step is the capped Newton step). The fits are
    only piecewise smooth: a last step that crosses the range break T_break (where the two
    polynomials disagree by ~1e-9) is not accepted unless it is below REL_TOL (a target in the fits'
    jump has no exact root). Steps are capped like solve_T's (a factor e^0.5 in T) and the iterate
    clipped to [T_FLOOR, T_CEILING]; points not converged after HALLEY_MAX_ITER steps are handed to
    solve_T's bracketed Newton from the last iterate (the same root, only slower).
    """
    T = np.maximum(np.minimum(np.array(T0, dtype=float), T_CEILING), T_FLOOR)
    iterate = _halley_one_point if T.size == 1 else _halley_points
    T, converged = iterate(residual_and_derivatives, T, log_space, T_break, accept_tol)
    if converged:
        return T[()] if T.ndim == 0 else T
    return solve_T(lambda T: residual_and_derivatives(T)[:2], T, log_space=log_space, what=what)


def _halley_points(residual_and_derivatives, T, log_space, T_break, accept_tol):
    """solve_T_halley's iteration on an array: (the root, True), or (the last iterate, False)."""
    for _ in range(HALLEY_MAX_ITER):
        r, d1, d2 = residual_and_derivatives(T)
        newton = r / d1
        step = newton / (np.fmax(np.fmin(0.5 * newton * d2 / d1, 0.5), -1.0) - 1.0)
        if log_space:
            step = np.maximum(np.minimum(step, MAX_LOG_STEP), -MAX_LOG_STEP)
            T_new = T * np.exp(step)
        else:
            step = np.maximum(np.minimum(step, _UP * T), -_DOWN * T) / T
            T_new = T * (1.0 + step)
        T_new = np.maximum(np.minimum(T_new, T_CEILING), T_FLOOR)
        if np.abs(step).max(initial=0.0) <= accept_tol:
            if T_break is None:
                return T_new, True
            crossed = ((T_new >= T_break) != (T >= T_break)) & (np.abs(step) > REL_TOL)
            if not crossed.any():
                return T_new, True
        T = T_new
    return T, False


def as_scalar(x):
    """The float64 scalar of a one-element array (or of a scalar)."""
    return x if type(x) is np.float64 else np.asarray(x, dtype=float).reshape(())[()]


def _halley_one_point(residual_and_derivatives, T, log_space, T_break, accept_tol):
    """_halley_points for a single point (T of size 1), operation for operation on float64 scalars:
    the same numbers (numpy's rounding, inf and nan; the min/max argument order gives np.minimum's
    nan), without numpy's per-call overhead on one-element arrays, which is all a network element's
    inversion costs.
    """
    shape = T.shape
    t = as_scalar(T)
    for _ in range(HALLEY_MAX_ITER):
        r, d1, d2 = map(as_scalar, residual_and_derivatives(np.array(t).reshape(shape)))
        newton = r / d1
        c = 0.5 * newton * d2 / d1
        c = max(c, -1.0) if c < 0.5 else 0.5  # np.fmax(np.fmin(c, 0.5), -1.0): a nan c counts as 1/2
        step = newton / (c - 1.0)
        if log_space:
            step = max(min(step, MAX_LOG_STEP), -MAX_LOG_STEP)
            t_new = t * np.exp(step)
        else:
            step = max(min(step, _UP * t), -_DOWN * t) / t
            t_new = t * (1.0 + step)
        t_new = max(min(t_new, T_CEILING), T_FLOOR)
        if abs(step) <= accept_tol and (T_break is None or (t_new >= T_break) == (t >= T_break)
                                        or not abs(step) > REL_TOL):
            return np.array(t_new).reshape(shape), True
        t = t_new
    return np.array(t).reshape(shape), False

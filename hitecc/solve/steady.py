"""Trim (steady operating point) and consistent initialisation.

Both solve F(t, y, yd) = 0 over a mixed unknown z: for each differential
unknown either its value is held and its derivative is free, or its
derivative is fixed and its value is free.
- Trim: trimmable states have yd = 0 and free values; frozen inventories
  (`trim: freeze`) keep their initial values and their drift yd is solved.
- Consistent initialisation (start of a transient, after events): every
  differential value is held; algebraic unknowns and all yd are solved.
Event-switched modes are settled in trim by re-solving after applying any
event whose function is already non-negative at the trimmed point.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from hitecc.errors import DomainError, SolverError
from hitecc.solve.newton import NewtonOptions, NewtonStats, newton_solve


def _solve_mixed(system, t, y, yd, use_yd, options, stats, what, hold=None, drop=None, fallback=True,
                 lu_cache=None):
    """Newton over z (z_j = yd_j where use_yd, else y_j). `hold` unknowns keep their values and
    the `drop` rows are left out (a reduced pre-solve); bounds only constrain y entries."""
    z_full = np.where(use_yd, yd, y)
    cols = np.arange(len(y)) if hold is None else np.flatnonzero(~hold)
    rows = np.arange(len(y)) if drop is None else np.flatnonzero(~drop)
    lower = np.where(use_yd, -np.inf, system.lower)[cols]
    upper = np.where(use_yd, np.inf, system.upper)[cols]

    def split(z):
        full = z_full.copy()
        full[cols] = z
        return np.where(use_yd, y, full), np.where(use_yd, full, yd)

    def fun(z):
        yy, yyd = split(z)
        return system.residual(t, yy, yyd)[rows]

    def jac(z):
        yy, yyd = split(z)
        jac = system.mixed_jacobian(t, yy, yyd, use_yd)
        return jac if hold is None else jac.tocsr()[rows][:, cols].tocsc()

    def describe(r):
        full = np.zeros(len(y))
        full[rows] = r
        return system.describe_worst(full)

    try:
        z, st = newton_solve(fun, jac, z_full[cols], system.scale[cols], system.residual_scale[rows], lower, upper,
                             options, describe=describe, what=what,
                             explain_singular=None if hold is not None else
                             (lambda J, zs, rs: explain_singular(system, J, zs, rs, use_yd)), fallback=fallback,
                             lu_cache=lu_cache)
    except SolverError as exc:
        if exc.y is not None and len(exc.y) == len(cols):
            exc.y = split(exc.y)[0]  # report the last iterate as unknown values
        exc.t = t
        raise
    stats.add(st)
    return split(z)


def _trim_once(system, t, y, use_yd, options, stats, lu_cache=None):
    """Trim from y; if Newton fails, pre-solve with carried quantities (enthalpy, gas temperature)
    held at their guesses and their balances left out, then solve everything from there: at zero
    flow the energy balances are nearly singular, so flows must be found first."""
    yd0 = np.zeros_like(y)
    hold = system.carried_unknowns & ~use_yd  # a frozen state's derivative is still solved for
    try:
        # plain Newton first; the flow pre-solve is a far cheaper second try than continuation
        return _solve_mixed(system, t, y, yd0, use_yd, options, stats, "trim", fallback=not hold.any(),
                            lu_cache=lu_cache)
    except SolverError as first:
        if not hold.any():
            raise
        drop = np.zeros(len(y), dtype=bool)
        for unknowns, rows in system.carried_pairs:
            drop[rows[hold[unknowns]]] = True
        try:
            y1, _ = _solve_mixed(system, t, y, yd0, use_yd, options, stats, "trim (flow pre-solve)", hold, drop)
            return _solve_mixed(system, t, y1, yd0, use_yd, options, stats, "trim")
        except SolverError:
            pass
        try:  # everything from the start again, now with pseudo-transient continuation
            return _solve_mixed(system, t, y, yd0, use_yd, options, stats, "trim")
        except SolverError:
            raise first from None


def explain_singular(system, J, z_scale, r_scale, use_yd, limit: int = 6) -> str:
    """Name the unknowns a singular Jacobian leaves free and the equations that are dependent,
    from the smallest singular vectors of the scaled matrix (dense: diagnostics only)."""
    n = J.shape[0]
    if n > 4000:
        return "the network is too large to name the cause here (run `hitecc check`)"
    scaled = (np.asarray(J.todense()) / r_scale[:, None]) * z_scale[None, :]
    u, s, vt = np.linalg.svd(scaled)
    k = max(1, int(np.sum(s < 1e-10 * s[0]))) if s[0] > 0 else n
    names = system.layout.unknown_names
    free = np.abs(vt[-k:]).max(axis=0)
    dep = np.abs(u[:, -k:]).max(axis=1)
    owners = [f"{o}.{e}" for o, e in zip(system.layout.equation_owner, system.layout.equation_name, strict=True)]
    cols = [f"{'d/dt ' if use_yd[j] else ''}{names[j]}" for j in np.argsort(-free)[:limit] if free[j] > 1e-3]
    rows = [owners[i] for i in np.argsort(-dep)[:limit] if dep[i] > 1e-3]
    return (f"{k} degree(s) of freedom undetermined among [{', '.join(cols)}]; dependent equations "
            f"[{', '.join(rows)}] (an isolated storage without trim: freeze, or nothing fixing a level?)")


def solve_consistent(system, t: float, y: np.ndarray, yd: np.ndarray | None = None,
                     options: NewtonOptions | None = None, stats: NewtonStats | None = None,
                     lu_cache: dict | None = None, fallback: bool = True):
    """Hold differential values; solve algebraic values and all derivatives. Solves that follow one
    another at nearby states may share `lu_cache` (a dict; see newton_solve): each then starts from
    the previous one's factorisation instead of a new finite-difference Jacobian. Without `fallback`
    a failed Newton iteration is not retried by pseudo-transient continuation."""
    yd = np.zeros_like(y) if yd is None else yd.copy()
    stats = stats if stats is not None else NewtonStats()
    use_yd = system.differential.copy()
    yd = np.where(system.differential, yd, 0.0)
    # no Broyden updates of the integrator's factorisation: measured on the turbojet's transient, they
    # cost 4% more evaluations (the restarts' states differ, and with them the steps that follow)
    options = replace(options or NewtonOptions(), quasi_newton=False)
    return _solve_mixed(system, t, y.copy(), yd, use_yd, options, stats,
                        f"consistent initialisation at t = {t:g} s", lu_cache=lu_cache, fallback=fallback)


def algebraic_rates(system, t: float, y: np.ndarray, yd: np.ndarray, dt: float | None = None,
                    options: NewtonOptions | None = None, lu_cache: dict | None = None) -> np.ndarray:
    """yd with the algebraic entries replaced by their time derivatives, by a forward
    difference of consistent states (differential values advanced along yd).

    The mixed solves give yd only for differential unknowns; without the algebraic rates
    the integrator's first predictor treats every algebraic variable as constant, and a
    tight atol then forces needlessly tiny first steps after a start or an event. Both solves
    share one factorisation (`lu_cache`, also the caller's): the states are 1e-5 s apart.
    """
    algebraic = ~system.differential
    if not algebraic.any():
        return yd
    dt = 1e-5 * max(1.0, abs(t)) if dt is None else dt
    # both ends to a tight tolerance: the difference quotient divides Newton's error by dt
    # few iterations: from a converged state Newton needs one or two, and where round-off (an element's
    # own inner iteration) keeps 1e-13 out of reach more iterations only cost Jacobians
    tight = NewtonOptions(tol=1e-13, max_iter=min(RATE_MAX_ITER, (options or NewtonOptions()).max_iter))
    lu_cache = {} if lu_cache is None else lu_cache
    try:
        # no continuation fallback: these rates only improve the first predictor, and a tolerance of
        # 1e-13 may be out of reach (stiff junctions), where continuation would cost thousands of calls
        y0, _ = solve_consistent(system, t, y, yd, tight, lu_cache=lu_cache, fallback=False)
        y1, _ = solve_consistent(system, t + dt, np.where(system.differential, y + dt * yd, y), yd, tight,
                                 lu_cache=lu_cache, fallback=False)
    except SolverError:
        return yd  # not worth failing for: the integrator copes with zero slopes, only slower
    return np.where(algebraic, (y1 - y0) / dt, yd)


RATE_MAX_ITER = 6


def trim_rates(system, t: float, y: np.ndarray, yd: np.ndarray, options: NewtonOptions | None = None) -> np.ndarray:
    """yd of a trimmed state with the algebraic entries replaced by their time derivatives.

    If F does not change along the trajectory over the rates' step (no frozen inventory drifting, so
    y + dt yd = y, and inputs constant at t: F(t + dt, y) equals F(t, y) exactly), the consistent
    states at t and t + dt solve the same equations from the same start, so `algebraic_rates` would
    return exactly zero algebraic rates (or, failing its tight solves, the trim's zeros): they are
    zero, from two evaluations instead of two tight Newton solves (up to ~140 evaluations and five
    Jacobians where the 1e-13 tolerance is out of reach; a trim where the schedules are flat, the
    usual start of a transient), one of them usually the trim's own last (`last_residual_at`).
    Otherwise `algebraic_rates`.
    """
    algebraic = ~system.differential
    if not algebraic.any():
        return yd
    dt = 1e-5 * max(1.0, abs(t))  # algebraic_rates' step
    if np.array_equal(np.where(system.differential, y + dt * yd, y), y):  # both solves start from y
        try:
            r0 = system.last_residual_at(t, y, yd)  # the trim's own last evaluation, usually
            if r0 is None:
                r0 = system.residual(t, y, yd)
            if np.array_equal(r0, system.residual(t + dt, y, yd)):
                return np.where(algebraic, 0.0, yd)
        except (DomainError, FloatingPointError, ZeroDivisionError, ValueError):
            pass
    return algebraic_rates(system, t, y, yd, dt=dt, options=options)


def trim(system, t: float, y0: np.ndarray, options: NewtonOptions | None = None,
         stats: NewtonStats | None = None, max_mode_passes: int = 10, lu_cache: dict | None = None):
    """Steady state with frozen inventories held; returns (y, yd). A pass after an event-switched
    mode change starts from the previous pass's factorisation (one mode's rows differ: Newton
    refreshes it if it does not converge fast). Trims that follow one another at nearby operating
    points (an off-design sweep) may share `lu_cache` (a dict, as newton_solve's): each then starts
    from the previous one's last factorisation instead of a new Jacobian."""
    options = options or NewtonOptions()
    stats = stats if stats is not None else NewtonStats()
    use_yd = system.differential & system.freeze
    y = settle_input_events(system, t, y0.copy())
    lu_cache = {} if lu_cache is None else lu_cache
    for _ in range(max_mode_passes):
        y, yd = _trim_once(system, t, y, use_yd, options, stats, lu_cache)
        g = system.event_values(t, y, yd)
        fired = [k for k in np.flatnonzero(g > 0.0) if system.layout.event_owner[k][0] >= 0]
        if not fired:
            return y, trim_rates(system, t, y, yd, options)
        y = system.apply_events(t, y, yd, fired)
    raise SolverError("trim: event-switched modes did not settle (a limiter keeps toggling)", t=t)


def settle_input_events(system, t: float, y: np.ndarray) -> np.ndarray:
    """Fire the events that read only schedules and constants (System.input_events) where they are due
    at the start: a linear table on the power lever moves to the lever's interval before the solve
    instead of after a first pass in the old one (the turbojet's sweep from PLA 100 to 95: three tables,
    16 -> 10 evaluations)."""
    ids = system.input_events()
    if not len(ids):
        return y
    g = system.input_event_values(t, y)
    fired = [int(k) for k in ids if g[k] > 0.0]
    return system.apply_events(t, y, np.zeros_like(y), fired) if fired else y

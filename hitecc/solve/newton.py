"""Damped Newton for F(z) = 0 on scaled variables, with a pseudo-transient fallback.

Convergence needs both the scaled residual max|F_i|/rs_i and the scaled
step max|dz_j|/zs_j below `tol`. Steps are clipped to the unknowns' bounds;
a DomainError from the residual, or a rise in the residual norm, halves the
step (backtracking line search). The Jacobian is reused while the residual
falls fast and refreshed otherwise. If plain Newton fails, pseudo-transient
continuation (J + D/dtau) dz = -F with switched-evolution-relaxation dtau
growth is tried from the same start.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from hitecc.errors import DomainError, SolverError
from hitecc.solve.linear import factorize


@dataclass
class NewtonStats:
    iterations: int = 0
    jacobians: int = 0
    factorisations: int = 0
    residual_evaluations: int = 0

    def add(self, other: NewtonStats) -> None:
        self.iterations += other.iterations
        self.jacobians += other.jacobians
        self.factorisations += other.factorisations
        self.residual_evaluations += other.residual_evaluations


@dataclass
class NewtonOptions:
    tol: float = 1e-9
    max_iter: int = 50
    reuse_ratio: float = 0.25  # reuse the factorisation while ||F|| falls by at least this factor
    # the same for a factorisation inherited from an earlier solve (lu_cache), which good Broyden updates
    # improve: a slow step costs one evaluation where a new Jacobian costs its colours + 1
    inherited_reuse_ratio: float = 0.5
    # an inherited factorisation is replaced after this many slow steps in a row (or one slow damped step)
    slow_steps_to_refresh: int = 2
    quasi_newton: bool = True  # the Broyden updates of an inherited factorisation (else a plain chord)
    max_backtracks: int = 12
    watchdog_steps: int = 3  # non-monotone full steps allowed when the line search fails
    ptc_max_iter: int = 400


# line-search trials with a stale factorisation (from an earlier iterate or solve) before it is refreshed
STALE_BACKTRACKS = 2


class _Broyden:
    """A factorised Jacobian improved by good Broyden updates (the quasi-Newton method of NPSS and
    most cycle codes) between refreshes: with the scaled unknowns x = z/zs and residuals f = F/rs,

        H_{k+1} = H_k + (s - H_k y) s^T H_k / (s^T H_k y),    s = x_{k+1} - x_k,  y = f_{k+1} - f_k,

    stored as H_k = H_0 + sum_i u_i v_i^T with H_0 the factorisation's inverse. A chord iteration with
    a stale factorisation converges linearly (one digit per one or two iterations); the updates make it
    superlinear at the cost of three solves per iteration, which are cheap beside an evaluation."""

    MAX_UPDATES = 20

    def __init__(self, lu, zs: np.ndarray, rs: np.ndarray):
        self.lu, self.zs, self.rs = lu, zs, rs
        self.u: list[np.ndarray] = []
        self.v: list[np.ndarray] = []

    def step(self, r: np.ndarray) -> np.ndarray:
        """-H F in the unscaled unknowns."""
        if not self.u:
            return -self.lu.solve(r)
        return -self._apply(r / self.rs) * self.zs

    def _apply(self, f: np.ndarray) -> np.ndarray:
        out = self.lu.solve(f * self.rs) / self.zs
        for u, v in zip(self.u, self.v, strict=True):
            out += u * (v @ f)
        return out

    def _apply_transposed(self, x: np.ndarray) -> np.ndarray:
        out = self.rs * self.lu.solve_transposed(x / self.zs)
        for u, v in zip(self.u, self.v, strict=True):
            out += v * (u @ x)
        return out

    def update(self, z_old, z_new, r_old, r_new) -> None:
        if len(self.u) >= self.MAX_UPDATES:
            return
        s = (z_new - z_old) / self.zs
        Hy = self._apply((r_new - r_old) / self.rs)
        denom = float(s @ Hy)
        if not (np.isfinite(denom) and abs(denom) > 1e-12 * np.linalg.norm(s) * np.linalg.norm(Hy)):
            return  # no information in this step (or a degenerate one): keep H as it is
        v = self._apply_transposed(s)
        if np.all(np.isfinite(v)):
            self.u.append((s - Hy) / denom)
            self.v.append(v)


def _safe_eval(fun, z, stats):
    stats.residual_evaluations += 1
    try:
        r = fun(z)
    except (DomainError, FloatingPointError, ZeroDivisionError, OverflowError, ValueError):
        return None
    if not np.all(np.isfinite(r)):
        return None
    return r


def _clip(z, lower, upper, zs):
    # Stay strictly inside open bounds so logs and square roots remain defined.
    margin = 1e-12 * zs
    return np.clip(z, lower + margin, upper - margin)


def newton_solve(fun: Callable[[np.ndarray], np.ndarray], jac: Callable[[np.ndarray], sp.spmatrix],
                 z0: np.ndarray, z_scale: np.ndarray, r_scale: np.ndarray, lower: np.ndarray,
                 upper: np.ndarray, options: NewtonOptions | None = None,
                 describe=None, what: str = "steady solve", explain_singular=None,
                 fallback: bool = True, lu_cache: dict | None = None) -> tuple[np.ndarray, NewtonStats]:
    """Solve fun(z) = 0; raise SolverError naming the worst residuals on failure.

    `explain_singular(J)` (optional) turns a singular Jacobian into a sentence naming
    the undetermined unknowns and the dependent equations. Without `fallback` a failed
    Newton iteration is not retried by pseudo-transient continuation (a caller with a
    cheaper second strategy tries that first). `lu_cache` (a dict) carries a factorisation between
    solves of the same system at nearby points: Newton starts from lu_cache["lu"] as a stale
    Jacobian (refreshed as usual if it does not converge fast) and leaves its last one there.
    """
    options = options or NewtonOptions()
    stats = NewtonStats()
    try:
        return _newton(fun, jac, z0, z_scale, r_scale, lower, upper, options, stats, lu_cache), stats
    except SolverError as first:
        if not fallback:
            first.message = f"{what}: {first.message}"
            raise
        try:
            return _ptc(fun, jac, z0, z_scale, r_scale, lower, upper, options, stats), stats
        except SolverError:
            if first.jacobian is not None and explain_singular is not None:
                raise SolverError(f"{what}: singular Jacobian: "
                                  f"{explain_singular(first.jacobian, z_scale, r_scale)}", y=first.y) from None
            z_last = first.y if first.y is not None else z0
            r_last = _safe_eval(fun, z_last, stats)
            worst = describe(r_last) if (describe and r_last is not None) else []
            raise SolverError(f"{what} did not converge ({first.message}; pseudo-transient fallback "
                              "failed too)", worst=worst, y=z_last) from None


def _norm(r, r_scale):
    return float(np.linalg.norm(r / r_scale) / np.sqrt(max(len(r), 1)))


def _newton(fun, jac, z0, zs, rs, lower, upper, opt: NewtonOptions, stats: NewtonStats, lu_cache=None):
    z = _clip(np.array(z0, dtype=float), lower, upper, zs)
    r = _safe_eval(fun, z, stats)
    if r is None:
        raise SolverError("residual undefined at the initial guess", y=z)
    if np.max(np.abs(r / rs), initial=0.0) < opt.tol:
        return z
    lu = lu_cache.get("lu") if lu_cache is not None else None  # stale: from an earlier solve
    # an inherited factorisation gets Broyden updates (`quasi`); one made in this solve is used as it
    # is (a chord iteration after the Newton step), so a solve that starts without one converges as
    # Newton does, to well below the tolerance
    quasi = _Broyden(lu, zs, rs) if lu is not None and opt.quasi_newton else None
    fresh = False  # is the factorisation from the current iterate?
    slow_steps = 0  # steps in a row with an inherited factorisation that reduced ||F|| only slowly
    watchdog = opt.watchdog_steps
    norm = _norm(r, rs)
    for _ in range(opt.max_iter):
        stats.iterations += 1
        if lu is None:
            stats.jacobians += 1
            fresh = True
            J = jac(z)
            try:
                stats.factorisations += 1
                lu = factorize(J)
                if lu_cache is not None:
                    lu_cache["lu"] = lu
            except (np.linalg.LinAlgError, DomainError) as exc:
                err = SolverError(f"singular Jacobian ({exc})", y=z)
                err.jacobian = J
                raise err from None
            quasi = None
        dz = quasi.step(r) if quasi is not None else -lu.solve(r)
        if not np.all(np.isfinite(dz)):
            if not fresh:  # a stale factorisation: try one from this iterate first
                lu = None
                continue
            raise SolverError("non-finite Newton step", y=z)
        lam = 1.0
        # a stale factorisation whose full and half steps both fail is refreshed rather than searched
        # further: a step from a Jacobian of another iterate (or mode) may point nowhere useful, and
        # ten more backtracks cost about half of a new Jacobian
        for _ in range(opt.max_backtracks if fresh else STALE_BACKTRACKS):
            z_new = _clip(z + lam * dz, lower, upper, zs)
            r_new = _safe_eval(fun, z_new, stats)
            if r_new is not None:
                norm_new = _norm(r_new, rs)
                if norm_new <= (1 - 1e-4 * lam) * norm or norm_new < opt.tol:
                    break
            lam *= 0.5
        else:
            if not fresh:
                # A stale Jacobian may be the cause: retry with one from this iterate.
                lu = None
                continue
            z_new, r_new = _watchdog_step(fun, z, dz, zs, lower, upper, stats) if watchdog else (None, None)
            if r_new is None:
                raise SolverError("line search failed", y=z)
            # Non-monotone step: quadratic flow laws started below their solution overshoot on the
            # first Newton step and then converge from above, which a monotone line search forbids.
            watchdog -= 1
            lam, norm_new = 1.0, _norm(r_new, rs)
        step = np.max(np.abs(z_new - z) / zs, initial=0.0)
        ratio = norm_new / norm if norm > 0 else 0.0
        if quasi is not None:
            quasi.update(z, z_new, r, r_new)
        z, r, norm = z_new, r_new, norm_new
        fresh = False
        if np.max(np.abs(r / rs), initial=0.0) < opt.tol and step < max(opt.tol * 1e3, 1e-6):
            return z
        if quasi is None:
            if ratio > opt.reuse_ratio or lam < 1.0:
                lu = None
        else:
            # an inherited factorisation is replaced after a step that hardly helped, or a slow one that was
            # damped or followed another slow one (one slow step is common on a quasi-Newton iteration's way
            # to superlinear convergence)
            slow = ratio > opt.inherited_reuse_ratio
            slow_steps = slow_steps + 1 if slow else 0
            if ratio > 0.9 or (slow and (slow_steps >= opt.slow_steps_to_refresh or lam < 1.0)):
                lu = None
    raise SolverError(f"no convergence in {opt.max_iter} iterations", y=z)


def _watchdog_step(fun, z, dz, zs, lower, upper, stats, max_scaled_step: float = 1e4):
    """The Newton step, capped to `max_scaled_step` nominal scales, if the residual is defined there."""
    size = np.max(np.abs(dz) / zs, initial=0.0)
    factor = min(1.0, max_scaled_step / size) if size > 0 else 1.0
    for _ in range(8):
        z_new = _clip(z + factor * dz, lower, upper, zs)
        r_new = _safe_eval(fun, z_new, stats)
        if r_new is not None:
            return z_new, r_new
        factor *= 0.5  # out of an element's domain: shorten until it is defined
    return None, None


def _ptc(fun, jac, z0, zs, rs, lower, upper, opt: NewtonOptions, stats: NewtonStats):
    z = _clip(np.array(z0, dtype=float), lower, upper, zs)
    r = _safe_eval(fun, z, stats)
    if r is None:
        raise SolverError("residual undefined at the initial guess", y=z)
    d = rs / zs
    dtau = 1e-2
    norm = _norm(r, rs)
    for _ in range(opt.ptc_max_iter):
        if np.max(np.abs(r / rs), initial=0.0) < opt.tol:
            return z
        stats.iterations += 1
        stats.jacobians += 1
        stats.factorisations += 1
        J = sp.csc_matrix(jac(z)) + sp.diags(d / dtau)
        try:
            dz = -factorize(J).solve(r)
        except (np.linalg.LinAlgError, DomainError):
            dtau *= 0.1
            continue
        z_new = _clip(z + dz, lower, upper, zs)
        r_new = _safe_eval(fun, z_new, stats)
        if r_new is None:
            dtau *= 0.1
            continue
        norm_new = _norm(r_new, rs)
        if norm_new > 10.0 * norm:  # too bold: shorten the pseudo-step and retry from z
            dtau *= 0.25
            continue
        # switched evolution relaxation, with a minimum growth so slow progress still speeds up
        growth = norm / max(norm_new, 1e-300)
        dtau = min(dtau * (max(growth, 2.0) if norm_new < norm else max(growth, 0.5)), 1e15)
        z, r, norm = z_new, r_new, norm_new
    raise SolverError("pseudo-transient continuation did not converge", y=z)

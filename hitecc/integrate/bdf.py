"""Variable-step, variable-order BDF/NDF stepper for implicit index-1 DAEs F(t, y, yd) = 0.

Adapted from scipy's ``scipy/integrate/_ivp/bdf.py`` (BSD-3-Clause licence,
Copyright (c) 2001-2002 Enthought, Inc. and 2003-2024 SciPy Developers).
The method is that of MATLAB's ode15s (Shampine & Reichelt, "The MATLAB ODE
suite", SIAM J. Sci. Comput. 18, 1997): numerical differentiation formulas
(NDF, BDF with a kappa correction) of orders 1..5 in quasi-constant step
form. The solution history is kept as a difference array D (D[0] = y_n,
D[j] = j-th backward difference, all on an equally spaced grid of spacing h);
a change of step size re-interpolates D onto the new grid (`change_D`), so
the formulas always have constant coefficients.

One step of order k from t_n to t_{n+1} = t_n + h:

    predictor   y_pred = D[0] + ... + D[k]
    corrector   y_{n+1} = y_pred + d,   with   yd_{n+1} = (psi + d) / c,
                c = h / alpha_k,   psi = sum_j gamma_j D[j] / alpha_k.

scipy solves the ODE form c f(y) - psi - d = 0; for the DAE we instead solve
F(t_{n+1}, y_pred + d, (psi + d) / c) = 0 for d with a simplified Newton
iteration whose matrix is M = Jy + Jyd / c, (Jy, Jyd) = problem.jacobians().
The Jacobians are kept across steps; M is refactored only when c changes or
the Jacobians are refreshed, and the Jacobians are refreshed only when
Newton fails with a stale pair (scipy's `current_jac` logic). A DomainError
from the residual or a singular M counts as a Newton failure (step halved).
Newton stops when scipy's rate-based bound on the remaining correction is
below newton_tol = NEWTON_TOL = 0.03 in the weighted RMS norm (weights
atol * scale_i + rtol * |y_i|: a fraction of the local error tolerance, as
CVODE's 0.1 and IDA's 0.33 but tighter; scipy's min(0.03, rtol^0.5) would
tighten it further below rtol = 1e-3, for no accuracy the error test asks
for: the turbojet's transient at rtol = 1e-4 is as close to an rtol = 1e-7
reference either way, with 12 % fewer iterations), or as soon as
max_i |F_i| / residual_scale_i is below newton_tol * atol (which saves the
extra iteration on linear problems).
As in IDA (its `ss`) and CVODE (its `crate`), the rate measured in one step's
iteration is kept for the next steps until the Jacobians are refreshed, so a
first correction small enough by that rate ends the iteration: one residual
evaluation per step instead of two when the iteration matrix is good.

The local error estimate is error_const_k * d; algebraic unknowns are
included (scaled like all others) unless `error_on_algebraic` is False.
Order and step selection follow scipy: after k + 1 steps of equal size the
orders k - 1, k, k + 1 are compared and the one allowing the largest step is
taken.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hitecc.errors import DomainError, SolverError
from hitecc.integrate.dense import BdfDense
from hitecc.solve.linear import IterationMatrix, LinearSolver

MAX_ORDER = 5
NEWTON_MAXITER = 4
NEWTON_TOL = 0.03  # of the error weights (module docstring)
MIN_CARRIED_RATE = 0.01  # the least convergence rate assumed from earlier steps (see `_newton`)
MIN_FACTOR = 0.2
MAX_FACTOR = 10
EPS = np.finfo(float).eps

# NDF coefficients (kappa = 0 at order 5 for stability, as in ode15s and scipy).
KAPPA = np.array([0, -0.1850, -1 / 9, -0.0823, -0.0415, 0])
GAMMA = np.hstack((0, np.cumsum(1 / np.arange(1, MAX_ORDER + 1))))
ALPHA = (1 - KAPPA) * GAMMA
ERROR_CONST = KAPPA * GAMMA + 1 / np.arange(1, MAX_ORDER + 2)


def compute_R(order: int, factor: float) -> np.ndarray:
    """Matrix that re-expresses differences on a grid of spacing h as spacing factor * h."""
    I = np.arange(1, order + 1)[:, None]
    J = np.arange(1, order + 1)
    M = np.zeros((order + 1, order + 1))
    M[1:, 1:] = (I - 1 - factor * J) / I
    M[0] = 1
    return np.cumprod(M, axis=0)


def change_D(D: np.ndarray, order: int, factor: float) -> None:
    """Change the difference array in place for a step size multiplied by `factor`."""
    R = compute_R(order, factor)
    U = compute_R(order, 1)
    RU = R.dot(U)
    D[: order + 1] = np.dot(RU.T, D[: order + 1])


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(x * x))) if x.size else 0.0


@dataclass
class Snapshot:
    """Everything needed to redo a step from its start (the Jacobian caches are not state)."""

    t: float
    y: np.ndarray
    yd: np.ndarray
    D: np.ndarray
    order: int
    h: float
    n_equal_steps: int


class BDFStepper:
    """Takes accepted BDF steps of a DAEProblem; see the module docstring for the method.

    `options` needs rtol, atol, dt_min, dt_max, max_order and error_on_algebraic;
    `stats` receives the counters newton_iterations, jacobians, factorisations,
    residual_evaluations and rejected_steps (accepted steps are counted by the caller).
    """

    def __init__(self, problem, t: float, y: np.ndarray, yd: np.ndarray, h: float, options, stats):
        self.problem = problem
        self.stats = stats
        self.rtol = float(options.rtol)
        self.atol = float(options.atol)
        self.dt_min = float(options.dt_min)
        self.dt_max = float(options.dt_max)
        self.max_order = int(options.max_order)
        if not 1 <= self.max_order <= MAX_ORDER:
            raise ValueError(f"max_order must be in 1..{MAX_ORDER}, got {self.max_order}")
        self.error_on_algebraic = bool(getattr(options, "error_on_algebraic", True))
        self.newton_tol = max(10 * EPS / self.rtol, NEWTON_TOL)
        # A converged iterate has errors ~ newton_tol * atol relative to the nominal scales; a scaled
        # residual that small lets Newton stop without a further correction.
        self.residual_tol = max(self.newton_tol * self.atol, 100 * EPS)
        self.Jy = self.Jyd = None
        # one pattern for the whole run: the linear solver's symbolic analysis is done once
        self.linear = LinearSolver()
        self.M = None
        self.LU = None
        self.lu_c = None
        self.last_residual = None  # last finite residual of the current step, for failure reports
        self.failure = ""  # why the last Newton attempt failed, for failure reports
        # (Newton's last measured convergence rate, the c it was measured at) with the current
        # Jacobians; None when not measured since they were computed or since a step was rejected
        self.rate = None
        self.restart(t, y, yd, h)

    # -- state -------------------------------------------------------------------------------------

    def restart(self, t: float, y: np.ndarray, yd: np.ndarray, h: float, keep_jacobians: bool = False,
                jacobians=None) -> None:
        """Begin again at order 1 from a consistent (y, yd), e.g. after an event or breakpoint.

        The Jacobians are dropped (modes may have changed the equations) unless `keep_jacobians`:
        after a breakpoint only the inputs' values may have jumped, and the kept pair is refreshed,
        as always, as soon as Newton fails with it. `jacobians`: a pair to start from instead (the
        problem's `restart_jacobians`), treated like a kept one.
        """
        n = self.problem.n
        self.t = float(t)
        self.y = np.array(y, dtype=float)
        self.yd = np.array(yd, dtype=float)
        self.h = min(float(h), self.dt_max)
        self.order = 1
        self.n_equal_steps = 0
        self.D = np.zeros((MAX_ORDER + 3, n))
        self.D[0] = self.y
        self.D[1] = self.yd * self.h
        if not keep_jacobians:
            self.Jy = self.Jyd = None
            self.rate = None
        if jacobians is not None:
            self.stats.jacobians += 1
            self._set_jacobians(*jacobians)
        self.LU = None
        self.lu_c = None
        self._update_weights()

    def _update_weights(self) -> None:
        self.abs_tol = self.atol * np.asarray(self.problem.scale, dtype=float)
        self.res_scale = np.asarray(self.problem.residual_scale, dtype=float)
        diff = np.asarray(self.problem.differential, dtype=bool)
        self.error_mask = np.ones(self.problem.n, bool) if self.error_on_algebraic else diff

    def snapshot(self) -> Snapshot:
        return Snapshot(self.t, self.y.copy(), self.yd.copy(), self.D.copy(), self.order, self.h,
                        self.n_equal_steps)

    def restore(self, s: Snapshot) -> None:
        self.t, self.y, self.yd, self.D = s.t, s.y.copy(), s.yd.copy(), s.D.copy()
        self.order, self.h, self.n_equal_steps = s.order, s.h, s.n_equal_steps

    # -- counted calls into the problem ------------------------------------------------------------

    def _residual(self, t, y, yd) -> np.ndarray:
        self.stats.residual_evaluations += 1
        return np.asarray(self.problem.residual(t, y, yd), dtype=float)

    def _refresh_jacobians(self, t, y, yd) -> None:
        """New (Jy, Jyd) at (t, y, yd); falls back to the last accepted point if that is out of domain."""
        self.LU = None
        self.rate = None  # a new iteration matrix: its rate is not known yet
        for args in ((t, y, yd), (self.t, self.y, self.yd)):
            self.stats.jacobians += 1
            try:
                self._set_jacobians(*self.problem.jacobians(*args))
                return
            except DomainError as exc:
                err = exc
        raise SolverError(f"Jacobian evaluation failed: {err}", t=self.t, y=self.y.copy())

    def _set_jacobians(self, jy, jyd) -> None:
        self.Jy, self.Jyd = jy, jyd
        if self.M is None:
            self.M = IterationMatrix(jy, jyd)
        else:
            self.M.update(jy, jyd)

    def _factor(self, c: float) -> bool:
        """Make self.LU the factorisation of Jy + Jyd / c; False if M is singular or non-finite."""
        if self.LU is not None and self.lu_c == c:
            return True
        self.stats.factorisations += 1
        self.lu_c = c
        try:
            self.LU = self.linear.refactor(self.M.at(c))
            return True
        except (np.linalg.LinAlgError, DomainError) as exc:
            self.LU = None
            self.failure = f"iteration matrix not factorisable ({exc})"
            return False

    # -- Newton ------------------------------------------------------------------------------------

    def _newton(self, t_new, y_pred, c, psi, weight):
        """Simplified Newton on G(d) = F(t_new, y_pred + d, (psi + d) / c) = 0 (scipy's rate test)."""
        d = np.zeros_like(y_pred)
        y = y_pred.copy()
        dy_norm_old = None
        converged = False
        k = 0
        for k in range(NEWTON_MAXITER):
            try:
                F = self._residual(t_new, y, (psi + d) / c)
            except DomainError as exc:
                self.failure = f"residual out of domain ({exc})"
                break
            if not np.all(np.isfinite(F)):
                self.failure = "non-finite residual"
                break
            self.last_residual = F
            if np.max(np.abs(F) / self.res_scale, initial=0.0) <= self.residual_tol:
                converged = True
                break
            dy = -self.LU.solve(F)
            if not np.all(np.isfinite(dy)):
                self.failure = "non-finite Newton correction"
                break
            dy_norm = _rms(dy / weight)
            rate = None if dy_norm_old is None else dy_norm / dy_norm_old
            if rate is not None and (rate >= 1 or rate ** (NEWTON_MAXITER - k) / (1 - rate) * dy_norm
                                     > self.newton_tol):
                self.failure = "Newton iteration diverging or converging too slowly"
                break
            if rate is not None:
                self.rate = (rate, c)
            elif self.rate is not None and 0.6 < c / self.rate[1] < 1.67:
                # first correction: bounded by the rate measured in earlier steps with these Jacobians
                # and a similar c (IDA keeps its `ss` the same way, CVODE its `crate`), taken as at least
                # MIN_CARRIED_RATE: a near-exact earlier iteration would otherwise let any first
                # correction pass (gas_blowdown then accepts poor solutions at its choking point)
                rate = max(self.rate[0], MIN_CARRIED_RATE)
            y += dy
            d += dy
            if dy_norm == 0 or (rate is not None and rate / (1 - rate) * dy_norm < self.newton_tol):
                converged = True
                break
            dy_norm_old = dy_norm
        else:
            self.failure = "Newton iteration did not converge"
        self.stats.newton_iterations += k + 1
        return converged, k + 1, y, d

    # -- one step ----------------------------------------------------------------------------------

    def _rescale(self, h_new: float, h: float) -> float:
        if h_new != h:
            change_D(self.D, self.order, h_new / h)
            self.n_equal_steps = 0
        return h_new

    def step(self, t_limit: float, left_limit: bool = False) -> BdfDense:
        """Take one accepted step ending at or before `t_limit`; return its dense output.

        If the step can reach t_limit (stretching by up to 10 %) it ends exactly there; if it would
        leave a short remainder the remaining interval is halved instead. With `left_limit` a step
        ending on t_limit evaluates the equations at the float just below it, so a discontinuous
        input there contributes its left-hand value. Raises SolverError if the step size would
        have to fall below dt_min.
        """
        t = self.t
        order = self.order
        h = self._rescale(min(self.h, self.dt_max), self.h)
        min_step = max(self.dt_min, 10 * np.spacing(abs(t)))
        current_jac = False
        if self.Jy is None:
            self._refresh_jacobians(t, self.y, self.yd)
            current_jac = True
        self.failure = ""
        self.last_residual = None
        while True:
            remaining = t_limit - t
            # Land exactly on t_limit when close; otherwise avoid leaving a sliver by halving the rest.
            landing = 1.1 * h >= remaining
            if landing:
                h = self._rescale(remaining, h)
            elif 2 * h > remaining:
                h = self._rescale(remaining / 2, h)
            t_new = t_limit if landing else t + h
            t_eval = np.nextafter(t_new, -np.inf) if landing and left_limit else t_new

            y_pred = np.sum(self.D[: order + 1], axis=0)
            psi = np.dot(self.D[1 : order + 1].T, GAMMA[1 : order + 1]) / ALPHA[order]
            c = h / ALPHA[order]
            weight = self.abs_tol + self.rtol * np.abs(y_pred)
            converged = False
            while True:
                if self._factor(c):
                    converged, n_iter, y_new, d = self._newton(t_eval, y_pred, c, psi, weight)
                if converged or current_jac:
                    break
                self._refresh_jacobians(t_eval, y_pred, psi / c)
                current_jac = True

            if not converged:
                self.stats.rejected_steps += 1
                self.rate = None
                h = self._shrink(h, 0.5, min_step, "Newton failure")
                continue

            safety = 0.9 * (2 * NEWTON_MAXITER + 1) / (2 * NEWTON_MAXITER + n_iter)
            weight = self.abs_tol + self.rtol * np.abs(y_new)
            scaled_error = ERROR_CONST[order] * d / weight
            error_norm = _rms(scaled_error[self.error_mask])
            if error_norm > 1:
                self.stats.rejected_steps += 1
                self.rate = None  # a converged but inaccurate step: no shortcut on its retry
                self.failure = "local error test failed"
                factor = max(MIN_FACTOR, safety * error_norm ** (-1 / (order + 1)))
                h = self._shrink(h, factor, min_step, "error test failure", scaled_error)
                continue
            break

        return self._accept(t_new, y_new, (psi + d) / c, d, h, weight, error_norm, safety)

    def _shrink(self, h: float, factor: float, min_step: float, why: str, scaled_error=None) -> float:
        h_new = h * factor
        if h_new < min_step:
            raise self._too_small(h_new, why, scaled_error)
        return self._rescale(h_new, h)

    def _accept(self, t_new, y_new, yd_new, d, h, weight, error_norm, safety) -> BdfDense:
        D, order = self.D, self.order
        t_old = self.t
        self.t, self.y, self.yd, self.h = float(t_new), y_new, yd_new, float(h)
        self.n_equal_steps += 1
        # d = D^{k+1} y_{n+1} in the new history: update all differences (scipy's recurrence).
        D[order + 2] = d - D[order + 1]
        D[order + 1] = d
        for i in reversed(range(order + 1)):
            D[i] += D[i + 1]
        dense = BdfDense(t_old, self.t, h, order, D[: order + 1].copy())

        if self.n_equal_steps < order + 1:
            return dense
        mask = self.error_mask
        if order > 1:
            error_m_norm = _rms((ERROR_CONST[order - 1] * D[order] / weight)[mask])
        else:
            error_m_norm = np.inf
        if order < self.max_order:
            error_p_norm = _rms((ERROR_CONST[order + 1] * D[order + 2] / weight)[mask])
        else:
            error_p_norm = np.inf
        error_norms = np.array([error_m_norm, error_norm, error_p_norm])
        with np.errstate(divide="ignore"):
            factors = error_norms ** (-1 / np.arange(order, order + 3))
        self.order = order + int(np.argmax(factors)) - 1
        factor = min(MAX_FACTOR, safety * np.max(factors))
        self.h = h * factor
        change_D(D, self.order, factor)
        self.n_equal_steps = 0
        return dense

    def _too_small(self, h: float, why: str, scaled_error) -> SolverError:
        """A SolverError naming the time and the components with the largest error or residual."""
        parts = [f"step size {h:.3g} s below dt_min {self.dt_min:.3g} s after {why}"]
        if self.failure:
            parts.append(self.failure)
        F = self.last_residual
        names = getattr(self.problem, "unknown_names", None)

        def name(i):
            return names[i] if names is not None else f"y[{i}]"

        if scaled_error is not None:
            top = np.argsort(-np.abs(scaled_error))[:3]
            parts.append("largest scaled errors: " + ", ".join(f"{name(i)} {scaled_error[i]:.3g}" for i in top))
        elif F is not None:
            r = np.abs(F) / self.res_scale
            top = np.argsort(-r)[:3]
            parts.append("largest scaled residuals: " + ", ".join(f"F[{i}] {r[i]:.3g}" for i in top))
        worst = []
        describe = getattr(self.problem, "describe_worst", None)
        if describe is not None and F is not None:
            worst = list(describe(F))
        return SolverError("; ".join(parts), worst=worst, t=self.t, y=self.y.copy())

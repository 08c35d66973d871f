"""Damped Newton with bounds, domain errors, failure reports and the pseudo-transient fallback."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from hitecc.errors import DomainError, SolverError, WorstResidual
from hitecc.solve.newton import NewtonOptions, NewtonStats, _newton, newton_solve

ONE = np.ones(1)
FREE = (np.full(1, -np.inf), np.full(1, np.inf))


class Scalar:
    """A scalar problem f(z) = 0 with its exact derivative; records every evaluated z."""

    def __init__(self, f, df):
        self.f, self.df = f, df
        self.seen: list[float] = []
        self.domain_errors = 0

    def fun(self, z):
        self.seen.append(float(z[0]))
        try:
            return np.array([self.f(float(z[0]))])
        except DomainError:
            self.domain_errors += 1
            raise

    def jac(self, z):
        return sp.csc_matrix([[self.df(float(z[0]))]])


def test_smooth_problem_converges_reusing_the_jacobian():
    p = Scalar(lambda z: z * z - 2.0, lambda z: 2.0 * z)
    z, stats = newton_solve(p.fun, p.jac, np.array([1.0]), ONE, ONE, *FREE)
    assert z[0] == pytest.approx(np.sqrt(2.0), abs=1e-9)  # |F| < tol = 1e-9 at exit
    assert stats.iterations <= 10
    assert stats.jacobians <= 3  # the factorisation is reused while |F| falls fast
    assert stats.residual_evaluations == len(p.seen)
    assert stats.factorisations >= stats.jacobians >= 1


def test_already_converged_start_costs_one_evaluation():
    p = Scalar(lambda z: z - 3.0, lambda z: 1.0)
    z, stats = newton_solve(p.fun, p.jac, np.array([3.0]), ONE, ONE, *FREE)
    assert z[0] == 3.0
    assert stats.iterations == 0 and stats.jacobians == 0 and stats.residual_evaluations == 1


def test_step_outside_bounds_is_clipped_and_converges():
    # Newton from z = 3 on atan(z - 1) jumps to z = -2.5, below the lower bound 0.
    p = Scalar(lambda z: np.arctan(z - 1.0), lambda z: 1.0 / (1.0 + (z - 1.0) ** 2))
    lower, upper = np.zeros(1), np.full(1, 10.0)
    z, _ = newton_solve(p.fun, p.jac, np.array([3.0]), ONE, ONE, lower, upper)
    assert z[0] == pytest.approx(1.0, abs=1e-9)
    assert min(p.seen) >= 0.0  # never evaluated outside the bounds
    assert min(p.seen) < 1e-9  # ... because the overshooting step was clipped onto the bound


def test_start_outside_bounds_is_clipped_inside():
    p = Scalar(lambda z: np.log(z), lambda z: 1.0 / z)  # root z = 1, undefined for z <= 0
    z, _ = newton_solve(p.fun, p.jac, np.array([-5.0]), ONE, ONE, np.zeros(1), np.full(1, 4.0))
    assert z[0] == pytest.approx(1.0, abs=1e-9)
    assert all(0.0 < s <= 4.0 for s in p.seen)


def test_upper_bound_respected_in_two_unknowns():
    # x^2 + y^2 = 2, x = y (root (1, 1)); from (0.1, 0.2) Newton's first step overshoots past 4
    def fun(z):
        seen.append(z.copy())
        return np.array([z[0] ** 2 + z[1] ** 2 - 2.0, z[0] - z[1]])

    def jac(z):
        return sp.csc_matrix([[2 * z[0], 2 * z[1]], [1.0, -1.0]])

    seen: list[np.ndarray] = []
    upper = np.full(2, 4.0)
    z, _ = newton_solve(fun, jac, np.array([0.1, 0.2]), np.ones(2), np.ones(2), np.zeros(2), upper)
    np.testing.assert_allclose(z, [1.0, 1.0], atol=1e-9)
    assert np.all(np.array(seen) <= 4.0)


def test_domain_error_halves_the_step():
    def f(z):
        if z < 0.0:
            raise DomainError("sqrt of a negative number")
        return np.sqrt(z) - 1.0

    p = Scalar(f, lambda z: 0.5 / np.sqrt(z))
    z, _ = newton_solve(p.fun, p.jac, np.array([100.0]), ONE, ONE, *FREE)
    assert z[0] == pytest.approx(1.0, abs=1e-9)
    assert p.domain_errors >= 1  # the full step from z = 100 goes to z = -80


def test_non_finite_residual_is_treated_like_a_domain_error():
    p = Scalar(lambda z: np.sqrt(z) - 1.0 if z >= 0 else np.nan, lambda z: 0.5 / np.sqrt(z))
    z, _ = newton_solve(p.fun, p.jac, np.array([100.0]), ONE, ONE, *FREE)
    assert z[0] == pytest.approx(1.0, abs=1e-9)


def test_no_root_raises_solver_error_naming_the_worst_residuals():
    p = Scalar(lambda z: z * z + 1.0, lambda z: 2.0 * z)

    def describe(r):
        return [WorstResidual("elements.heater", "balance", float(r[0]), 1.0)]

    with pytest.raises(SolverError) as info:
        newton_solve(p.fun, p.jac, np.array([1.0]), ONE, ONE, *FREE, describe=describe, what="toy trim")
    err = info.value
    assert "toy trim did not converge" in err.message
    assert "pseudo-transient" in err.message
    assert [(w.owner, w.equation) for w in err.worst] == [("elements.heater", "balance")]
    assert err.worst[0].value >= 1.0  # z^2 + 1 >= 1 everywhere
    assert err.y is not None and err.y.shape == (1,)
    assert "elements.heater.balance" in err.format()


def test_residual_undefined_at_the_start_is_reported():
    def fun(z):
        raise DomainError("never defined")

    with pytest.raises(SolverError):
        newton_solve(fun, lambda z: sp.eye(1, format="csc"), np.zeros(1), ONE, ONE, *FREE)


def cubic():
    # The classic Newton cycle: z^3 - 2 z + 2 from z = 0 (only real root z = -1.7693).
    return Scalar(lambda z: z**3 - 2.0 * z + 2.0, lambda z: 3.0 * z * z - 2.0)


def test_pseudo_transient_fallback_solves_what_newton_cannot():
    p = cubic()
    rs = np.full(1, 0.01)
    plain = NewtonStats()
    with pytest.raises(SolverError):  # line-searched Newton stalls at the local minimum of |F|
        _newton(p.fun, p.jac, np.zeros(1), ONE, rs, *FREE, NewtonOptions(watchdog_steps=0), plain)
    z, stats = newton_solve(p.fun, p.jac, np.zeros(1), ONE, rs, *FREE, NewtonOptions(watchdog_steps=0))
    assert z[0] == pytest.approx(-1.7692923542386314, abs=1e-9)
    assert stats.iterations > plain.iterations  # Newton's iterations, then the fallback's


def test_failed_line_search_is_retried_once_not_until_max_iter():
    """After a failed line search Newton retries with a fresh Jacobian once, then gives up.

    ENGINE BUG (reported): the retry condition in `_newton` (`lu is not None and
    stats.jacobians and r_new is not None`) is always true, so on the cubic it recomputes
    the same Jacobian at the same stalled point z = 0.8143 for 46 iterations and reports
    "no convergence in 50 iterations" instead of failing fast with "line search failed".
    """
    p = cubic()
    at: list[float] = []

    def jac(z):
        at.append(float(z[0]))
        return p.jac(z)

    with pytest.raises(SolverError):
        _newton(p.fun, jac, np.zeros(1), ONE, ONE, *FREE, NewtonOptions(watchdog_steps=0), NewtonStats())
    same_point = max(at.count(z) for z in set(at))
    assert same_point <= 2, f"{same_point} Jacobians evaluated at the same iterate"


def test_pseudo_transient_fallback_from_a_singular_start():
    """z^3 = 1 from z = 0: the Jacobian is singular at the start, so Newton fails at once and
    only the fallback can move. Its path z' = -(z^3 - 1) falls monotonically to the root,
    the easiest case for pseudo-transient continuation, with unit scales.

    ENGINE BUG (reported): with the fixed initial pseudo-step dtau = 1e-3 (in units of
    z_scale / r_scale) and pure SER growth, the fallback needs 1010 iterations here (and 6809
    for atan(z) from z = 10), more than its 400, so newton_solve gives up.
    """
    p = Scalar(lambda z: z**3 - 1.0, lambda z: 3.0 * z * z)
    z, _ = newton_solve(p.fun, p.jac, np.zeros(1), ONE, ONE, *FREE)
    assert z[0] == pytest.approx(1.0, abs=1e-9)


def test_far_start_on_atan_converges():
    # Undamped Newton on atan(z) diverges from |z0| > 1.39; the line search brings it home.
    p = Scalar(np.arctan, lambda z: 1.0 / (1.0 + z * z))
    z, _ = newton_solve(p.fun, p.jac, np.array([10.0]), ONE, ONE, *FREE)
    assert abs(z[0]) < 1e-9


def test_stats_add():
    a = NewtonStats(1, 2, 3, 4)
    a.add(NewtonStats(10, 20, 30, 40))
    assert (a.iterations, a.jacobians, a.factorisations, a.residual_evaluations) == (11, 22, 33, 44)


def test_watchdog_steps_get_newton_out_of_the_cycle():
    """Non-monotone full steps when the line search fails: the cubic's Newton cycle is left and
    plain Newton (no pseudo-transient fallback) reaches the root."""
    p = cubic()
    z = _newton(p.fun, p.jac, np.zeros(1), ONE, ONE, *FREE, NewtonOptions(), NewtonStats())
    assert z[0] == pytest.approx(-1.7692923542386314, abs=1e-9)


def _himmelblau(z):
    """Himmelblau's system: roots in closed form include (3, 2)."""
    return np.array([z[0] ** 2 + z[1] - 11.0, z[0] + z[1] ** 2 - 7.0])


def _himmelblau_jacobian(z):
    return sp.csc_matrix([[2.0 * z[0], 1.0], [1.0, 2.0 * z[1]]])


@pytest.mark.parametrize("updates", [True, False])
def test_stale_factorisation_with_broyden_updates_converges_faster(updates, monkeypatch):
    """From a factorisation of another point (an earlier solve's), the good Broyden updates make the
    iteration superlinear: fewer iterations than the chord iteration, no new Jacobian, the same root."""
    from hitecc.solve import newton
    from hitecc.solve.linear import factorize

    if not updates:
        monkeypatch.setattr(newton._Broyden, "MAX_UPDATES", 0)
    stale = {"lu": factorize(_himmelblau_jacobian(np.array([3.3, 2.3])))}
    options = NewtonOptions(tol=1e-12, reuse_ratio=0.95, inherited_reuse_ratio=0.95)  # keep the stale one
    z, stats = newton_solve(_himmelblau, _himmelblau_jacobian, np.array([3.2, 2.2]), np.ones(2), np.ones(2),
                            np.full(2, -np.inf), np.full(2, np.inf), options, lu_cache=stale)
    np.testing.assert_allclose(z, [3.0, 2.0], rtol=0, atol=1e-11)
    assert stats.jacobians == 0
    chord_iterations = 14  # this start: the chord iteration's count (the test without updates checks it)
    if updates:
        assert stats.iterations <= chord_iterations - 4
    else:
        assert stats.iterations == chord_iterations

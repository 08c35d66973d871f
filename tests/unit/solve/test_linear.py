"""Sparse LU backends behind factorize() / LinearSolver: accuracy, errors, refactorisation, caching."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from hitecc.errors import DomainError
from hitecc.solve import linear
from hitecc.solve.linear import IterationMatrix, LinearSolver, available_backends, default_backend, factorize

BACKENDS = available_backends()
SIZES = (1, 7, 40, 300)


def random_system(n: int, seed: int, density: float = 0.05) -> sp.csc_matrix:
    """A random sparse nonsymmetric matrix with a nonzero diagonal (well conditioned, seeded)."""
    rng = np.random.default_rng(seed)
    r = sp.random(n, n, density=density, random_state=rng, data_rvs=rng.standard_normal, format="csc")
    d = sp.diags(rng.choice([-1.0, 1.0], n) * (2.0 + rng.uniform(0.0, 1.0, n)))
    return (r + d).tocsc()


def relative_residual(a, x, b) -> float:
    return float(np.linalg.norm(a @ x - b) / np.linalg.norm(b))


@pytest.fixture(autouse=True)
def _fresh(monkeypatch):
    monkeypatch.delenv(linear.ENV_VAR, raising=False)
    linear.clear_cache()
    yield
    linear.clear_cache()


def test_the_backends_expected_here_are_available():
    assert {"dense", "superlu"} <= set(BACKENDS)
    assert ("klu" in BACKENDS) == (linear.kvxopt is not None)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("n", SIZES)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_random_sparse_nonsymmetric_systems_are_solved(backend, n, seed):
    a = random_system(n, seed)
    assert n < 7 or abs(a - a.T).max() > 0  # really nonsymmetric
    b = np.random.default_rng(100 + seed).standard_normal(n)
    lu = LinearSolver(backend=backend).refactor(a)
    assert lu.backend == backend
    assert relative_residual(a, lu.solve(b), b) < 1e-10


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("n", SIZES)
def test_transposed_solves(backend, n):
    """A^T x = b from the factors of A (the quasi-Newton updates of hitecc.solve.newton use it)."""
    a = random_system(n, 5)
    b = np.random.default_rng(6).standard_normal(n)
    x = LinearSolver(backend=backend).refactor(a).solve_transposed(b)
    assert relative_residual(a.T, x, b) < 1e-10


@pytest.mark.parametrize("backend", BACKENDS)
def test_several_right_hand_sides_at_once(backend):
    a = random_system(80, 3)
    b = np.random.default_rng(4).standard_normal((80, 3))
    x = LinearSolver(a, backend=backend).solve(b)
    assert x.shape == (80, 3)
    assert np.linalg.norm(a @ x - b) / np.linalg.norm(b) < 1e-10


def singular_matrices(n: int):
    """Matrices that are singular in floating point: every LU meets an exactly zero pivot.

    (Like SuperLU before, the sparse backends detect exactly zero pivots only; the dense one also
    rejects a pivot ratio below 1e-14 on the equilibrated matrix, see test_equilibration.py.)
    """
    a = random_system(n, 5).tolil()
    a[:, n // 2] = 0.0
    yield "empty column", a.tocsc()
    a = random_system(n, 6).tolil()
    a[n // 3, :] = 0.0
    yield "empty row", a.tocsc()
    a = random_system(n, 7).tolil()
    a[:, 1] = 0.0
    a[:, 2] = 0.0
    a[0, 1], a[0, 2] = 1.0, 2.0  # two columns with entries in one row only: structural rank n - 1
    yield "two columns in one row", a.tocsc()
    a = random_system(n, 8)
    a.data[:] = 0.0
    yield "all zero values", a
    if n <= 10:
        a = random_system(n, 9).toarray()
        a[-1] = a[0]
        yield "equal rows", sp.csc_matrix(a)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("n", [5, 120])
def test_singular_matrix_raises_linalgerror(backend, n):
    for name, a in singular_matrices(n):
        with pytest.raises(np.linalg.LinAlgError):
            LinearSolver(backend=backend).refactor(a)
            pytest.fail(name)


@pytest.mark.parametrize("n", [5, 120])
def test_factorize_raises_linalgerror_on_singular(n):
    for name, a in singular_matrices(n):
        with pytest.raises(np.linalg.LinAlgError):
            factorize(a)
            pytest.fail(name)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_entry_raises_domainerror(backend, bad):
    a = random_system(90, 7)
    a.data[3] = bad
    with pytest.raises(DomainError):
        LinearSolver(backend=backend).refactor(a)
    with pytest.raises(DomainError):
        factorize(a)


@pytest.mark.parametrize("backend", BACKENDS)
def test_refactorisation_with_the_same_pattern_matches_a_fresh_factorisation(backend):
    a = random_system(250, 8)
    rng = np.random.default_rng(9)
    b = rng.standard_normal(250)
    solver = LinearSolver(backend=backend)
    first = solver.refactor(a)
    x_first = first.solve(b)
    for k in range(3):
        a2 = a.copy()
        a2.data *= 1.0 + 0.3 * rng.uniform(-1.0, 1.0, a2.nnz)  # new values, same pattern
        x_re = solver.refactor(a2).solve(b)
        x_fresh = LinearSolver(backend=backend).refactor(a2).solve(b)
        assert np.allclose(x_re, x_fresh, rtol=1e-12, atol=1e-14 * np.abs(x_fresh).max())
        assert relative_residual(a2, x_re, b) < 1e-10
        assert np.array_equal(solver.solve(b), x_re)  # solver.solve uses the latest factorisation
        assert solver.factorisations == k + 2
    assert solver.analyses == 1
    # an earlier factorisation is not disturbed by the later ones
    assert np.array_equal(first.solve(b), x_first)


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_new_pattern_starts_a_new_analysis(backend):
    solver = LinearSolver(backend=backend)
    for seed, n in [(10, 150), (11, 150), (12, 90)]:
        a = random_system(n, seed)
        b = np.ones(n)
        assert relative_residual(a, solver.refactor(a).solve(b), b) < 1e-10
    assert solver.analyses == 3


@pytest.mark.parametrize("backend", BACKENDS)
def test_refactor_after_a_singular_matrix_recovers(backend):
    solver = LinearSolver(backend=backend)
    a = random_system(100, 13)
    solver.refactor(a)
    singular = a.copy()
    singular.data[:] = 0.0  # same pattern, all zero
    with pytest.raises(np.linalg.LinAlgError):
        solver.refactor(singular)
    with pytest.raises(RuntimeError):
        solver.solve(np.ones(100))
    b = np.ones(100)
    assert relative_residual(a, solver.refactor(a).solve(b), b) < 1e-10


def test_factorize_reuses_the_analysis_of_a_known_pattern():
    a = random_system(200, 14)
    b = np.ones(200)
    x1 = factorize(a).solve(b)
    a2 = a.copy()
    a2.data *= 2.0
    lu2 = factorize(a2)
    assert np.allclose(lu2.solve(b), x1 / 2.0, rtol=1e-12)
    (solver,) = linear._cache
    assert solver.analyses == 1 and solver.factorisations == 2
    factorize(random_system(200, 15))  # another pattern, another solver
    assert len(linear._cache) == 2
    for seed in range(16, 16 + linear.CACHE_SIZE):
        factorize(random_system(200, seed))
    assert len(linear._cache) == linear.CACHE_SIZE


def test_factorize_accepts_non_canonical_and_other_formats():
    a = random_system(70, 17)
    b = np.ones(70)
    coo = a.tocoo()
    dup = sp.coo_matrix((np.r_[coo.data, 0.5 * coo.data[:5]], (np.r_[coo.row, coo.row[:5]],
                                                                   np.r_[coo.col, coo.col[:5]])), shape=a.shape)
    expected = dup.toarray()
    for m in (a.tocsr(), coo, dup, sp.csc_array(a), dup.tocsc()):
        x = factorize(m).solve(b)
        assert np.linalg.norm(m.toarray() @ x - b) < 1e-10 * np.linalg.norm(b)
    assert np.allclose(expected @ factorize(dup.tocsc()).solve(b), b)


def test_default_backend_by_size_and_environment(monkeypatch):
    assert default_backend(linear.DENSE_LIMIT) == "dense"
    assert default_backend(linear.DENSE_LIMIT + 1) == ("klu" if "klu" in BACKENDS else "superlu")
    assert factorize(random_system(10, 18)).backend == "dense"
    monkeypatch.setenv(linear.ENV_VAR, "superlu")
    assert default_backend(5) == "superlu"
    assert factorize(random_system(10, 18)).backend == "superlu"
    monkeypatch.setenv(linear.ENV_VAR, "nonsense")
    with pytest.raises(ValueError, match=linear.ENV_VAR):
        factorize(random_system(10, 18))


def test_without_kvxopt_superlu_is_the_fallback(monkeypatch):
    monkeypatch.setattr(linear, "kvxopt", None)
    assert "klu" not in available_backends()
    assert default_backend(10_000) == "superlu"
    with pytest.raises(ValueError):
        LinearSolver(backend="klu")
    a = random_system(100, 19)
    lu = factorize(a)
    assert lu.backend == "superlu"
    assert relative_residual(a, lu.solve(np.ones(100)), np.ones(100)) < 1e-10


def test_empty_and_non_square_matrices():
    assert factorize(sp.csc_matrix((0, 0))).solve(np.zeros(0)).shape == (0,)
    with pytest.raises(ValueError, match="square"):
        factorize(sp.csc_matrix((3, 4)))


def test_iteration_matrix_keeps_one_pattern_and_the_values_of_the_plain_sum():
    rng = np.random.default_rng(20)
    jy = random_system(60, 21, density=0.1)
    jyd = (sp.random(60, 60, density=0.05, random_state=rng, format="csc") + sp.eye(60, format="csc")).tocsc()
    jy.data[0] = 0.0  # an explicit zero in Jy stays in the pattern
    i, j = 7, 7
    jyd[i, j] = -0.5 * jy[i, j]  # Jy + Jyd / c cancels exactly at c = 0.5
    stored = {(r, c) for m in (jy, jyd) for r, c in zip(*m.nonzero(), strict=True)}
    stored |= {(int(jy.indices[0]), 0)}
    it = IterationMatrix(jy, jyd)
    assert it.nnz == len(stored)
    for c in (0.5, 1e-3, 3e-2, 1.0):
        m = it.at(c)
        assert m.has_canonical_format and m.nnz == it.nnz
        assert np.array_equal(m.indptr, it.indptr) and np.array_equal(m.indices, it.indices)
        plain = (jy + jyd * (1.0 / c)).tocsc()
        assert abs(m - plain).max() == 0.0
    assert it.at(0.5)[i, j] == 0.0 and (jy + jyd * 2.0).nnz < it.nnz  # the plain sum drops it
    solver = LinearSolver()
    b = np.ones(60)
    for c in (1e-3, 3e-2, 1.0):
        m = it.at(c)
        assert relative_residual(m, solver.refactor(m).solve(b), b) < 1e-10
    assert solver.analyses == 1


def test_iteration_matrix_update_copies_values_when_the_patterns_stay():
    jy = random_system(40, 22)
    jyd = sp.eye(40, format="csc")
    it = IterationMatrix(jy, jyd)
    indices = it.indices
    jy2 = jy.copy()
    jy2.data *= 3.0
    assert it.update(jy2, 2.0 * jyd) is True
    assert it.indices is indices
    assert abs(it.at(0.1) - (jy2 + 2.0 * jyd * 10.0)).max() == 0.0
    other = random_system(40, 23)
    assert it.update(other, jyd) is False  # a new pattern: rebuilt
    assert abs(it.at(0.1) - (other + jyd * 10.0)).max() == 0.0
    with pytest.raises(ValueError, match="shape"):
        it.update(jy, sp.eye(41, format="csc"))


def badly_scaled_system(seed: int):
    """Rows scaled over 8 decades and columns over 4 (like pressures, flows and enthalpies together)."""
    rng = np.random.default_rng(seed)
    a = random_system(400, seed)
    a = (sp.diags(10.0 ** rng.uniform(-5, 3, 400)) @ a @ sp.diags(10.0 ** rng.uniform(-2, 2, 400))).tocsc()
    x_true = rng.standard_normal(400)
    return a, x_true, a @ x_true


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("seed", [0, 1])
def test_badly_scaled_systems_are_solved_accurately(backend, seed):
    a, x_true, b = badly_scaled_system(seed)
    x = LinearSolver(a, backend=backend).solve(b)
    assert np.linalg.norm(x - x_true) / np.linalg.norm(x_true) < 1e-8


@pytest.mark.skipif("klu" not in BACKENDS, reason="kvxopt not installed")
def test_klu_iterative_refinement_reaches_a_componentwise_backward_error_of_a_few_eps(monkeypatch):
    a, x_true, b = badly_scaled_system(2)

    def berr(x):
        return np.max(np.abs(a @ x - b) / (abs(a) @ np.abs(x) + np.abs(b)))

    refined = LinearSolver(a, backend="klu").solve(b)
    monkeypatch.setattr(linear, "KLU_REFINE", 0)
    raw = LinearSolver(a, backend="klu").solve(b)
    assert berr(refined) < 1e-15 < berr(raw)
    assert np.linalg.norm(refined - x_true) < np.linalg.norm(raw - x_true)

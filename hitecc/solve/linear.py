"""Sparse linear solves behind one small interface.

`factorize(matrix)` returns an object with `.solve(rhs)`; it raises
numpy.linalg.LinAlgError if the matrix is singular and DomainError if an
entry is not finite. The rest of the engine only ever calls this, so the
backend can change in one place. Backends (docs/linear-solvers.md has the
measurements behind the choice):

- "dense": LAPACK getrf/getrs (scipy.linalg.lu_factor), up to DENSE_LIMIT unknowns, of the
  equilibrated matrix R A C (rows, then columns, scaled by powers of two to a max-abs entry
  near 1); also rejects numerically singular matrices (pivot ratio below PIVOT_RATIO = 1e-14 on
  the equilibrated matrix, so the verdict does not depend on the units of rows or columns).
- "klu": SuiteSparse KLU through the optional package kvxopt, used above
  DENSE_LIMIT when kvxopt is importable. Its symbolic analysis (BTF + AMD
  ordering) depends on the sparsity pattern only, so it is done once per
  pattern and every later factorisation with that pattern is numeric only.
  Each solve adds one step of iterative refinement when needed (KLU_REFINE).
- "superlu": scipy's SuperLU (splu, COLAMD ordering), the fallback without kvxopt,
  exactly as before (scipy cannot keep an analysis between matrices; reusing
  the column order through a pre-permuted matrix was measured and gained nothing).

`LinearSolver` keeps the analysis of one pattern: `solver.refactor(matrix)`
factorises new values (a new analysis only if the pattern changed) and
returns a `Factorization`. `factorize()` goes through a small cache of
solvers keyed by pattern, so repeated calls with the same pattern (the BDF
iteration matrix when only c changed) skip the analysis too. Every returned
`Factorization` stays valid after later refactorisations.

`IterationMatrix(jy, jyd).at(c)` builds Jy + Jyd / c on one fixed pattern
(scipy's `+` drops entries that cancel to exactly zero, so the pattern of
the plain sum can change from one Jacobian to the next).

The environment variable HITECC_LINEAR_SOLVER (dense, klu or superlu) forces
one backend for every size, for comparisons.
"""

from __future__ import annotations

import os
import threading
import warnings

import numpy as np
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from hitecc.errors import DomainError

try:  # optional: SuiteSparse KLU (pip install kvxopt)
    import kvxopt
    import kvxopt.klu
except ImportError:  # pragma: no cover - depends on the environment
    kvxopt = None

# Up to this size the dense LU: KLU would save a few tens of microseconds per factorisation (see
# docs/linear-solvers.md), but only the dense LU also catches numerically singular matrices.
DENSE_LIMIT = 60
# The dense LU calls a matrix singular when its smallest pivot is below this fraction of its largest,
# on the equilibrated matrix (rows and columns scaled to a max-abs entry near 1): scale-invariant.
PIVOT_RATIO = 1e-14
# Iterative-refinement steps per KLU solve. KLU pivots with a threshold (0.001, diagonal preferred) and
# scales rows; on our badly scaled pipe matrices that leaves residuals 5-200x SuperLU's, which shows
# in weakly determined unknowns (trimmed junction enthalpies: 5e-8 relative error instead of 1e-10).
# One step (a product with the matrix and a second solve) brings them to SuperLU's level or better;
# it is skipped when the componentwise backward error is already below KLU_BERR (thermal networks).
KLU_REFINE = 1
KLU_BERR = 4 * np.finfo(float).eps
# Solvers (patterns) kept by factorize(); the engine uses one or two patterns at a time.
CACHE_SIZE = 4
ENV_VAR = "HITECC_LINEAR_SOLVER"
BACKENDS = ("dense", "klu", "superlu")


def available_backends() -> tuple[str, ...]:
    """The backends that can run here ("klu" needs kvxopt)."""
    return tuple(b for b in BACKENDS if b != "klu" or kvxopt is not None)


def default_backend(n: int) -> str:
    """The backend factorize() uses for an n x n matrix (HITECC_LINEAR_SOLVER overrides it)."""
    forced = os.environ.get(ENV_VAR, "").strip().lower()
    if forced:
        if forced not in available_backends():
            raise ValueError(f"{ENV_VAR}={forced!r}: expected one of {', '.join(available_backends())}")
        return forced
    if n <= DENSE_LIMIT:
        return "dense"
    return "klu" if kvxopt is not None else "superlu"


def _canonical_csc(matrix) -> sp.csc_matrix:
    """CSC with sorted row indices and no duplicates (a copy only if the input is not already so)."""
    csc = matrix if isinstance(matrix, sp.csc_matrix) else sp.csc_matrix(matrix)
    if csc.shape[0] != csc.shape[1]:
        raise ValueError(f"matrix must be square, got shape {csc.shape}")
    if not csc.has_canonical_format:
        csc = csc.copy()
        csc.sum_duplicates()
    if not np.isfinite(csc.data).all():
        raise DomainError("non-finite entry in the Jacobian")
    return csc


class Factorization:
    """An LU factorisation of one matrix; `solve` may be called many times."""

    backend = ""

    def __init__(self, shape):
        self.shape = shape

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def solve_transposed(self, rhs: np.ndarray) -> np.ndarray:
        """x with A^T x = rhs."""
        raise NotImplementedError


class _Empty(Factorization):
    backend = "empty"

    def solve(self, rhs):
        return np.array(rhs, dtype=float)

    def solve_transposed(self, rhs):
        return np.array(rhs, dtype=float)


def equilibrate(a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(R A C, r, c): rows, then columns, scaled by powers of two to a max-abs entry in [0.5, 1).

    r_i = 2^-e_i with max_j |A_ij| = m 2^e_i (m in [0.5, 1)), then c_j likewise for the row-scaled
    matrix (LAPACK's xGEEQUB). Powers of two make the scaling exact: R A C holds A's digits, and
    A x = b becomes (R A C) y = R b, x = C y. Raises LinAlgError if a row or a column is all zero
    (or below the smallest normal number, where 2^-e would overflow).
    """
    absa = np.abs(a)
    rmax = absa.max(axis=1)
    if not rmax.min() >= _TINY:
        raise np.linalg.LinAlgError(f"singular matrix (row {int(np.argmin(rmax))} is zero)")
    r = np.ldexp(1.0, -np.frexp(rmax)[1])
    absa *= r[:, None]
    cmax = absa.max(axis=0)
    if not cmax.min() >= _TINY:
        raise np.linalg.LinAlgError(f"singular matrix (column {int(np.argmin(cmax))} is zero)")
    c = np.ldexp(1.0, -np.frexp(cmax)[1])
    return a * r[:, None] * c[None, :], r, c


_TINY = np.finfo(float).tiny


class _Dense(Factorization):
    """LAPACK LU of the equilibrated matrix R A C (see `equilibrate`), so that its pivot check
    (PIVOT_RATIO) does not depend on the units of the equations or the unknowns."""

    backend = "dense"

    def __init__(self, csc: sp.csc_matrix):
        super().__init__(csc.shape)
        scaled, self._r, self._c = equilibrate(csc.toarray())
        with warnings.catch_warnings():  # singularity is checked below and reported by name
            warnings.simplefilter("ignore", scipy.linalg.LinAlgWarning)
            self._lu = scipy.linalg.lu_factor(scaled, overwrite_a=True, check_finite=False)
        # lu_factor does not raise on singular matrices: check the pivots (of the scaled matrix,
        # whose entries are at most 1 in magnitude in every row and column).
        piv = np.abs(np.diag(self._lu[0]))
        if not piv.min() >= PIVOT_RATIO * piv.max():
            raise np.linalg.LinAlgError("singular matrix")

    def solve(self, rhs):
        rhs = np.asarray(rhs, dtype=float)
        if rhs.ndim == 1:
            return self._c * scipy.linalg.lu_solve(self._lu, self._r * rhs, check_finite=False)
        return self._c[:, None] * scipy.linalg.lu_solve(self._lu, self._r[:, None] * rhs, check_finite=False)

    def solve_transposed(self, rhs):
        # A = R^-1 S C^-1 with S = R A C factorised: A^T x = b is x = R S^-T C b
        rhs = np.asarray(rhs, dtype=float)
        return self._r * scipy.linalg.lu_solve(self._lu, self._c * rhs, trans=1, check_finite=False)


class _SuperLU(Factorization):
    backend = "superlu"

    def __init__(self, csc: sp.csc_matrix):
        super().__init__(csc.shape)
        try:
            self._lu = spla.splu(csc, permc_spec="COLAMD")
        except RuntimeError as exc:  # "Factor is exactly singular"
            raise np.linalg.LinAlgError(str(exc)) from exc

    def solve(self, rhs):
        return self._lu.solve(np.asarray(rhs, dtype=float))

    def solve_transposed(self, rhs):
        return self._lu.solve(np.asarray(rhs, dtype=float), trans="T")


class _KLU(Factorization):
    """KLU factors plus the matrix itself, for iterative refinement (KLU_REFINE, KLU_BERR)."""

    backend = "klu"

    def __init__(self, kmat, symbolic, numeric, matrix: sp.csc_matrix):
        super().__init__(matrix.shape)
        self._kmat, self._symbolic, self._numeric = kmat, symbolic, numeric
        self._matrix = matrix
        self._abs = sp.csc_matrix((np.abs(matrix.data), matrix.indices, matrix.indptr), shape=matrix.shape)

    def _solve(self, rhs: np.ndarray, trans: str = "N") -> np.ndarray:
        b = kvxopt.matrix(rhs.reshape(rhs.shape[0], -1))
        # klu.solve reads only the size and type of the matrix argument, never its values.
        kvxopt.klu.solve(self._kmat, self._symbolic, self._numeric, b, trans=trans)
        return np.array(b).reshape(rhs.shape)

    def solve_transposed(self, rhs):
        # no refinement: the quasi-Newton update (its only user) needs no more than the factors give
        return self._solve(np.asarray(rhs, dtype=float), "T")

    def solve(self, rhs):
        rhs = np.asarray(rhs, dtype=float)
        x = self._solve(rhs)
        for _ in range(KLU_REFINE):
            r = rhs - self._matrix @ x
            # Componentwise backward error |r_i| / (|A| |x| + |b|)_i small enough: done (as LAPACK's xGERFS).
            if np.all(np.abs(r) <= KLU_BERR * (self._abs @ np.abs(x) + np.abs(rhs))):
                break
            x += self._solve(r)
        return x


class LinearSolver:
    """Factorises matrices of one sparsity pattern, keeping the pattern's analysis between them.

        solver = LinearSolver()
        lu = solver.refactor(M)        # analysis + numeric factorisation
        lu = solver.refactor(M_new)    # same pattern: numeric factorisation only
        x = lu.solve(b)                # or solver.solve(b): the latest factorisation

    A matrix with another pattern (or size) is accepted and starts a new analysis. `backend`
    fixes the backend; by default it follows `default_backend(n)`. Counters: `analyses`,
    `factorisations`.
    """

    def __init__(self, matrix=None, backend: str | None = None):
        if backend is not None and backend not in available_backends():
            raise ValueError(f"backend {backend!r} not available; have {', '.join(available_backends())}")
        self.requested_backend = backend
        self.backend = None
        self._pattern = None  # (shape, indptr, indices) of the analysed matrix
        self._analysis = None
        self.analyses = 0
        self.factorisations = 0
        self.factorization: Factorization | None = None
        if matrix is not None:
            self.refactor(matrix)

    def same_pattern(self, csc: sp.csc_matrix) -> bool:
        """True if `csc` (canonical CSC) has the pattern whose analysis this solver holds."""
        return self._pattern is not None and _same_pattern(self._pattern, csc)

    def refactor(self, matrix) -> Factorization:
        """LU-factorise `matrix`; raises LinAlgError if singular, DomainError if an entry is not finite."""
        csc = _canonical_csc(matrix)
        self.factorization = None
        n = csc.shape[0]
        backend = self.requested_backend or default_backend(n)
        if n == 0:
            self.factorization = _Empty(csc.shape)
            return self.factorization
        if backend != self.backend or not self.same_pattern(csc):
            self._analyse(csc, backend)
        f = self._numeric(csc)
        self.factorisations += 1
        self.factorization = f
        return f

    factorize = refactor

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """Solve with the latest factorisation."""
        if self.factorization is None:
            raise RuntimeError("LinearSolver.solve before a successful refactor()")
        return self.factorization.solve(rhs)

    # -- backends ----------------------------------------------------------------------------------

    def _analyse(self, csc: sp.csc_matrix, backend: str) -> None:
        self.backend = self._pattern = self._analysis = None
        analysis = None
        if backend == "klu":
            n = csc.shape[0]
            cols = np.repeat(np.arange(n), np.diff(csc.indptr))
            # kvxopt keeps the triplets in canonical CSC order, so later values map one to one.
            kmat = kvxopt.spmatrix(csc.data, csc.indices, cols, csc.shape)
            analysis = (kmat, kvxopt.klu.symbolic(kmat))
        self.backend = backend
        self._pattern = (csc.shape, csc.indptr.copy(), csc.indices.copy())
        self._analysis = analysis
        self.analyses += 1

    def _numeric(self, csc: sp.csc_matrix) -> Factorization:
        if self.backend == "dense":
            return _Dense(csc)
        if self.backend == "klu":
            kmat, symbolic = self._analysis
            kmat.V = kvxopt.matrix(csc.data)
            try:
                numeric = kvxopt.klu.numeric(kmat, symbolic)
            except ArithmeticError as exc:  # KLU_SINGULAR: a zero pivot
                raise np.linalg.LinAlgError(str(exc)) from exc
            shape, indptr, indices = self._pattern  # ours, never modified: share them
            matrix = sp.csc_matrix((csc.data.copy(), indices, indptr), shape=shape)
            return _KLU(kmat, symbolic, numeric, matrix)
        return _SuperLU(csc)


_cache: list[LinearSolver] = []
_cache_lock = threading.Lock()


def factorize(matrix: sp.spmatrix) -> Factorization:
    """LU-factorise a square sparse matrix; raises numpy.linalg.LinAlgError if singular.

    Reuses the analysis of an earlier matrix with the same pattern (see the module docstring).
    """
    csc = _canonical_csc(matrix)
    backend = default_backend(csc.shape[0])
    with _cache_lock:
        for i, solver in enumerate(_cache):
            if solver.backend == backend and solver.same_pattern(csc):
                _cache.append(_cache.pop(i))  # most recently used last
                break
        else:
            solver = LinearSolver()
            _cache.append(solver)
            del _cache[:-CACHE_SIZE]
        return solver.refactor(csc)


def clear_cache() -> None:
    """Forget the patterns factorize() has seen (tests; memory)."""
    with _cache_lock:
        _cache.clear()


class IterationMatrix:
    """M(c) = Jy + Jyd / c for many c, always on the same pattern: the union of both, zeros kept.

    scipy's sparse `+` drops entries that sum to exactly zero, so the pattern of the plain sum can
    change with the values; this one does not, so a LinearSolver keeps its analysis. The values
    are those of `(jy + jyd * (1.0 / c))` bit for bit. `update(jy, jyd)` takes new Jacobians;
    with the same input patterns (the finite-difference templates never change) it only copies
    values.
    """

    def __init__(self, jy, jyd):
        self._inputs = None
        self.update(jy, jyd)

    def update(self, jy, jyd) -> bool:
        """New (Jy, Jyd); True if their patterns were those of the last call (values copied only)."""
        jy, jyd = _canonical_pattern(jy), _canonical_pattern(jyd)
        if jy.shape != jyd.shape:
            raise ValueError(f"Jy {jy.shape} and Jyd {jyd.shape} differ in shape")
        if self._inputs is not None and _same_pattern(self._inputs[0], jy) and _same_pattern(self._inputs[1], jyd):
            self._vy[self._pos_y] = jy.data
            self._vd[self._pos_d] = jyd.data
            return True
        self.shape = jy.shape
        m, n = jy.shape
        key_y = _keys(jy)
        key_d = _keys(jyd)
        # Sorted union (column-major, rows ascending = canonical CSC). Both are sorted already, so a
        # stable sort (timsort: merges the two runs) is linear; np.union1d hashes and is ~10x slower.
        keys = np.concatenate((key_y, key_d))
        keys.sort(kind="stable")
        keys = keys[np.concatenate(([True], keys[1:] != keys[:-1]))] if len(keys) else keys
        cols = keys // m
        index = np.int32 if max(len(keys), m, n) < 2**31 else np.int64
        self.indices = (keys - cols * m).astype(index)
        self.indptr = np.concatenate(([0], np.cumsum(np.bincount(cols, minlength=n)))).astype(index)
        self._pos_y = np.searchsorted(keys, key_y)
        self._pos_d = np.searchsorted(keys, key_d)
        self._vy = np.zeros(len(keys))
        self._vy[self._pos_y] = jy.data
        self._vd = np.zeros(len(keys))
        self._vd[self._pos_d] = jyd.data
        self._inputs = tuple((x.shape, x.indptr.copy(), x.indices.copy()) for x in (jy, jyd))
        return False

    @property
    def nnz(self) -> int:
        return len(self.indices)

    def at(self, c: float) -> sp.csc_matrix:
        data = self._vy + self._vd * (1.0 / c)
        return sp.csc_matrix((data, self.indices.copy(), self.indptr.copy()), shape=self.shape)


def _canonical_pattern(matrix) -> sp.csc_matrix:
    csc = sp.csc_matrix(matrix)
    if not csc.has_canonical_format:
        csc = csc.copy()
        csc.sum_duplicates()
    return csc


def _same_pattern(pattern, csc: sp.csc_matrix) -> bool:
    shape, indptr, indices = pattern
    return (shape == csc.shape and len(indices) == len(csc.indices) and bool((indptr == csc.indptr).all())
            and bool((indices == csc.indices).all()))


def _keys(csc: sp.csc_matrix) -> np.ndarray:
    cols = np.repeat(np.arange(csc.shape[1], dtype=np.int64), np.diff(csc.indptr))
    return cols * csc.shape[0] + csc.indices.astype(np.int64)

"""Sparse linear solves behind one small interface.

`factorize(matrix)` returns an object with `.solve(rhs)`. The rest of the
engine only ever calls this, so the backend (scipy SuperLU today; KLU or
dense LAPACK for small systems later) can change in one place.
"""

from __future__ import annotations

import warnings

import numpy as np
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from hitecc.errors import DomainError

# Below this size a dense LU beats SuperLU's bookkeeping.
DENSE_LIMIT = 60


class Factorization:
    """An LU factorisation of one matrix; `solve` may be called many times."""

    def __init__(self, matrix: sp.spmatrix):
        self.shape = matrix.shape
        n = matrix.shape[0]
        if n <= DENSE_LIMIT:
            dense = matrix.toarray()
            if not np.all(np.isfinite(dense)):
                raise DomainError("non-finite entry in the Jacobian")
            with warnings.catch_warnings():  # singularity is checked below and reported by name
                warnings.simplefilter("ignore", scipy.linalg.LinAlgWarning)
                self._dense = scipy.linalg.lu_factor(dense, check_finite=False)
            self._lu = None
            # lu_factor does not raise on singular matrices: check the pivots.
            piv = np.abs(np.diag(self._dense[0]))
            if n and (piv.min() <= 1e-300 or piv.min() < 1e-14 * piv.max()):
                raise np.linalg.LinAlgError("singular matrix")
        else:
            csc = sp.csc_matrix(matrix)
            if not np.all(np.isfinite(csc.data)):
                raise DomainError("non-finite entry in the Jacobian")
            try:
                self._lu = spla.splu(csc, permc_spec="COLAMD")
            except RuntimeError as exc:  # "Factor is exactly singular"
                raise np.linalg.LinAlgError(str(exc)) from exc
            self._dense = None

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        if self._dense is not None:
            return scipy.linalg.lu_solve(self._dense, rhs, check_finite=False)
        return self._lu.solve(rhs)


def factorize(matrix: sp.spmatrix) -> Factorization:
    """LU-factorise a square sparse matrix; raises numpy.linalg.LinAlgError if singular."""
    return Factorization(matrix)

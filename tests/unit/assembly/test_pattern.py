"""Column colouring for finite-difference Jacobians: valid distance-2 colourings."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from hitecc.assembly.fdjac import ColouredFD
from hitecc.assembly.pattern import colour_columns


def assert_valid_colouring(pattern: sp.spmatrix, colour: np.ndarray, columns: np.ndarray | None = None) -> None:
    """No two columns of one colour share a row; every selected column is coloured."""
    csr = sp.csr_matrix(pattern)
    n = pattern.shape[1]
    selected = np.ones(n, bool) if columns is None else np.asarray(columns, bool)
    assert colour.shape == (n,)
    assert np.all(colour[selected] >= 0)
    assert np.all(colour[~selected] == -1)
    for i in range(csr.shape[0]):
        cols = csr.indices[csr.indptr[i]:csr.indptr[i + 1]]
        cols = cols[selected[cols]]
        row_colours = colour[cols]
        assert len(np.unique(row_colours)) == len(row_colours), f"row {i}: columns {cols} share a colour"


def random_pattern(rng, m, n, density):
    p = sp.random(m, n, density=density, format="csc", random_state=rng)
    p.data[:] = 1.0
    return p


@pytest.mark.parametrize("seed", range(8))
def test_random_patterns_are_validly_coloured(seed):
    rng = np.random.default_rng(seed)
    m, n = rng.integers(5, 120, size=2)
    pattern = random_pattern(rng, int(m), int(n), float(rng.uniform(0.01, 0.2)))
    colour = colour_columns(pattern)
    assert_valid_colouring(pattern, colour)
    # no more colours than columns, and at least as many as the densest row needs
    n_colours = colour.max() + 1 if n else 0
    assert n_colours <= n
    assert n_colours >= np.diff(sp.csr_matrix(pattern).indptr).max(initial=0)


@pytest.mark.parametrize("seed", range(4))
def test_random_patterns_with_a_column_subset(seed):
    rng = np.random.default_rng(100 + seed)
    pattern = random_pattern(rng, 60, 50, 0.08)
    columns = rng.uniform(size=50) < 0.5
    colour = colour_columns(pattern, columns)
    assert_valid_colouring(pattern, colour, columns)


def test_square_pattern_with_full_diagonal():
    rng = np.random.default_rng(42)
    pattern = (random_pattern(rng, 200, 200, 0.02) + sp.eye(200)).tocsc()
    pattern.data[:] = 1.0
    assert_valid_colouring(pattern, colour_columns(pattern))


@pytest.mark.parametrize("n", [3, 10, 500])
def test_tridiagonal_uses_three_colours(n):
    pattern = sp.diags([np.ones(n - 1), np.ones(n), np.ones(n - 1)], [-1, 0, 1], format="csc")
    colour = colour_columns(pattern)
    assert_valid_colouring(pattern, colour)
    assert colour.max() + 1 == 3


def test_diagonal_uses_one_colour_and_dense_uses_n():
    assert colour_columns(sp.eye(7, format="csc")).max() == 0
    dense = sp.csc_matrix(np.ones((4, 6)))
    assert sorted(colour_columns(dense)) == list(range(6))


def test_coloured_fd_recovers_a_random_sparse_jacobian():
    """Compressed forward differences on a coloured pattern reproduce a linear map exactly."""
    rng = np.random.default_rng(3)
    pattern = (random_pattern(rng, 40, 40, 0.1) + sp.eye(40)).tocsc()
    a = pattern.multiply(rng.uniform(-2, 2, pattern.shape)).tocsc()
    fd = ColouredFD(pattern)
    assert fd.n_colours < 40
    x0 = rng.uniform(-1, 1, 40)
    jac = fd.compute(lambda x: a @ x, x0, a @ x0, np.ones(40))
    np.testing.assert_allclose(jac.toarray(), a.toarray(), atol=1e-6)

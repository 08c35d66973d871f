"""Coloured finite-difference Jacobians on a fixed sparsity pattern.

One evaluation per colour plus the base point: perturbing all columns of a
colour together is exact in structure because no two of them share a row.
With analytic Jacobian blocks (hitecc.assembly.analytic) the differences
measure only part of the pattern (`measured`), and only its columns are coloured.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from hitecc.assembly.pattern import colour_columns
from hitecc.errors import DomainError

SQRT_EPS = np.sqrt(np.finfo(float).eps)


def restrict(pattern, columns: np.ndarray | None) -> sp.csc_matrix:
    """The pattern's entries in the selected columns (all if None), sorted, as floats."""
    pattern = sp.csc_matrix(pattern, dtype=float, copy=True)
    if columns is not None:
        pattern = pattern @ sp.diags(columns.astype(float))
        pattern.eliminate_zeros()
    pattern.sort_indices()
    return pattern


def entry_keys(pattern: sp.csc_matrix) -> np.ndarray:
    """col * n_rows + row of every stored entry of a sorted CSC pattern (ascending)."""
    cols = np.repeat(np.arange(pattern.shape[1]), np.diff(pattern.indptr))
    return cols.astype(np.int64) * pattern.shape[0] + pattern.indices


class ColouredFD:
    """Finite differences over the columns selected by `columns` (all if None).

    The result is on `template` (the pattern in those columns). `measured` (a subset of it, None: all
    of it) is what the differences fill: only the columns with a measured entry are coloured, two of
    them apart when they share a row of `measured`, and every other entry of the result is zero (the
    analytic blocks' to fill)."""

    def __init__(self, pattern: sp.csc_matrix, columns: np.ndarray | None = None,
                 measured: sp.csc_matrix | None = None):
        pattern = restrict(pattern, columns)
        self.template = pattern
        rows = pattern.indices
        cols = np.repeat(np.arange(pattern.shape[1]), np.diff(pattern.indptr))
        self.rows, self.cols = rows, cols
        if measured is None:
            self.colour = colour_columns(pattern, columns)
            is_measured = np.ones(len(rows), dtype=bool)
        else:
            measured = restrict(measured, columns)
            keys, measured_keys = entry_keys(pattern), entry_keys(measured)
            is_measured = np.isin(keys, measured_keys)
            if is_measured.sum() != len(measured_keys):
                raise ValueError("the measured entries are not all in the pattern")
            has_measured = np.diff(measured.indptr) > 0
            self.colour = colour_columns(measured, has_measured)
        self.n_colours = int(self.colour.max() + 1) if (self.colour >= 0).any() else 0
        entry_colour = np.where(is_measured, self.colour[cols], -1)
        self.entries = [np.flatnonzero(entry_colour == c) for c in range(self.n_colours)]
        self.columns = [np.flatnonzero(self.colour == c) for c in range(self.n_colours)]

    @staticmethod
    def steps(x0: np.ndarray, scale: np.ndarray) -> np.ndarray:
        """The perturbation of every column at x0."""
        return SQRT_EPS * np.maximum(np.abs(x0), scale)

    def point(self, x0: np.ndarray, steps: np.ndarray, c: int) -> tuple[np.ndarray, np.ndarray]:
        """(the perturbed point of colour c, its perturbation): `compute` evaluates there (a caller
        preparing work for those evaluations gets the very same numbers)."""
        delta = np.zeros_like(x0)
        cols = self.columns[c]
        delta[cols] = steps[cols]
        return x0 + delta, delta

    def compute(self, f, x0: np.ndarray, f0: np.ndarray, scale: np.ndarray, by_colour: bool = False) -> sp.csc_matrix:
        """dF/dx at x0 where f(x) evaluates the residual; f0 = f(x0). With `by_colour`, f(x, c) is
        told the colour c whose columns x perturbs (a partial evaluation may use it)."""
        data = np.zeros(len(self.rows))
        delta_all = self.steps(x0, scale)
        for c in range(self.n_colours):
            x, delta = self.point(x0, delta_all, c)
            try:
                fp = f(x, c) if by_colour else f(x)
            except DomainError:
                delta = -delta
                fp = f(x0 + delta, c) if by_colour else f(x0 + delta)
            self.difference(data, c, fp, f0, delta)
        return self.matrix(data)

    def difference(self, data: np.ndarray, c: int, fp: np.ndarray, f0: np.ndarray, delta: np.ndarray) -> None:
        """Colour c's entries of `data`: (fp - f0) / delta in its rows and columns, fp the residual at the
        colour's point and delta its perturbation (or the steps of all columns)."""
        entries = self.entries[c]
        r = self.rows[entries]
        data[entries] = (fp[r] - f0[r]) / delta[self.cols[entries]]

    def matrix(self, data: np.ndarray) -> sp.csc_matrix:
        """The Jacobian on this colouring's template with the entries `data`."""
        jac = self.template.copy()
        jac.data = data
        return jac

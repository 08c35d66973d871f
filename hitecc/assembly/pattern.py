"""Jacobian sparsity from the declarations, and column colouring.

Each instance couples its rows (its own equations and the balance equations
of the nodes on its ports) with its columns (its own unknowns, the across
unknowns of those nodes, and the unknowns its inputs read). Columns that
share no row get the same colour, so one residual evaluation per colour
gives a whole finite-difference Jacobian.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp


def _stack(columns: list[np.ndarray], n: int) -> np.ndarray:
    if not columns:
        return np.zeros((n, 0), dtype=int)
    return np.column_stack([np.broadcast_to(c, (n,)) for c in columns])


def group_rows_cols(layout, group) -> tuple[np.ndarray, np.ndarray]:
    """(rows, cols) index matrices of shape (n_instances, k); -1 marks padding."""
    n = group.n
    cols = list(group.unknown_idx.values())
    rows = list(group.eq_rows.values())
    for pname in group.cls.ports:
        domain = group.port_domain[pname]
        nodes = group.port_nodes[pname]
        for idx in layout.across_idx[domain].values():
            cols.append(idx[nodes])
        node_group_rows = layout.node_rows[domain]
        for r in node_group_rows.T:
            rows.append(r[nodes])
    for slot in group.inputs.values():
        if len(slot.var_inst):
            c = np.full(n, -1, dtype=int)
            c[slot.var_inst] = slot.var_index
            cols.append(c)
    if group.kind == "node":
        # a node's balance rows also see whatever the connected elements' flows see; those
        # entries are added by the element groups (their rows include the node rows).
        pass
    return _stack(rows, n), _stack(cols, n)


def build_pattern(layout) -> sp.csc_matrix:
    """Boolean structure of dF/dy (and, restricted to differential columns, of dF/dyd)."""
    all_r, all_c = [], []
    for group in layout.groups:
        rows, cols = group_rows_cols(layout, group)
        if rows.size == 0 or cols.size == 0:
            continue
        r = np.repeat(rows[:, :, None], cols.shape[1], axis=2)
        c = np.repeat(cols[:, None, :], rows.shape[1], axis=1)
        keep = (r >= 0) & (c >= 0)
        all_r.append(r[keep])
        all_c.append(c[keep])
        # promoted outputs of this group: row depends on everything the instance sees
        for promo in layout.promotions:
            if promo.gid != group.gid:
                continue
            inst_cols = cols[promo.instance]
            inst_cols = inst_cols[inst_cols >= 0]
            all_r.append(np.full(len(inst_cols) + 1, promo.row))
            all_c.append(np.append(inst_cols, promo.unknown))
    n, m = layout.n_unknowns, layout.n_equations
    rows = np.concatenate(all_r) if all_r else np.zeros(0, int)
    cols = np.concatenate(all_c) if all_c else np.zeros(0, int)
    pattern = sp.csc_matrix((np.ones(len(rows), dtype=np.int8), (rows, cols)), shape=(m, n))
    pattern.sum_duplicates()
    pattern.data[:] = 1
    return pattern


def colour_columns(pattern: sp.csc_matrix, columns: np.ndarray | None = None) -> np.ndarray:
    """Greedy distance-2 colouring: returns a colour per column (-1 for columns not coloured)."""
    csc = sp.csc_matrix(pattern)
    csr = sp.csr_matrix(pattern)
    n = csc.shape[1]
    colour = np.full(n, -1, dtype=int)
    todo = np.arange(n) if columns is None else np.flatnonzero(columns)
    # Colour columns with the most nonzeros first: fewer colours in practice.
    counts = np.diff(csc.indptr)[todo]
    order = todo[np.argsort(-counts, kind="stable")]
    row_colours: list[set] = [set() for _ in range(csc.shape[0])]
    for j in order:
        rows = csc.indices[csc.indptr[j]:csc.indptr[j + 1]]
        forbidden = set()
        for r in rows:
            forbidden |= row_colours[r]
        c = 0
        while c in forbidden:
            c += 1
        colour[j] = c
        for r in rows:
            row_colours[r].add(c)
    del csr
    return colour

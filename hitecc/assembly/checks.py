"""Structural checks before any Newton iteration, each naming what is wrong.

- equation and unknown counts, and a maximum matching on the Jacobian
  pattern (structural rank) naming the unmatched equations and unknowns;
- the index-1 test: with differential values held, the algebraic unknowns and
  all derivatives must be structurally determined by the equations (the
  consistent-initialisation Jacobian is structurally nonsingular); if not, the
  system has differentiation index above 1 and the unmatched equations are the
  constraints responsible;
- every connected sub-network of a domain has a reference (a boundary or a
  storage node), so its pressure or temperature level is defined.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import maximum_bipartite_matching

from hitecc.assembly.graph import domain_subgraphs
from hitecc.errors import InputError, Location


def _names(items, limit=8) -> str:
    items = list(items)
    text = ", ".join(items[:limit])
    return text + (f" (+{len(items) - limit} more)" if len(items) > limit else "")


def _unmatched(pattern: sp.csr_matrix):
    """(unmatched rows, unmatched columns) of a maximum matching."""
    match = maximum_bipartite_matching(sp.csr_matrix(pattern), perm_type="column")  # row -> column
    rows = np.flatnonzero(match < 0)
    used = np.zeros(pattern.shape[1], dtype=bool)
    used[match[match >= 0]] = True
    return rows, np.flatnonzero(~used)


def _owner_location(layout, rows, cols, default: Location) -> Location:
    """Source location of the component owning the first offending equation or unknown."""
    where = {spec.path: spec.location for g in layout.groups for spec in g.specs}
    for i in rows:
        if layout.equation_owner[i] in where:
            return where[layout.equation_owner[i]]
    for j in cols:
        owner = layout.unknown_names[j].rsplit(".", 1)[0]
        if owner in where:
            return where[owner]
    return default


def check_structure(system, file: str) -> None:
    layout = system.layout
    loc = Location(file)
    eq_names = [f"{o}.{e}" for o, e in zip(layout.equation_owner, layout.equation_name, strict=True)]
    if layout.n_unknowns != layout.n_equations:
        raise InputError(f"the network has {layout.n_unknowns} unknowns but {layout.n_equations} equations",
                         loc, allowed="as many equations as unknowns")
    jy_pattern, jyd_pattern = _probed_patterns(system)
    # the time-stepping matrix dF/dy + dF/dyd / h must be structurally nonsingular
    pencil = jy_pattern + jyd_pattern
    rows, cols = _unmatched(pencil)
    if len(rows) or len(cols):
        loc = _owner_location(layout, rows, cols, loc)
        raise InputError(
            "structurally singular network: equations "
            f"[{_names(eq_names[i] for i in rows)}] cannot determine unknowns "
            f"[{_names(layout.unknown_names[j] for j in cols)}]", loc,
            allowed="each unknown determined by one equation (check for a missing boundary, or two "
                    "elements fixing the same variable)")
    if layout.design_active:
        # the design-point targets hold only in the first trim; the transient (and its index) sees the
        # varied parameters frozen
        layout.design_active = False
        try:
            jy_pattern, jyd_pattern = _probed_patterns(system)
        finally:
            layout.design_active = True
    _check_index(system, jy_pattern, jyd_pattern, eq_names, loc)


def _check_index(system, pattern, jyd_pattern, eq_names, loc) -> None:
    """Structural index-1 test on [dF/dy_algebraic | dF/dyd_differential]."""
    diff = system.differential
    mixed = pattern.multiply(sp.csr_matrix((~diff).astype(float))) + jyd_pattern
    mixed = sp.csr_matrix(mixed)
    mixed.data[:] = 1
    rows, cols = _unmatched(mixed)
    if len(rows) or len(cols):
        names = system.layout.unknown_names
        jy = sp.csr_matrix(pattern)
        states = sorted({names[j] for i in rows for j in jy.indices[jy.indptr[i]:jy.indptr[i + 1]] if diff[j]})
        loc = _owner_location(system.layout, rows, cols, loc)
        raise InputError(
            "differentiation index above 1: the constraints "
            f"[{_names(eq_names[i] for i in rows)}] tie the differential states [{_names(states)}] "
            f"together algebraically, leaving [{_names(names[j] for j in cols)}] undetermined", loc,
            allowed="index-1 networks only: add compliance (a volume, a capacity, a conductor) "
                    "or use reduced coordinates")


def _probed_patterns(system) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """True structure of dF/dy and dF/dyd: the declared pattern is conservative (an
    element may declare a coupling that is identically zero), so probe it numerically
    at the initial point and at a perturbed one and keep the union of scaled nonzeros."""
    y0 = system.initial_y
    rng = np.random.default_rng(12345)
    probes = [y0, y0 + 1e-3 * system.scale * rng.uniform(0.5, 1.0, len(y0))]
    found = []
    for y in probes:
        try:
            found.append(system.jacobians(0.0, y, np.zeros_like(y)))
        except ArithmeticError:
            continue
    if not found:
        return sp.csr_matrix(system.pattern, dtype=float), sp.csr_matrix(system.pattern.shape)
    out = []
    for k in range(2):
        total = None
        for jac in found:
            j = sp.csr_matrix(jac[k])
            scaled = sp.diags(1.0 / system.residual_scale) @ j @ sp.diags(system.scale)
            mask = _mask(sp.csr_matrix(scaled))
            total = mask if total is None else total + mask
        total.data[:] = 1.0
        out.append(total)
    return out[0], out[1]


def _mask(scaled: sp.csr_matrix) -> sp.csr_matrix:
    m = scaled.copy()
    m.data = (np.abs(m.data) > 1e-14).astype(float)
    m.eliminate_zeros()
    return m


def check_references(network, file: str) -> None:
    """Each connected sub-network of a domain needs a boundary or storage node."""
    kinds = {n.name: n.type_name for n in network.nodes}
    location = {n.name: n.location for n in network.nodes}
    for component in domain_subgraphs(network):
        if not any(not kinds[n].endswith("-junction") for n in component):
            names = sorted(component)
            raise InputError(f"floating sub-network with no reference: nodes [{_names(names)}] have no "
                             "boundary or storage node, so their level is undefined", location[names[0]],
                             allowed="add a boundary (boundary: {...}) or storage node to it")

"""Compiled (numba) evaluation of the real-fluid property tables (real_fluids.TabulatedFluid).

A liquid domain asks its table for a handful of nodes per call (5 in the turbojet, 1-4 points for a
burner's fuel enthalpy), where numpy's per-operation overhead (~1 us per ufunc, gather or small
matmul on a tiny array, ~150 of them per `properties` call) was the whole cost, not arithmetic. Here
one compiled call does a point's whole evaluation, in a plain loop over the points:

    properties(d, p, h, out, cells) -> status    T(p, h) and the properties (and the state)
    solve(d, x, h, out, cells) -> status         only the state: cells, local s, seam enthalpies
    seam_enthalpies(d, x, out)                   h_l, h_v (saturated liquid / vapour edges)
    h_of_T(d, p, T, out)                         h(p, T), the exact inverse of T(p, h)
    seam_temperature(d, p, out)                  T_sat(p) below p_c, NaN at and above it
    ln_pressure(d, p, out)                       x = ln p with the floor of real_fluids
    cubic(c, x, y, dy)                           a _Cubic1D spline and its slope
    vapour_pressure(c, T_critical, T, out)       exp(ln p_vap(T)), NaN above T_c

`d` is the table packed by `pack_table` (one float64 vector: a compiled call's cost grows with its
number of array arguments, ~0.1 us each), `c` a spline packed by `pack_cubic`. The outputs are
arrays the caller allocates (boxing arrays made inside a compiled function costs more). The
status is OK, or NOT_MONOTONIC / NOT_CONVERGED, which the caller turns into a DomainError.

Every point is computed on its own, so a point's numbers do not depend on the other points of the
call (a Jacobian's perturbed nodes are computed in one call). The formulas are those of the numpy
implementation they replace, operation for operation (the same order of additions and
multiplications, the same clipping and NaN propagation); only the sums of the former small matmuls
(h on the u-edges, a cell's cubic in s, the bicubic patch) may round differently in the last bit,
since BLAS chose their order there. No fastmath (IEEE arithmetic, no reassociation, no fused
multiply-add), numpy's error model (a division by zero gives inf or nan, as numpy did).

Compiled on first use and cached on disk (`cache=True`, files next to this module in __pycache__);
the point arrays are 1-D contiguous float64 (real_fluids makes them so), so each kernel has one
signature. Tolerances and layout constants live here: numba's cache would not notice a change to a
constant imported from another file.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from hitecc.library.compiled import JIT

# status codes of `properties` / `solve` (real_fluids raises DomainError on the last two)
OK, NOT_CONVERGED, NOT_MONOTONIC = 0, 1, 2

# rows of the `out` array of `properties` (`solve` fills rows OUT_X .. OUT_H_V only)
OUT_X, OUT_S, OUT_H_L, OUT_H_V, OUT_T, OUT_RHO, OUT_DRHO_DP, OUT_DRHO_DH, OUT_CP, OUT_MU, OUT_K = range(11)
N_SOLVE, N_PROPERTIES = 4, 11
# rows of `cells` (int64): x cell, u cell, and the flags vapour side / two-phase band (0 or 1)
I_X, J_U, VAPOUR, BAND = range(4)
N_CELLS = 4

# tolerances of T(p, h) (the numpy implementation's)
INSIDE_TOL = 1e-9  # h on a cell edge may round to just outside the cell
NEWTON_STEPS = 8  # plain Newton on a cell's cubic converges in 2-4 steps
NEWTON_TOL = 1e-9  # a step below this: quadratic convergence, s is exact to rounding
BRACKET_STEPS = 100
BRACKET_S_TOL = 1e-15
BRACKET_H_TOL = 1e-14  # relative to h: h ~ 1e5..1e7 J/kg carries ~1e-16 relative noise

# header of the packed table d (pack_table), then its arrays
D_NX, D_NU, D_NL, D_NQ, D_T_MIN, D_T_MAX, D_P_FLOOR, D_P_CRITICAL, D_HEAD = range(9)
# the quantities of the patches (real_fluids.QUANTITIES)
Q_H, Q_LN_RHO, Q_LN_CP, Q_LN_MU, Q_LN_K = range(5)


def pack_table(x_edges, u_edges, coeff, seam, n_liquid, T_min, T_max, p_floor, p_critical) -> np.ndarray:
    """The table as one float64 vector for the kernels.

    x_edges (nx + 1) and u_edges (nu + 1): the cell edges in x = ln p and in the mapped temperature
    u; coeff[i, j, q, m, n]: bicubic coefficients of quantity q on cell (i, j), f = sum a t^m s^n;
    seam (nx, 4): power coefficients in t of the seam temperature T_s(x) on each x cell; n_liquid:
    the number of liquid-side u cells; p_floor: the pressure below which ln p is floored.
    Layout: header [nx, nu, n_liquid, nq, T_min, T_max, p_floor, p_critical], then x_edges, their
    widths, u_edges, their widths, seam, h on each u cell's left edge as power coefficients in t
    (nx, 4, nu: contiguous along u for the search of a point's cell), and the coefficients as
    [cell i nu + j, 4 m + n, q] (the 16 terms of a patch next to each other, quantities innermost).
    Blocks of cells may have different nodal derivatives on a common edge (C0 there); beyond the
    outer edges every quantity is extended by its first-order Taylor polynomial with the cross term,
    f + f_x dx + f_u du + f_xu dx du (C1), which is built into the basis (`_basis`).
    """
    x_edges, u_edges = np.asarray(x_edges, dtype=float), np.asarray(u_edges, dtype=float)
    nx, nu, nq = coeff.shape[:3]
    if coeff.shape != (len(x_edges) - 1, len(u_edges) - 1, 5, 4, 4) or seam.shape != (nx, 4):
        raise ValueError("pack_table: coefficients (x cells, u cells, 5 quantities, 4, 4), seam (x cells, 4)")
    head = np.array([nx, nu, n_liquid, nq, T_min, T_max, p_floor, p_critical], dtype=float)
    h_left = coeff[:, :, Q_H, :, 0].transpose(0, 2, 1)
    patches = coeff.transpose(0, 1, 3, 4, 2).reshape(nx * nu, 16, nq)
    parts = (head, x_edges, np.diff(x_edges), u_edges, np.diff(u_edges), seam, h_left, patches)
    return np.ascontiguousarray(np.concatenate([np.ravel(a) for a in parts]))


def pack_cubic(knots, c, slope_first, slope_last) -> np.ndarray:
    """A cubic spline (scipy's power coefficients c (4, n - 1) on n knots, highest power first) and
    its end slopes as one float64 vector: [n, slope_first, slope_last, knots, c]."""
    knots = np.asarray(knots, dtype=float)
    head = np.array([len(knots), slope_first, slope_last], dtype=float)
    return np.ascontiguousarray(np.concatenate([head, knots, np.asarray(c, dtype=float).ravel()]))


# ---------------------------------------------------------------------------------------------
# One point
# ---------------------------------------------------------------------------------------------


@njit(**JIT)
def _views(d):
    """The arrays of a packed table (views into d): x_edges, hx, u_edges, hu, seam, h_left, patches."""
    nx, nu, nq = int(d[D_NX]), int(d[D_NU]), int(d[D_NQ])
    o = D_HEAD
    x_edges = d[o:o + nx + 1]
    o += nx + 1
    hx = d[o:o + nx]
    o += nx
    u_edges = d[o:o + nu + 1]
    o += nu + 1
    hu = d[o:o + nu]
    o += nu
    seam = d[o:o + 4 * nx].reshape((nx, 4))
    o += 4 * nx
    h_left = d[o:o + 4 * nx * nu].reshape((nx, 4, nu))
    o += 4 * nx * nu
    patches = d[o:o + 16 * nq * nx * nu].reshape((nx * nu, 16, nq))
    return x_edges, hx, u_edges, hu, seam, h_left, patches


@njit(**JIT)
def _clip01(t):
    """t clipped to [0, 1]; NaN stays NaN (as np.minimum(np.maximum(t, 0), 1))."""
    if t < 0.0:
        return 0.0
    if t > 1.0:
        return 1.0
    return t


@njit(**JIT)
def _count_le(edges, v, lo, hi):
    """The number of edges[lo:hi] that are <= v (sorted edges; NaN counts all of them, as
    np.searchsorted(side="right") sorts NaN last)."""
    if v != v:
        return hi - lo
    a, b = lo, hi
    while a < b:  # bisection: the first index with edges[index] > v
        mid = (a + b) // 2
        if edges[mid] <= v:
            a = mid + 1
        else:
            b = mid
    return a - lo


@njit(**JIT)
def _ln_p(p, p_floor):
    """x = ln p; a (non-physical) p <= 0 from a Newton iterate is floored so the numbers stay finite."""
    return math.log(p_floor if p < p_floor else p)


@njit(**JIT)
def _basis(t, h, b):
    """Hermite-power basis at local coordinate t of a cell of width h into b (2, 4): b[0] = t^m,
    b[1] = d(t^m)/dx for t in [0, 1]; outside, the linear extension t_c^m + m t_c^(m-1) (t - t_c)
    and its constant slope (the first-order Taylor extension beyond the grid, which keeps it C1)."""
    tc = _clip01(t)
    d = t - tc
    b[0, 0] = 1.0
    b[0, 1] = t
    b[0, 2] = tc * (tc + 2.0 * d)
    b[0, 3] = tc * tc * (tc + 3.0 * d)
    b[1, 0] = 0.0
    b[1, 1] = 1.0 / h
    b[1, 2] = 2.0 * tc / h
    b[1, 3] = 3.0 * tc * tc / h


@njit(**JIT)
def _x_basis(x_edges, hx, x, bx):
    """The x cell of x (clamped to the first/last cell beyond the grid) and its basis, into bx."""
    i = _count_le(x_edges, x, 1, len(x_edges) - 1)  # the interior edges <= x
    _basis((x - x_edges[i]) / hx[i], hx[i], bx)
    return i


@njit(**JIT)
def _dot4(b, a0, a1, a2, a3):
    """sum_m b[m] a_m in the order of the former matmul rows, b[0] a_0 first."""
    return b[0] * a0 + b[1] * a1 + b[2] * a2 + b[3] * a3


@njit(**JIT)
def _h_edge(bx, h_left, i, jj):
    """h on the left edge of u cell jj at the point's x (x cell i, basis bx)."""
    return _dot4(bx[0], h_left[i, 0, jj], h_left[i, 1, jj], h_left[i, 2, jj], h_left[i, 3, jj])


@njit(**JIT)
def _h_cubic(bx, patches, cell):
    """Coefficients (c0, c1, c2, c3) of the cubic h(s) on a cell at the point's x."""
    b = bx[0]
    c0 = _dot4(b, patches[cell, 0, Q_H], patches[cell, 4, Q_H], patches[cell, 8, Q_H], patches[cell, 12, Q_H])
    c1 = _dot4(b, patches[cell, 1, Q_H], patches[cell, 5, Q_H], patches[cell, 9, Q_H], patches[cell, 13, Q_H])
    c2 = _dot4(b, patches[cell, 2, Q_H], patches[cell, 6, Q_H], patches[cell, 10, Q_H], patches[cell, 14, Q_H])
    c3 = _dot4(b, patches[cell, 3, Q_H], patches[cell, 7, Q_H], patches[cell, 11, Q_H], patches[cell, 15, Q_H])
    return c0, c1, c2, c3


@njit(**JIT)
def _seam_T(bx, seam, i):
    """The seam temperature T_s at the point's x."""
    return _dot4(bx[0], seam[i, 0], seam[i, 1], seam[i, 2], seam[i, 3])


@njit(**JIT)
def _h_saturated_liquid(bx, patches, i, nu, nl):
    """h at the liquid side of the seam (u = 1): the last liquid cell's cubic at s = 1, summed in
    h_of_T's Horner order (c3 + c2) + c1 + c0, so h_of_T(p, T_s) gives this very number."""
    c0, c1, c2, c3 = _h_cubic(bx, patches, i * nu + nl - 1)
    return ((c3 + c2) + c1) + c0


@njit(**JIT)
def _bracketed(c0, c1, c2, c3, h, s):
    """Newton with bisection safeguard on [0, 1] for the root s of the cubic = h (the fallback of
    _solve_point); returns (s, converged)."""
    lo, hi = 0.0, 1.0
    for _ in range(BRACKET_STEPS):
        r = ((c3 * s + c2) * s + c1) * s + c0 - h
        if r < 0:
            lo = s
        if r > 0:
            hi = s
        s_new = s - r / ((3 * c3 * s + 2 * c2) * s + c1)
        if not math.isfinite(s_new) or s_new < lo or s_new > hi:
            s_new = 0.5 * (lo + hi)
        done = abs(s_new - s) <= BRACKET_S_TOL or abs(r) <= BRACKET_H_TOL * abs(h)
        s = s_new
        if done:
            return s, True
    return s, False


@njit(**JIT)
def _solve_point(views, nl, x, h, bx):
    """The table state at (x = ln p, h): (x cell i, u cell j, local s, vapour side, two-phase band,
    h_l, h_v, status); the x basis is left in bx.

    At the point's x, h is a piecewise cubic in u: the cell is found from the cell-edge values on the
    point's side of the seam, then Newton runs on that cell's cubic (bracketed fallback); beyond the
    grid the extension is linear and solved in one step. In the band (h_l < h < h_v below p_c) the
    state is the band's u = 1 (vapour edge: cell nl, s = 0); its values are the blend of _band."""
    x_edges, hx, u_edges, hu, seam, h_left, patches = views
    nu = len(hu)
    i = _x_basis(x_edges, hx, x, bx)
    h_l, h_v = _h_saturated_liquid(bx, patches, i, nu, nl), _h_edge(bx, h_left, i, nl)
    vapour = h > h_l
    band = vapour and h < h_v
    if band:
        return i, nl, 0.0, False, True, h_l, h_v, OK
    # the u cell: from the number of cell left edges at or below h on the point's side of the seam
    # (all of them counted, without assuming that they are sorted)
    n_le = 0
    for jj in range(nl if vapour else 0, nu if vapour else nl):
        if _h_edge(bx, h_left, i, jj) <= h:
            n_le += 1
    if vapour:
        j = max(nl - 1 + n_le, nl)
    else:
        j = min(max(n_le - 1, 0), nl - 1)
    c0, c1, c2, c3 = _h_cubic(bx, patches, i * nu + j)
    h1 = c0 + c1 + c2 + c3
    dh = h - c0
    s = dh / (h1 - c0 if h1 != c0 else 1.0)
    if not (s >= -INSIDE_TOL and s <= 1.0 + INSIDE_TOL):  # beyond the grid: the linear extension
        if not (j == 0 or j == nu - 1):  # pragma: no cover - a table bug
            return i, j, s, vapour, False, h_l, h_v, NOT_MONOTONIC
        s = dh / c1 if s < 0.0 else 1.0 + (h - h1) / (c1 + 2 * c2 + 3 * c3)
        return i, j, s, vapour, False, h_l, h_v, OK
    s = _clip01(s)
    for _ in range(NEWTON_STEPS):  # plain Newton, clipped to the cell
        slope = (3.0 * c3 * s + 2.0 * c2) * s + c1
        r = ((c3 * s + c2) * s + c1) * s + c0 - h
        step = r / slope
        s = _clip01(s - step)
        if abs(step) <= NEWTON_TOL:  # keeps the s of this step (NaN: not converged)
            return i, j, s, vapour, False, h_l, h_v, OK
    s, converged = _bracketed(c0, c1, c2, c3, h, s)
    return i, j, s, vapour, False, h_l, h_v, OK if converged else NOT_CONVERGED


@njit(**JIT)
def _patch(bx, hu, patches, cell, j, s, bu, products, f):
    """f[0], f[1], f[2] = each quantity, its x slope and its u slope on cell (i, j) (flat index
    `cell`) at the point's x (basis bx) and local u coordinate s (basis into bu; products is scratch)."""
    _basis(s, hu[j], bu)
    # the rows (x value, u value), (x slope, u value), (x value, u slope) of the tensor products
    for m in range(4):
        for n in range(4):
            products[0, 4 * m + n] = bx[0, m] * bu[0, n]
            products[1, 4 * m + n] = bx[1, m] * bu[0, n]
            products[2, 4 * m + n] = bx[0, m] * bu[1, n]
    a = patches[cell]
    for q in range(patches.shape[2]):
        f0 = f1 = f2 = 0.0  # sums in local variables (registers), term by term as the former matmul
        for mn in range(16):
            c = a[mn, q]
            f0 += products[0, mn] * c
            f1 += products[1, mn] * c
            f2 += products[2, mn] * c
        f[0, q], f[1, q], f[2, q] = f0, f1, f2


@njit(**JIT)
def _T_of(u_edges, hu, j, s, T_s, T_min, T_max):
    """T at (u cell j, local s) from the mapped coordinate u and the seam temperature T_s."""
    u = u_edges[j] + s * hu[j]
    if u <= 1.0:
        return T_min + u * (T_s - T_min)
    return T_s + (u - 1.0) * (T_max - T_s)


# ---------------------------------------------------------------------------------------------
# The kernels (loops over the points)
# ---------------------------------------------------------------------------------------------


@njit(**JIT)
def ln_pressure(d, p, out):
    """out = x = ln p (floored at p_floor)."""
    p_floor = d[D_P_FLOOR]
    for n in range(len(p)):
        out[n] = _ln_p(p[n], p_floor)


@njit(**JIT)
def solve(d, x, h, out, cells):
    """The table states at (x, h): out rows OUT_X .. OUT_H_V, cells rows I_X .. BAND.
    Returns OK or the worst status of the points (NOT_MONOTONIC before NOT_CONVERGED)."""
    views = _views(d)
    nl = int(d[D_NL])
    bx = np.empty((2, 4))
    status = OK
    for n in range(len(x)):
        i, j, s, vapour, band, h_l, h_v, st = _solve_point(views, nl, x[n], h[n], bx)
        out[OUT_X, n], out[OUT_S, n], out[OUT_H_L, n], out[OUT_H_V, n] = x[n], s, h_l, h_v
        cells[I_X, n], cells[J_U, n], cells[VAPOUR, n], cells[BAND, n] = i, j, vapour, band
        status = max(status, st)
    return status


@njit(**JIT)
def properties(d, p, h, out, cells):
    """T, rho, drho_dp (at constant h), drho_dh (at constant p), cp, mu, k at (p, h) into the rows
    of out, and the state as `solve` gives it (rows OUT_X .. OUT_H_V, cells).

    Interpolated are q = (h, ln rho, ln cp, ln mu, ln k); through u(x, h), du/dx|h = -h_x/h_u and
    du/dh|x = 1/h_u, so d(ln rho)/dx|h = q_x - q_u h_x/h_u and d(ln rho)/dh|x = q_u/h_u."""
    views = _views(d)
    x_edges, hx, u_edges, hu, seam, h_left, patches = views
    nl, nu, nq = int(d[D_NL]), int(d[D_NU]), int(d[D_NQ])
    T_min, T_max, p_floor = d[D_T_MIN], d[D_T_MAX], d[D_P_FLOOR]
    # scratch, allocated once per call: bases, products, and f (value, x slope, u slope) on up to
    # two cells (the liquid and the vapour edge of the band)
    work = np.empty(16 + 48 + 6 * nq)
    bx, bu, products = work[0:8].reshape((2, 4)), work[8:16].reshape((2, 4)), work[16:64].reshape((3, 16))
    f, fv = work[64:64 + 3 * nq].reshape((3, nq)), work[64 + 3 * nq:64 + 6 * nq].reshape((3, nq))
    status = OK
    for n in range(len(p)):
        x = _ln_p(p[n], p_floor)
        i, j, s, vapour, band, h_l, h_v, st = _solve_point(views, nl, x, h[n], bx)
        status = max(status, st)
        T_s = _seam_T(bx, seam, i)
        if band:
            # linear blend in h between saturated liquid (f: cell nl - 1, s = 1) and vapour (fv: cell
            # nl, s = 0); the state is flagged by `boiling`, the blend only keeps the functions continuous
            _patch(bx, hu, patches, i * nu + nl - 1, nl - 1, 1.0, bu, products, f)
            _patch(bx, hu, patches, i * nu + nl, nl, 0.0, bu, products, fv)
            width = h_v - h_l
            w = (h[n] - h_l) / width
            w_x = -(f[1, Q_H] + w * (fv[1, Q_H] - f[1, Q_H])) / width
            jump = fv[0, Q_LN_RHO] - f[0, Q_LN_RHO]
            ln_rho = f[0, Q_LN_RHO] + w * jump
            ln_rho_x = f[1, Q_LN_RHO] + w * (fv[1, Q_LN_RHO] - f[1, Q_LN_RHO]) + jump * w_x
            ln_rho_h = jump / width
            ln_cp = f[0, Q_LN_CP] + w * (fv[0, Q_LN_CP] - f[0, Q_LN_CP])
            ln_mu = f[0, Q_LN_MU] + w * (fv[0, Q_LN_MU] - f[0, Q_LN_MU])
            ln_k = f[0, Q_LN_K] + w * (fv[0, Q_LN_K] - f[0, Q_LN_K])
            temperature = T_s
        else:
            _patch(bx, hu, patches, i * nu + j, j, s, bu, products, f)
            ln_rho, ln_cp, ln_mu, ln_k = f[0, Q_LN_RHO], f[0, Q_LN_CP], f[0, Q_LN_MU], f[0, Q_LN_K]
            ln_rho_x = f[1, Q_LN_RHO] - f[2, Q_LN_RHO] * (f[1, Q_H] / f[2, Q_H])
            ln_rho_h = f[2, Q_LN_RHO] / f[2, Q_H]
            temperature = _T_of(u_edges, hu, j, s, T_s, T_min, T_max)
        rho = math.exp(ln_rho)
        out[OUT_X, n], out[OUT_S, n], out[OUT_H_L, n], out[OUT_H_V, n] = x, s, h_l, h_v
        out[OUT_T, n], out[OUT_RHO, n] = temperature, rho
        out[OUT_DRHO_DP, n], out[OUT_DRHO_DH, n] = rho * ln_rho_x / p[n], rho * ln_rho_h  # dx/dp = 1/p
        out[OUT_CP, n], out[OUT_MU, n], out[OUT_K, n] = math.exp(ln_cp), math.exp(ln_mu), math.exp(ln_k)
        cells[I_X, n], cells[J_U, n], cells[VAPOUR, n], cells[BAND, n] = i, j, vapour, band
    return status


@njit(**JIT)
def seam_enthalpies(d, x, out):
    """out[0], out[1] = h_l, h_v: h on the liquid and the vapour side of the seam at x."""
    x_edges, hx, _, hu, _, h_left, patches = _views(d)
    nl, nu = int(d[D_NL]), len(hu)
    bx = np.empty((2, 4))
    for n in range(len(x)):
        i = _x_basis(x_edges, hx, x[n], bx)
        out[0, n], out[1, n] = _h_saturated_liquid(bx, patches, i, nu, nl), _h_edge(bx, h_left, i, nl)


@njit(**JIT)
def h_of_T(d, p, T, out):
    """out = h(p, T) from the same table as `properties` (its exact inverse)."""
    x_edges, hx, u_edges, hu, seam, _, patches = _views(d)
    nl, nu = int(d[D_NL]), len(hu)
    T_min, T_max, p_floor = d[D_T_MIN], d[D_T_MAX], d[D_P_FLOOR]
    bx = np.empty((2, 4))
    for n in range(len(p)):
        i = _x_basis(x_edges, hx, _ln_p(p[n], p_floor), bx)
        T_s = _seam_T(bx, seam, i)
        # the u cell, searched on the point's side of the seam
        vapour = T[n] > T_s
        if vapour:
            u, lo, hi = 1.0 + (T[n] - T_s) / (T_max - T_s), nl, nu - 1
        else:
            u, lo, hi = (T[n] - T_min) / (T_s - T_min), 0, nl - 1
        j = min(max(_count_le(u_edges, u, 0, nu + 1) - 1, lo), hi)
        s = (u - u_edges[j]) / hu[j]
        c0, c1, c2, c3 = _h_cubic(bx, patches, i * nu + j)
        sc = _clip01(s)  # beyond the grid's first/last cell: the linear extension
        out[n] = ((c3 * sc + c2) * sc + c1) * sc + c0 + ((3 * c3 * sc + 2 * c2) * sc + c1) * (s - sc)


@njit(**JIT)
def seam_temperature(d, p, out):
    """out = T_sat(p) [K] below the critical pressure (the seam temperature there), NaN at and above it."""
    x_edges, hx, _, _, seam, _, _ = _views(d)
    p_floor, p_critical = d[D_P_FLOOR], d[D_P_CRITICAL]
    bx = np.empty((2, 4))
    for n in range(len(p)):
        i = _x_basis(x_edges, hx, _ln_p(p[n], p_floor), bx)
        out[n] = _seam_T(bx, seam, i) if p[n] < p_critical else np.nan


@njit(**JIT)
def _cubic_point(c, x):
    """(y, dy/dx) of the spline packed in c (pack_cubic) at x, extended linearly outside its knots."""
    n = int(c[0])
    knots = c[3:3 + n]
    coeff = c[3 + n:3 + n + 4 * (n - 1)].reshape((4, n - 1))
    xc = min(max(x, knots[0]), knots[n - 1]) if x == x else x  # np.clip without NaN loss
    i = min(max(_count_le(knots, xc, 0, n) - 1, 0), n - 2)
    dx = xc - knots[i]
    c0, c1, c2, c3 = coeff[0, i], coeff[1, i], coeff[2, i], coeff[3, i]
    y = ((c0 * dx + c1) * dx + c2) * dx + c3
    dy = (3 * c0 * dx + 2 * c1) * dx + c2
    if x < knots[0]:
        dy = c[1]
    elif x > knots[n - 1]:
        dy = c[2]
    return y + dy * (x - xc), dy


@njit(**JIT)
def cubic(c, x, y, dy):
    """y, dy = the spline packed in c and its slope at x (linear extension outside its knots)."""
    for n in range(len(x)):
        y[n], dy[n] = _cubic_point(c, x[n])


@njit(**JIT)
def vapour_pressure(c, T_critical, T, out):
    """out = exp(ln p_vap(T)) from the spline of ln p_vap packed in c; NaN above T_critical (and for
    NaN T), where there is no vapour pressure."""
    for n in range(len(T)):
        out[n] = math.exp(_cubic_point(c, T[n])[0]) if T[n] <= T_critical else np.nan

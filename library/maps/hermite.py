"""C1 interpolation of tables on a rectangular grid: bicubic Hermite with modified-Akima slopes.

A performance map is a set of tables f[i, j] over two strictly increasing axes x (corrected speed)
and y (R-line or a pressure-ratio parameter). Each table becomes a piecewise bicubic Hermite
surface:

    p(t, u) = sum_{m,n=0..3} a_mn t^m u^n,   t = (x - x_i)/hx_i,  u = (y - y_j)/hy_j,

whose coefficients a = L F L^T follow from the node values f, the slopes f_x, f_y and the twist
f_xy at the four corners of the cell (L the cubic Hermite matrix; see e.g. Press et al., Numerical
Recipes, 3rd ed., sec. 3.6.3, "bicubic interpolation"). Neighbouring cells share the corner data,
so the surface is C1 (and f_xy is continuous as well).

Node derivatives are the modified Akima ("makima") slopes of the data along each axis: f_y along
every speed line, f_x across speed lines at every R-line, and the twist f_xy as the makima slope
of f_y across speed lines. Akima-type slopes follow the data locally and do not overshoot
on flat stretches such as a choked speed line, where a global cubic spline rings (Akima, J. ACM 17,
1970; the "makima" weights as in MATLAB and scipy.interpolate.Akima1DInterpolator(method="makima")).
On a grid line x = x_i the surface is exactly the 1-D makima spline of that speed line.

Outside the table the surface is continued by its first-order Taylor expansion about the nearest
table point c = clamp(x, y), with the twist term that keeps the corners C1:

    E(x, y) = f(c) + f_x(c) dx + f_y(c) dy + f_xy(c) dx dy,    dx = x - c_x, dy = y - c_y,
    dE/dx = f_x(c) + f_xy(c) dy,   dE/dy = f_y(c) + f_xy(c) dx.

So Newton iterates that leave the map see a smooth (linear in each coordinate) continuation, and
(dx, dy) say how far out each point is.

The evaluation (cell search, the two contractions of a cell's 16 coefficients with the powers of t
and u, the continuation's distances) is one compiled (numba) call for all points and tables,
`_surface_kernel`: a map is read at one point per element and evaluation, where the numpy version's
~25 calls on one-element arrays cost ~60 us and the compiled call ~2 us (docs/performance.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from hitecc.library.compiled import JIT, kernel_vector

# Cubic Hermite matrix: [p(0), p(1), p'(0), p'(1)] -> power-basis coefficients [1, t, t^2, t^3].
_L = np.array([[1.0, 0.0, 0.0, 0.0],
               [0.0, 0.0, 1.0, 0.0],
               [-3.0, 3.0, -2.0, -1.0],
               [2.0, -2.0, 1.0, 1.0]])


# scipy's cut-off for an undefined Akima slope (all four neighbouring secants equal)
_BREAK_MULT = 1e-9


def makima_slopes(x: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Modified-Akima node slopes df/dx of `f` along its last axis (coordinates `x`).

    Same formula and end conditions as scipy's Akima1DInterpolator(method="makima"): secants m_k,
    two extrapolated secants at each end (m_-1 = 2 m_0 - m_1, ...), and at node i
        t_i = m_{i-1} + w2/(w1 + w2) (m_i - m_{i-1}),
        w1 = |m_{i+1} - m_i| + |m_{i+1} + m_i|/2,  w2 = |m_{i-1} - m_{i-2}| + |m_{i-1} + m_{i-2}|/2.
    Two points give the straight line.
    """
    x = np.asarray(x, dtype=float)
    f = np.asarray(f, dtype=float)
    secant = np.diff(f, axis=-1) / np.diff(x)
    if x.size == 2:
        return np.repeat(secant, 2, axis=-1)
    m = np.empty(f.shape[:-1] + (x.size + 3,))
    m[..., 2:-2] = secant
    m[..., 1] = 2.0 * m[..., 2] - m[..., 3]
    m[..., 0] = 2.0 * m[..., 1] - m[..., 2]
    m[..., -2] = 2.0 * m[..., -3] - m[..., -4]
    m[..., -1] = 2.0 * m[..., -2] - m[..., -3]
    dm = np.abs(np.diff(m, axis=-1))
    pm = np.abs(m[..., 1:] + m[..., :-1])
    w1 = dm[..., 2:] + 0.5 * pm[..., 2:]
    w2 = dm[..., :-2] + 0.5 * pm[..., :-2]
    w12 = w1 + w2
    # scipy compares with the largest weight of the whole 1-D line (here: of each line separately)
    defined = w12 > _BREAK_MULT * np.max(w12, axis=-1, keepdims=True)
    fill = 0.5 * (m[..., 3:] + m[..., :-3])
    with np.errstate(invalid="ignore", divide="ignore"):
        slope = m[..., 1:-2] + w2 / w12 * (m[..., 2:-1] - m[..., 1:-2])
    return np.where(defined, slope, fill)


@dataclass(frozen=True)
class GridValues:
    """Tables evaluated at points: values and partial derivatives (leading axis: table), and how
    far each point lies outside the grid (0 inside; signed, in axis units)."""

    f: np.ndarray
    f_x: np.ndarray
    f_y: np.ndarray
    outside_x: np.ndarray
    outside_y: np.ndarray


class HermiteGrid:
    """Piecewise bicubic Hermite surfaces of k tables on one grid, with C1 linear extrapolation.

    `tables` has shape (k, nx, ny): table, then x (rows), then y (columns). Evaluation is
    vectorised over any array shape of points; all k tables share the cell search.
    """

    def __init__(self, x, y, tables):
        self.x = np.array(x, dtype=float, order="C")  # a copy: writeable, as the kernel's one signature takes it
        self.y = np.array(y, dtype=float, order="C")
        tables = np.asarray(tables, dtype=float)
        if tables.ndim == 2:
            tables = tables[None]
        k, nx, ny = tables.shape
        if (nx, ny) != (self.x.size, self.y.size) or nx < 2 or ny < 2:
            raise ValueError(f"tables of shape {tables.shape[1:]} do not fit axes of {self.x.size} x {self.y.size}")
        if np.any(np.diff(self.x) <= 0) or np.any(np.diff(self.y) <= 0):
            raise ValueError("grid axes must be strictly increasing")
        f_y = makima_slopes(self.y, tables)
        f_x = np.moveaxis(makima_slopes(self.x, np.moveaxis(tables, 1, 2)), 2, 1)
        f_xy = np.moveaxis(makima_slopes(self.x, np.moveaxis(f_y, 1, 2)), 2, 1)
        self.nodes = (tables, f_x, f_y, f_xy)
        self.coef = np.ascontiguousarray(self._cell_coefficients(tables, f_x, f_y, f_xy))  # (k, nx-1, ny-1, 4, 4)

    def _cell_coefficients(self, f, f_x, f_y, f_xy) -> np.ndarray:
        hx = np.diff(self.x)[None, :, None]
        hy = np.diff(self.y)[None, None, :]
        k, nx, ny = f.shape
        corner = np.empty((k, nx - 1, ny - 1, 4, 4))

        def put(rows, cols, data):
            # rows/cols 0,1: values at the cell's low/high corner; 2,3: derivatives there
            corner[..., rows[0], cols[0]] = data[:, :-1, :-1]
            corner[..., rows[0], cols[1]] = data[:, :-1, 1:]
            corner[..., rows[1], cols[0]] = data[:, 1:, :-1]
            corner[..., rows[1], cols[1]] = data[:, 1:, 1:]

        put((0, 1), (0, 1), f)
        put((2, 3), (0, 1), f_x)
        put((0, 1), (2, 3), f_y)
        put((2, 3), (2, 3), f_xy)
        # derivatives in unit-cell coordinates t, u
        corner[..., 2:, :] *= hx[..., None, None]
        corner[..., :, 2:] *= hy[..., None, None]
        return np.einsum("am,...mn,bn->...ab", _L, corner, _L)

    def __call__(self, x, y) -> GridValues:
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        shape = np.broadcast_shapes(x.shape, y.shape)
        # copies of the broadcast points: contiguous and writeable (the kernel's one signature)
        surface, dx, dy = self._evaluate(np.array(np.broadcast_to(x, shape)).ravel(),
                                         np.array(np.broadcast_to(y, shape)).ravel())
        k = self.coef.shape[0]
        return GridValues(surface[0].reshape((k,) + shape), surface[1].reshape((k,) + shape),
                          surface[2].reshape((k,) + shape), dx.reshape(shape), dy.reshape(shape))

    def values(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(f, outside_x, outside_y) of __call__ without the gradients, for 1-d float arrays x and y of
        one shape (a kernel that reads the values only)."""
        surface, dx, dy = self._evaluate(x, y)
        return surface[0], dx, dy

    def _evaluate(self, x, y):
        """((f, df/dx, df/dy) of the continued surface (3, k, n), dx, dy) at 1-d float arrays x and y of
        one length (_surface_kernel)."""
        return _surface_kernel(kernel_vector(x), kernel_vector(y), self.x, self.y, self.coef)


@njit(**JIT)
def _cell(axis, c):
    """Index of the cell of `axis` holding c (clamped to the axis): the number of interior knots at or
    below c (a point on the upper edge is in the last cell)."""
    lo, hi = 0, axis.size - 2  # the cells 0 .. n - 2
    while lo < hi:  # the first cell whose upper knot is above c
        mid = (lo + hi) // 2
        if axis[mid + 1] <= c:
            lo = mid + 1
        else:
            hi = mid
    return lo


@njit(**JIT)
def _surface_kernel(x, y, x_axis, y_axis, coef):
    """Every table of `coef` (k, nx-1, ny-1, 4, 4) at the points (x, y): (surface, dx, dy) with surface
    (3, k, n) = E, dE/dx, dE/dy of the continued surface and dx, dy (n) the distances beyond the grid.

    At the clamped point c, in its cell with t = (c_x - x_i)/hx, u = (c_y - y_j)/hy and p = [1, t, t^2,
    t^3], p' = [0, 1, 2t, 3t^2]: a_u = a p(u) and a_u' = a p'(u) (the u contraction shared by f and
    f_x), then f = p(t) . a_u, f_x = p'(t) . a_u / hx, f_y = p(t) . a_u' / hy, f_xy = p'(t) . a_u' /
    (hx hy); E = f + f_x dx + f_y dy + f_xy dx dy, dE/dx = f_x + f_xy dy, dE/dy = f_y + f_xy dx."""
    k, n = coef.shape[0], x.size
    surface = np.empty((3, k, n))
    dx, dy = np.empty(n), np.empty(n)
    for p in range(n):
        cx = min(max(x[p], x_axis[0]), x_axis[-1])
        cy = min(max(y[p], y_axis[0]), y_axis[-1])
        i, j = _cell(x_axis, cx), _cell(y_axis, cy)
        hx, hy = x_axis[i + 1] - x_axis[i], y_axis[j + 1] - y_axis[j]
        t, u = (cx - x_axis[i]) / hx, (cy - y_axis[j]) / hy
        pt = (1.0, t, t * t, t * t * t)
        dt = (0.0, 1.0, 2.0 * t, 3.0 * t * t)
        pu = (1.0, u, u * u, u * u * u)
        du = (0.0, 1.0, 2.0 * u, 3.0 * u * u)
        ex, ey = x[p] - cx, y[p] - cy
        for q in range(k):
            a = coef[q, i, j]
            f = f_t = f_u = f_tu = 0.0
            for m in range(4):
                a_u = a[m, 0] * pu[0] + a[m, 1] * pu[1] + a[m, 2] * pu[2] + a[m, 3] * pu[3]
                a_du = a[m, 0] * du[0] + a[m, 1] * du[1] + a[m, 2] * du[2] + a[m, 3] * du[3]
                f += a_u * pt[m]
                f_t += a_u * dt[m]
                f_u += a_du * pt[m]
                f_tu += a_du * dt[m]
            f_x, f_y, f_xy = f_t / hx, f_u / hy, f_tu / (hx * hy)
            surface[0, q, p] = f + f_x * ex + f_y * ey + f_xy * ex * ey
            surface[1, q, p] = f_x + f_xy * ey
            surface[2, q, p] = f_y + f_xy * ex
        dx[p] = ex
        dy[p] = ey
    return surface, dx, dy

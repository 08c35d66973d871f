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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# Cubic Hermite matrix: [p(0), p(1), p'(0), p'(1)] -> power-basis coefficients [1, t, t^2, t^3].
_L = np.array([[1.0, 0.0, 0.0, 0.0],
               [0.0, 0.0, 1.0, 0.0],
               [-3.0, 3.0, -2.0, -1.0],
               [2.0, -2.0, 1.0, 1.0]])

_POW = np.arange(4.0)
_DPOW = np.array([0.0, 0.0, 1.0, 2.0])
_DPOW_C = np.arange(4.0)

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
        self.x = np.asarray(x, dtype=float)
        self.y = np.asarray(y, dtype=float)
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
        # for `_corner_values`, both axes side by side (row 0: x, row 1: y): the grid's bounds, the interior
        # knots a cell search needs, and per cell (i, j) its low corner, its widths and the divisors of
        # the unit-cell derivatives [[1, hx], [hy, hx hy]], rows of one table (one lookup per point)
        self._lo = np.array([[self.x[0]], [self.y[0]]])
        self._hi = np.array([[self.x[-1]], [self.y[-1]]])
        self._x_inner = self.x[1:-1]
        self._y_inner = self.y[1:-1]
        x_lo, y_lo = np.meshgrid(self.x[:-1], self.y[:-1], indexing="ij")
        hx, hy = np.meshgrid(np.diff(self.x), np.diff(self.y), indexing="ij")
        self._cell = np.array([x_lo, y_lo, hx, hy, np.ones_like(hx), hx, hy, hx * hy])  # (8, nx - 1, ny - 1)
        self.coef = self._cell_coefficients(tables, f_x, f_y, f_xy)  # (k, nx-1, ny-1, 4, 4)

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
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        shape = x.shape
        x = x.ravel()
        y = y.ravel()
        f, f_x, f_y, f_xy, dx, dy = self._corner_values(x, y)
        value = f + f_x * dx + f_y * dy + f_xy * dx * dy
        grad_x = f_x + f_xy * dy
        grad_y = f_y + f_xy * dx
        k = self.coef.shape[0]
        return GridValues(value.reshape((k,) + shape), grad_x.reshape((k,) + shape),
                          grad_y.reshape((k,) + shape), dx.reshape(shape), dy.reshape(shape))

    def values(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(f, outside_x, outside_y) of __call__ without the gradients, for 1-d float arrays x and y of
        one shape (a kernel that reads the values only; the same numbers, in fewer numpy calls)."""
        f, f_x, f_y, f_xy, dx, dy = self._corner_values(x, y)
        return f + f_x * dx + f_y * dy + f_xy * dx * dy, dx, dy

    def _corner_values(self, x, y):
        """(f, f_x, f_y, f_xy) at the clamped points (k, n) and the distances (dx, dy) beyond the grid.
        The two axes go through each step together, as rows of one array: at a single point the cost is
        the number of numpy calls, not their size."""
        p = np.array((x, y))
        # np.minimum/np.maximum: np.clip's Python wrapper dominates single-point calls
        c = np.minimum(np.maximum(p, self._lo), self._hi)
        # cell index: interior knots at or below the point (a point on the upper edge is in the last cell)
        i = self._x_inner.searchsorted(c[0], "right")
        j = self._y_inner.searchsorted(c[1], "right")
        cell = self._cell[:, i, j]
        t = ((c - cell[:2]) / cell[2:4])[..., None]  # (2, n, 1): t along x, u along y
        power, slope = t ** _POW, _DPOW_C * t ** _DPOW  # (2, n, 4): [1, t, t^2, t^3] and its derivative
        a = self.coef[:, i, j]  # (k, n, 4, 4)
        # contract u first (shared by f and f_x), then t: a_u[:, 0] from the powers of u, [:, 1] its slopes
        a_u = np.matmul(a[:, None], np.array((power[1], slope[1]))[..., None])[..., 0]  # (k, 2, n, 4)
        # [[f, f_x hx], [f_y hy, f_xy hx hy]] / [[1, hx], [hy, hx hy]]: (k, 2, 2, n)
        d = (a_u[:, :, None] * np.array((power[0], slope[0]))).sum(axis=-1) / cell[4:].reshape(2, 2, -1)
        dx, dy = p - c
        return d[:, 0, 0], d[:, 0, 1], d[:, 1, 0], d[:, 1, 1], dx, dy

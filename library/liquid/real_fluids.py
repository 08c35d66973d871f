"""Real-fluid liquid models: CoolProp equations of state, tabulated once, evaluated with numpy.

`TabulatedFluid` has the interface of `ConstantLiquid` (`properties(p, h)`, `h_from_T(p, T)`,
`T_min`, `T_max`) plus the boiling guard (`boiling`, `saturation_pressure`, `saturation_temperature`,
`describe`, `out_of_range`). The tables are built from CoolProp's Helmholtz equations of state and
transport correlations on first use, cached on disk (see `cache_dir`), and from then on every call is
a few vectorised numpy operations: no CoolProp call and no Python loop per point.

Why tables over (p, T) and not (p, h)
-------------------------------------
The liquid domain's valid states are compressed liquid (p < p_c, T <= T_sat(p)) and supercritical
fluid (p >= p_c). In (p, T) the saturation curve T_sat(p) is smooth right up to the critical point
(Clausius-Clapeyron), and the liquid properties are analytic up to it, so the table is split along
a *seam* T_s(p): T_s = T_sat(p) below p_c, and above p_c its continuation
1/T_s = 1/T_c + k (ln p - ln p_c), k = d(1/T_sat)/d(ln p) at p_c, which follows the line of maximum
cp (the Widom line) to within 0.3 K for hydrogen up to 8 p_c (bent below T_max where it would leave
the table, as for n-dodecane above ~2.3 MPa). Each side of the seam is a tensor-product cubic
spline in the mapped coordinates

    x = ln p,   u = (T - T_min)/(T_s - T_min)            in [0, 1]  (liquid side),
                u = 1 + (T - T_s)/(T_max - T_s)           in [1, 2]  (vapour / supercritical side),

so the liquid-vapour jump sits on a grid line and never rings into the liquid, and the steep
pseudo-critical rise of cp is approached monotonically from both sides. In (p, h) the same seam is
the saturated-liquid enthalpy h_l(p), whose slope dh_l/dp is infinite at the critical point, and the
two-phase band would sit inside the grid. The price of (p, T) is that T(p, h) needs a Newton
iteration; it runs vectorised on the table's own h(x, u), with bisection safeguard, to machine
precision, so T(p, h) and `h_from_T` are exact inverses of each other.

Interpolated quantities: h, ln rho, ln cp, ln mu, ln k (logarithms keep them positive and flatten
their variation over orders of magnitude). Each side is a piecewise bicubic Hermite patch per cell,
with nodal derivatives from not-a-knot cubic splines (scipy) along x and u separately in each of the
four blocks (below/above p_c x liquid/vapour side): C2 inside a block, C1 inside it within 5 % of
the critical point (where the slopes are limited against overshoot), C0 along the seam and the
p = p_c row. Nodes crowd towards p_c (distance ~ index^3) and towards the seam (^2 on the liquid
side, ^3 on the vapour side, where the pseudo-critical cp peak falls off within ~1 K). The derivatives

    drho/dp|h = rho (q_x - q_u h_x / h_u) / p,    drho/dh|p = rho q_u / h_u,   q = ln rho,

are those of the same interpolant (chain rule through the implicit T(p, h)). Outside the table
every quantity is extended linearly (first-order Taylor in x and u, with the cross term), so the
functions stay C1 and Newton can come back; `out_of_range` reports such states.

Between the seam enthalpies below p_c (h_l(p) < h < h_v(p): the two-phase band) the quantities are
blended linearly in h between saturated liquid and saturated vapour and T = T_sat(p). Those states
are flagged by `boiling`; the blend only keeps the functions continuous for the solver.

Sources: CoolProp (Bell et al., Ind. Eng. Chem. Res. 53 (2014) 2498), with
n-dodecane: EOS Lemmon & Huber, Energy Fuels 18 (2004) 960; viscosity and conductivity Huber et al.
  2004 (valid 263.6-700 K, so T_max = 700 K).
hydrogen, parahydrogen: EOS Leachman et al., JPCRD 38 (2009) 721; viscosity Muzny et al., JCED 58
  (2013) 969; conductivity Assael et al., JPCRD 40 (2011) 033101. Parahydrogen's melting line is at
  16.8 K at 10 MPa, so its T_min is 17 K.
Measured accuracy against direct CoolProp calls: docs/fluids.md, tests/validation/test_real_fluids.py.
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from hitecc.errors import DomainError

TABLE_FORMAT = 2  # bump when the node layout or the stored arrays change (invalidates caches)
QUANTITIES = ("h", "ln_rho", "ln_cp", "ln_mu", "ln_k")
H, LN_RHO, LN_CP, LN_MU, LN_K = range(len(QUANTITIES))


@dataclass(frozen=True)
class FluidSpec:
    """What to tabulate: CoolProp name, ranges [Pa, K] and node counts.

    n_p = (rows below p_c, rows above p_c), n_T = (nodes on the liquid side, on the vapour side);
    nodes crowd towards p_c and towards the seam: distance ~ (node index)^crowding_p, resp.
    ^crowding_T (liquid side, vapour side). `critical_offset` is the relative
    temperature offset of the one node standing for the critical point (where cp is infinite).
    """

    coolprop: str
    p_min: float
    p_max: float
    T_min: float
    T_max: float
    n_p: tuple[int, int] = (40, 40)
    n_T: tuple[int, int] = (40, 48)
    critical_offset: float = 2e-3
    crowding_p: float = 3.0
    crowding_T: tuple[float, float] = (2.0, 3.0)
    doc: str = ""


# Adding a CoolProp fluid is one line here (it then appears in the liquid nodes' `fluid` choices).
COOLPROP_FLUIDS: dict[str, FluidSpec] = {
    "n-dodecane": FluidSpec("n-Dodecane", 0.05e6, 8e6, 280.0, 700.0, n_T=(56, 56),
                            doc="n-dodecane (CoolProp), surrogate for JP-7-class jet fuel"),
    # hydrogen: denser grids for the steep pseudo-critical rise of cp just above p_c = 1.3 MPa
    "hydrogen": FluidSpec("Hydrogen", 0.1e6, 10e6, 14.0, 300.0, n_p=(48, 48), n_T=(80, 80),
                          doc="normal hydrogen (CoolProp)"),
    "parahydrogen": FluidSpec("ParaHydrogen", 0.1e6, 10e6, 17.0, 1000.0, n_p=(48, 48), n_T=(80, 130),
                              doc="parahydrogen (CoolProp), liquid-hydrogen storage"),
}


# ---------------------------------------------------------------------------------------------
# Piecewise cubic and bicubic Hermite evaluation (numpy only)
# ---------------------------------------------------------------------------------------------

_HERMITE = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [-3.0, 3.0, -2.0, -1.0], [2.0, -2.0, 1.0, 1.0]])


def _spline_derivative(x: np.ndarray, values: np.ndarray, axis: int, near_critical=None) -> np.ndarray:
    """Nodal first derivative of the not-a-knot cubic spline through `values` along `axis`.

    At nodes flagged `near_critical` (an array broadcastable to `values`) the slope is limited where
    the data are monotone, to 3 min(|secant left|, |secant right|) with the secants' sign (Hyman 1983,
    SIAM J. Sci. Stat. Comput. 4, 645): next to the critical point cp and k rise by orders of
    magnitude between nodes and the plain spline overshoots by as much. Elsewhere the spline slope
    is kept (the limiter would cost accuracy on the strongly graded grid)."""
    from scipy.interpolate import CubicSpline  # build time only

    d = CubicSpline(x, values, axis=axis).derivative()(x)
    if near_critical is None or not np.any(near_critical):
        return d
    d_plain = d
    d = np.moveaxis(d.copy(), axis, 0)
    secant = np.diff(np.moveaxis(values, axis, 0), axis=0) / np.diff(x).reshape((-1,) + (1,) * (d.ndim - 1))
    left, right = secant[:-1], secant[1:]
    bound = 3.0 * np.minimum(np.abs(left), np.abs(right)) * np.sign(left)
    inner = d[1:-1]
    limited = np.where(bound > 0, np.clip(inner, 0.0, bound), np.clip(inner, bound, 0.0))
    d[1:-1] = np.where(left * right > 0, limited, inner)
    for end, s in ((0, secant[0]), (-1, secant[-1])):  # end slopes: the end secant's sign, at most 3x it
        d[end] = np.where(s > 0, np.clip(d[end], 0.0, 3 * s), np.clip(d[end], 3 * s, 0.0))
    return np.where(near_critical, np.moveaxis(d, 0, axis), d_plain)


def _patch_coefficients(x, u, f, near_critical) -> np.ndarray:
    """Bicubic coefficients a[i, j, q, m, n] (f = sum a t^m s^n on cell (i, j)) of one block.

    f has shape (nq, nx, nu); nodal derivatives come from cubic splines, so away from the critical
    point the patches form the tensor-product spline of the block (C2 inside it)."""
    fx = _spline_derivative(x, f, 1, near_critical)
    fu = _spline_derivative(u, f, 2, near_critical)
    fxu = _spline_derivative(u, fx, 2)
    hx = np.diff(x)[:, None, None]
    hu = np.diff(u)[None, :, None]
    # G[q, i, j, 4, 4]: [[f00, f01, fu00, fu01], [f10, f11, fu10, fu11], [fx00, fx01, fxu00, fxu01], ...]
    g = np.empty(f.shape[:1] + (len(x) - 1, len(u) - 1, 4, 4))
    corners = ((0, 0), (0, 1), (1, 0), (1, 1))
    for a, b in corners:
        sx, su = slice(a, len(x) - 1 + a), slice(b, len(u) - 1 + b)
        g[..., a, b] = f[:, sx, su]
        g[..., a, 2 + b] = fu[:, sx, su] * hu[..., 0]
        g[..., 2 + a, b] = fx[:, sx, su] * hx[..., 0]
        g[..., 2 + a, 2 + b] = fxu[:, sx, su] * hx[..., 0] * hu[..., 0]
    coeff = np.einsum("mk,qijkl,nl->ijqmn", _HERMITE, g, _HERMITE)
    return np.ascontiguousarray(coeff)


class _PatchGrid:
    """Bicubic patches on a grid of cells with edges `x_edges` x `u_edges`. Blocks of cells may have
    different nodal derivatives on a common edge (C0 there). Beyond the outer edges every quantity
    is extended by its first-order Taylor polynomial with the cross term, f + f_x dx + f_u du +
    f_xu dx du, which keeps it C1; that extension is built into the basis vectors (`_basis`).

    Layouts (chosen so that each evaluation is one gather and one small batched matmul):
    coeff[i, j, 4 m + k, q] for all quantities, h_coeff[i, j, m, k] and h_left[i, m, j] for h."""

    def __init__(self, x_edges, u_edges, coeff):
        self.x_edges, self.u_edges = x_edges, u_edges
        self.hx, self.hu = np.diff(x_edges), np.diff(u_edges)
        self._x_inner = np.ascontiguousarray(x_edges[1:-1])
        cx, cu, nq = coeff.shape[:3]
        self.coeff = np.ascontiguousarray(coeff.transpose(0, 1, 3, 4, 2).reshape(cx, cu, 16, nq))
        self.h_coeff = np.ascontiguousarray(coeff[:, :, H])
        self.h_left = np.ascontiguousarray(coeff[:, :, H, :, 0].transpose(0, 2, 1))
        # the same arrays with the cell axes flattened: a gather by flat cell index (np.take) is
        # cheaper than indexing two axes
        self._cu = cu
        self._coeff_flat = self.coeff.reshape(cx * cu, 16, nq)
        self._h_coeff_flat = self.h_coeff.reshape(cx * cu, 4, 4)

    def x_basis(self, x):
        """(cell index, (n, 2, 4) basis, flat index of the cell row): row 0 of the basis gives values,
        row 1 d/dx, for sum_m row[m] c[m, k]; cell (i, j) is flat index i * (u cells) + j."""
        # the cell = the number of interior edges <= x: clamped to the first/last cell without
        # further operations (and the method searchsorted, like take, costs less than np.searchsorted)
        i = self._x_inner.searchsorted(x, side="right")
        hx = self.hx[i]
        return i, _basis((x - self.x_edges[i]) / hx, hx), i * self._cu

    def h_edges(self, xb):
        """h on every u-cell's left edge at each point's x: (n, u cells)."""
        i, basis, _ = xb
        return (basis[:, :1] @ self.h_left.take(i, axis=0))[:, 0]

    def h_cubic(self, xb, j):
        """Coefficients b[n, k] of the cubic h(s) on u-cell j (an array, or one int for all points) at
        each point's x."""
        _, basis, row = xb
        return (basis[:, :1] @ self._h_coeff_flat.take(row + j, axis=0))[:, 0]

    def evaluate(self, xb, j, s):
        """f, f_x, f_u (each (quantities, n)) on u-cells j at local coordinates s."""
        _, basis, row = xb
        ub = _basis(s, self.hu[j])
        # the rows (x value, u value), (x slope, u value), (x value, u slope) of the tensor products,
        # written in place (cheaper than gathering the basis rows by fancy indexing)
        products = np.empty((len(s), 3, 4, 4))
        np.multiply(basis[:, :, :, None], ub[:, :1, None, :], out=products[:, :2])
        np.multiply(basis[:, :1, :, None], ub[:, 1:, None, :], out=products[:, 2:])
        m = products.reshape(len(s), 3, 16) @ self._coeff_flat.take(row + j, axis=0)  # (n, 3, quantities)
        return m.transpose(1, 2, 0)  # f, f_x, f_u

    def u_cell(self, u, lo, hi):
        """u-cell of u (searched between cells lo and hi) and the local coordinate s."""
        j = np.minimum(np.maximum(self.u_edges.searchsorted(u, side="right") - 1, lo), hi)
        return j, (u - self.u_edges[j]) / self.hu[j]


class _XCubic:
    """A function of x alone on the grid's x cells (cubic Hermite from nodal values and slopes)."""

    def __init__(self, x_edges, values, slopes):
        hx = np.diff(x_edges)
        g = np.stack([values[:-1], values[1:], slopes[:-1] * hx, slopes[1:] * hx], axis=1)
        self.coeff = g @ _HERMITE.T  # (cells, 4): powers of t

    def __call__(self, xb):
        i, basis, _ = xb
        return (basis[:, :1] @ self.coeff.take(i, axis=0)[:, :, None])[:, 0, 0]


def _basis(t, h):
    """(n, 2, 4) Hermite-power basis at local coordinate t of cells of width h: [t^m, d(t^m)/dx]
    for t in [0, 1], and outside the linear extension [t_c^m + m t_c^(m-1) (t - t_c), const]."""
    tc = np.minimum(np.maximum(t, 0.0), 1.0)  # = np.clip, without its Python-level overhead
    d = t - tc
    out = np.empty(t.shape + (2, 4))
    out[:, :, 0] = _ONE_ZERO
    out[:, 0, 1] = t
    if d.any():  # some t outside [0, 1] (or NaN)
        out[:, 0, 2] = tc * (tc + 2 * d)
        out[:, 0, 3] = tc * tc * (tc + 3 * d)
    else:  # the usual case, d = 0: the same numbers (tc + 0 = tc) with fewer operations
        tt = tc * tc
        out[:, 0, 2] = tt
        out[:, 0, 3] = tt * tc
    out[:, 1, 1] = 1.0 / h
    out[:, 1, 2] = 2.0 * tc / h
    out[:, 1, 3] = 3.0 * tc * tc / h
    return out


_ONE_ZERO = np.array([1.0, 0.0])  # the basis' constant column (value 1, slope 0)
_HORNER_FACTORS = np.array([[[1.0], [2.0]], [[1.0], [3.0]]])  # (c2, 2 c2), (c3, 3 c3): see _solve_new


class _Cubic1D:
    """A cubic spline y(x) (scipy coefficients), evaluated with numpy, extended linearly outside."""

    def __init__(self, x, y):
        from scipy.interpolate import CubicSpline

        spline = CubicSpline(x, y)
        self.x, self.c = np.asarray(x, float), spline.c
        self.d0, self.d1 = float(spline(x[0], 1)), float(spline(x[-1], 1))

    def __call__(self, x):
        """(y, dy/dx) at x."""
        x = np.asarray(x, dtype=float)
        xc = np.minimum(np.maximum(x, self.x[0]), self.x[-1])  # np.clip without its overhead
        i = np.minimum(np.maximum(self.x.searchsorted(xc, side="right") - 1, 0), len(self.x) - 2)
        d = xc - self.x[i]
        c = self.c.take(i, axis=1)
        y = ((c[0] * d + c[1]) * d + c[2]) * d + c[3]
        dy = (3 * c[0] * d + 2 * c[1]) * d + c[2]
        dy = np.where(x < self.x[0], self.d0, np.where(x > self.x[-1], self.d1, dy))
        return y + dy * (x - xc), dy

    def value(self, x):
        """y at x (the first of `__call__`'s results, without computing the slope where it is not needed)."""
        x = np.asarray(x, dtype=float)
        if not (x.size and self.x[0] <= x.min() and x.max() <= self.x[-1]):  # outside (or NaN, or empty)
            return self(x)[0]  # the linear extension
        return self.value_inside(x)

    def value_inside(self, x):
        """y at x (a float array) within [x[0], x[-1]]; the same numbers as `__call__`'s y there."""
        # searchsorted(side="right") is >= 1 for x >= x[0]: only the last knot needs the clamp
        i = np.minimum(self.x.searchsorted(x, side="right") - 1, len(self.x) - 2)
        d = x - self.x[i]
        c0, c1, c2, c3 = self.c.take(i, axis=1)
        return ((c0 * d + c1) * d + c2) * d + c3  # = __call__'s y + dy (x - xc), x = xc inside


# ---------------------------------------------------------------------------------------------
# Building the node data from CoolProp (once; cached on disk)
# ---------------------------------------------------------------------------------------------


def _clustered(a: float, b: float, n: int, power: float) -> np.ndarray:
    """n nodes from a to b, crowded towards a: x - a ~ t^power (b < a is allowed)."""
    t = np.linspace(0.0, 1.0, n)
    return a + (b - a) * t**power


def build_nodes(spec: FluidSpec) -> dict[str, np.ndarray]:
    """Evaluate CoolProp on the table nodes: the arrays `TabulatedFluid` is made from."""
    try:
        import CoolProp.CoolProp as CP
    except ImportError as exc:  # an optional dependency: say which fluid needs it and how to get it
        raise ModuleNotFoundError(f"fluid {spec.coolprop!r} needs CoolProp: pip install 'hitecc[real-fluids]'") from exc

    state = CP.AbstractState("HEOS", spec.coolprop)
    p_c, T_c = state.p_critical(), state.T_critical()
    x_c = np.log(p_c)
    x_sub = _clustered(x_c, np.log(spec.p_min), spec.n_p[0], spec.crowding_p)[::-1]
    x_sup = _clustered(x_c, np.log(spec.p_max), spec.n_p[1], spec.crowding_p)
    # seam below p_c: the vapour-pressure curve; one extra dense set for saturation_pressure(T)
    T_sat = np.empty(len(x_sub))
    for i, x in enumerate(x_sub[:-1]):
        state.update(CP.PQ_INPUTS, float(np.exp(x)), 0.0)
        T_sat[i] = state.T()
    T_sat[-1] = T_c
    T_vp = np.linspace(max(spec.T_min, state.Ttriple()), T_c, 200)
    ln_p_vp = np.empty(len(T_vp))
    for i, T in enumerate(T_vp[:-1]):
        state.update(CP.QT_INPUTS, 0.0, float(T))
        ln_p_vp[i] = np.log(state.p())
    ln_p_vp[-1] = x_c
    u_liq = _clustered(1.0, 0.0, spec.n_T[0], spec.crowding_T[0])[::-1]
    u_vap = _clustered(1.0, 2.0, spec.n_T[1], spec.crowding_T[1])
    seam = _seam(x_sub, T_sat, T_c, x_c, spec.T_max)
    blocks = {}
    for xname, xs in (("sub", x_sub), ("sup", x_sup)):
        T_s = seam(xs)[0]
        for uname, us in (("liq", u_liq), ("vap", u_vap)):
            f = np.empty((len(QUANTITIES), len(xs), len(us)))
            for i, x in enumerate(xs):
                p = p_c if x == x_c else float(np.exp(x))
                for j, u in enumerate(us):
                    T = spec.T_min + u * (T_s[i] - spec.T_min) if uname == "liq" else T_s[i] + (u - 1) * (
                        spec.T_max - T_s[i])
                    f[:, i, j] = _node(state, CP, p, T, p_c, T_c, spec, on_seam=(u == 1.0),
                                       liquid=(uname == "liq"), subcritical=(xname == "sub"))
            if not np.all(np.isfinite(f)):  # e.g. a node so close to the critical point that CoolProp fails
                raise ValueError(f"{spec.coolprop}: non-finite CoolProp values on the table nodes; coarsen the grid")
            blocks[f"{xname}_{uname}"] = f
    return {"x_sub": x_sub, "x_sup": x_sup, "T_sat": T_sat, "u_liq": u_liq, "u_vap": u_vap,
            "T_vp": T_vp, "ln_p_vp": ln_p_vp, "critical": np.array([p_c, T_c]), **blocks}


def _node(state, CP, p, T, p_c, T_c, spec, on_seam, liquid, subcritical) -> list[float]:
    """Table quantities at one node. Seam nodes below p_c are saturated liquid/vapour, evaluated
    as single-phase states at the saturated density; the critical node is moved off the singularity."""
    if on_seam and p == p_c:
        T = T_c * (1 + spec.critical_offset)
        state.update(CP.PT_INPUTS, p_c, T)
    elif on_seam and subcritical:
        state.update(CP.PQ_INPUTS, p, 0.0 if liquid else 1.0)
        rho, T = state.rhomass(), state.T()
        state.specify_phase(CP.iphase_liquid if liquid else CP.iphase_gas)
        state.update(CP.DmassT_INPUTS, rho, T)
        state.unspecify_phase()
    elif subcritical:
        state.specify_phase(CP.iphase_liquid if liquid else CP.iphase_gas)
        state.update(CP.PT_INPUTS, p, T)
        state.unspecify_phase()
    else:
        state.update(CP.PT_INPUTS, p, T)
    return [state.hmass(), np.log(state.rhomass()), np.log(state.cpmass()), np.log(state.viscosity()),
            np.log(state.conductivity())]


def _seam(x_sub, T_sat, T_c, x_c, T_max):
    """T_s(x) and dT_s/dx: the vapour-pressure curve below p_c; above it the continuation with the
    same slope of 1/T in ln p (close to the line of maximum cp), bent smoothly (tanh) so that it
    stays below T_top = T_c + 0.8 (T_max - T_c) and the vapour side keeps a positive width."""
    below = _Cubic1D(x_sub, T_sat)
    slope_inv = -float(below(x_c)[1]) / T_c**2  # d(1/T)/dx at the critical point
    span = 0.8 * (T_max - T_c)

    def seam(x):
        x = np.asarray(x, dtype=float)
        T_b, dT_b = below(np.minimum(x, x_c))
        inv = 1.0 / T_c + slope_inv * (x - x_c)
        T_ext = 1.0 / inv
        dT_ext = -slope_inv * T_ext**2
        bent = np.tanh((T_ext - T_c) / span)
        T_a = T_c + span * bent
        dT_a = (1.0 - bent**2) * dT_ext
        sup = x > x_c
        return np.where(sup, T_a, T_b), np.where(sup, dT_a, dT_b)

    return seam


def cache_dir() -> Path:
    """Where built tables are kept: $HITECC_CACHE_DIR, else $XDG_CACHE_HOME/hitecc, else ~/.cache/hitecc."""
    if os.environ.get("HITECC_CACHE_DIR"):
        return Path(os.environ["HITECC_CACHE_DIR"])
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "hitecc"


def _cache_path(name: str, spec: FluidSpec) -> Path | None:
    from importlib import metadata

    try:  # the installed version, read without importing CoolProp (its import takes seconds)
        version = metadata.version("CoolProp")
    except metadata.PackageNotFoundError:
        return None
    key = json.dumps({"spec": asdict(spec), "coolprop": version, "format": TABLE_FORMAT}, sort_keys=True)
    digest = hashlib.sha256(key.encode()).hexdigest()[:16]
    return cache_dir() / "fluids" / f"{name}-{digest}.npz"


def load_nodes(name: str, spec: FluidSpec, use_cache: bool = True) -> dict[str, np.ndarray]:
    """Node data from the disk cache, or built from CoolProp (and then cached if possible)."""
    path = _cache_path(name, spec) if use_cache else None
    if path is not None and path.exists():
        try:
            with np.load(path) as data:
                return {k: data[k] for k in data.files}
        except (OSError, ValueError, KeyError):  # a truncated or foreign file: rebuild it
            pass
    nodes = build_nodes(spec)
    if path is not None:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            tmp = path.with_suffix(f".{os.getpid()}.tmp.npz")
            np.savez(tmp, **nodes)
            os.replace(tmp, path)
        except OSError:  # read-only home: keep the table in memory only
            pass
    return nodes


# ---------------------------------------------------------------------------------------------
# The fluid model
# ---------------------------------------------------------------------------------------------


class TabulatedFluid:
    """A CoolProp fluid on (ln p, T) tables; same interface as `ConstantLiquid` plus the boiling guard.

    All methods take arrays (or scalars) of p [Pa], h [J/kg] or T [K] and work elementwise.
    """

    def __init__(self, name: str, spec: FluidSpec, nodes: dict[str, np.ndarray], coeff: np.ndarray | None = None):
        """`coeff`: the patch coefficients `table_coefficients(spec, nodes)` (computed if not given)."""
        self.name, self.spec, self.doc = name, spec, spec.doc
        self.T_min, self.T_max = spec.T_min, spec.T_max
        self.p_min, self.p_max = spec.p_min, spec.p_max
        self.p_critical, self.T_critical = (float(v) for v in nodes["critical"])
        x_sub, x_sup, u_liq, u_vap = nodes["x_sub"], nodes["x_sup"], nodes["u_liq"], nodes["u_vap"]
        self._x_c = float(x_sub[-1])
        nul = len(u_liq) - 1
        if coeff is None:
            coeff = table_coefficients(spec, nodes)
        seam = _seam(x_sub, nodes["T_sat"], self.T_critical, self._x_c, spec.T_max)
        self._grid = _PatchGrid(np.concatenate([x_sub, x_sup[1:]]), np.concatenate([u_liq, u_vap[1:]]), coeff)
        self._nl, self._nu = nul, coeff.shape[1]  # liquid-side cells are 0 .. nl-1
        self._T_seam = _XCubic(self._grid.x_edges, *seam(self._grid.x_edges))
        self._ln_p_vp = _Cubic1D(nodes["T_vp"], nodes["ln_p_vp"])
        # temperatures where saturation_pressure is the plain spline (no extension, no NaN)
        self._T_vp_range = (float(self._ln_p_vp.x[0]), min(float(self._ln_p_vp.x[-1]), self.T_critical))
        # enthalpy bounds of the table over its whole pressure range (h(p, T_min) and h(p, T_max)
        # depend on p: for hydrogen at 300 K, h(10 MPa) exceeds h(0.1 MPa) by 47 kJ/kg)
        p_sweep = np.geomspace(self.p_min, self.p_max, 64)
        self.h_range = (float(self.h_from_T(p_sweep, self.T_min).min()),
                        float(self.h_from_T(p_sweep, self.T_max).max()))

    # ---- coordinates -----------------------------------------------------------------------
    def _x(self, p):
        # ln p; a (non-physical) p <= 0 from a Newton iterate is floored so the numbers stay finite
        return np.log(np.maximum(p, 1e-3 * self.p_min))

    @staticmethod
    def _flat(*arrays):
        if all(type(a) is np.ndarray and a.ndim == 1 and a.dtype == np.float64 for a in arrays) and len(
                {a.shape for a in arrays}) == 1:  # the common case (node arrays): no broadcasting needed
            return arrays[0].shape, list(arrays)
        arrays = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in arrays))
        return arrays[0].shape, [a.ravel() for a in arrays]

    def _u_cell(self, T, T_s):
        """u-cell and local coordinate of temperature T (seam temperature T_s)."""
        vapour = T > T_s
        u = np.where(vapour, 1.0 + (T - T_s) / (self.T_max - T_s), (T - self.T_min) / (T_s - self.T_min))
        j, s = self._grid.u_cell(u, np.where(vapour, self._nl, 0), np.where(vapour, self._nu - 1, self._nl - 1))
        return j, s

    def _T(self, j, s, T_s):
        u = self._grid.u_edges[j] + s * self._grid.hu[j]
        liquid = u <= 1.0
        if liquid.all():  # the usual case: the vapour-side formula is not needed
            return self.T_min + u * (T_s - self.T_min)
        return np.where(liquid, self.T_min + u * (T_s - self.T_min), T_s + (u - 1.0) * (self.T_max - T_s))

    def _h_saturated_liquid(self, xb):
        c0, c1, c2, c3 = self._grid.h_cubic(xb, self._nl - 1).T
        return ((c3 + c2) + c1) + c0  # the cubic at s = 1 in h_from_T's Horner order: same rounding

    def _solve(self, x, h):
        """Table state at (x = ln p, h): x basis, u-cell j, local s, vapour side, two-phase band, the
        seam enthalpies h_l and h_v, and whether any point is in the band.

        At each point's x, h is a piecewise cubic in u: the cell is found from the cell-edge values,
        then Newton runs on that cell's cubic (bracketed fallback; beyond the grid the extension is
        linear and solved in one step). The last call's result is kept: the state checks at an output
        time (`out_of_range`, `boiling`) ask about the states whose properties were just computed."""
        found = self._last_solve_at(x, h)
        if found is not None:
            return found
        result = self._solve_new(x, h)
        self._last_solve = ((x.tobytes(), h.tobytes()), result)
        return result

    def _last_solve_at(self, x, h):
        """The kept `_solve` result if it was computed at these very (x, h) (compared bit for bit:
        cheaper than np.array_equal, and equal bits give equal results), else None."""
        last = self.__dict__.get("_last_solve")
        if last is not None and last[0] == (x.tobytes(), h.tobytes()):
            return last[1]
        return None

    def _solve_new(self, x, h):
        """`_solve` without the kept result; also returns whether any point is in the two-phase band.
        The work of a side of the seam, of the band and of the extrapolation beyond the grid is skipped
        when no point needs it (calls on a few points cost numpy's per-operation overhead, not
        arithmetic); the numbers are those of the general formulas."""
        xb = self._grid.x_basis(x)
        left = self._grid.h_edges(xb)  # (n, cells)
        nl = self._nl
        h_l, h_v = self._h_saturated_liquid(xb), left[:, nl]
        vapour = h > h_l
        band = vapour & (h < h_v)
        any_band = bool(band.any())
        if any_band:
            vapour &= ~band
        # u-cell: from the number of cell left edges at or below h on the point's side of the seam
        hc = h[:, None]
        n_vapour = np.count_nonzero(vapour)
        if n_vapour:
            j = j_vapour = np.maximum(nl - 1 + (left[:, nl:] <= hc).sum(axis=1), nl)
        if n_vapour < len(h) or not n_vapour:  # (no point at all: the liquid branch, on empty arrays)
            j = np.minimum(np.maximum((left[:, :nl] <= hc).sum(axis=1) - 1, 0), nl - 1)
            if n_vapour:  # points on both sides
                j = np.where(vapour, j_vapour, j)
        coefficients = self._grid.h_cubic(xb, j)
        c0, c1, c2, c3 = coefficients.T
        h1 = c0 + c1 + c2 + c3
        dh = h - c0
        s = dh / np.where(h1 != c0, h1 - c0, 1.0)
        inside = (s >= -1e-9) & (s <= 1.0 + 1e-9)  # h on a cell edge may round to just outside it
        s_inside = np.minimum(np.maximum(s, 0.0), 1.0)
        if inside.all():  # the usual case: no point beyond the grid
            s = s_inside
        else:
            s = np.where(inside, s_inside, np.where(s < 0.0, dh / c1, 1.0 + (h - h1) / (c1 + 2 * c2 + 3 * c3)))
            if not np.all(inside | (j == 0) | (j == self._nu - 1) | band):  # pragma: no cover - table bug
                raise DomainError(f"{self.name}: enthalpy not monotonic in the table")
        # rows (c2, 2 c2) and (c3, 3 c3): Horner's scheme for the cubic and its slope in one pass of
        # 2-row operations, the same numbers as ((c3 s + c2) s + c1) and ((3 c3 s + 2 c2) s + c1)
        (c2_rows, c3_rows) = coefficients.T[2:, None, :] * _HORNER_FACTORS
        # Each point stops at its own convergence (it keeps the s of the step that was <= 1e-9), so a
        # point's result does not depend on the other points of the call: the properties of a batch are
        # those of its points called one by one, to the last bit (a Jacobian's perturbed nodes are
        # computed in one call: hitecc.assembly.partial).
        active = inside.copy()  # the points outside the grid were solved in closed form above
        for _ in range(8):  # plain Newton, clipped to the cell: converges in 2-4 steps on these cubics
            rows = c3_rows * s
            rows += c2_rows
            rows *= s
            rows += c1  # rows[0]: (c3 s + c2) s + c1, rows[1]: the slope (3 c3 s + 2 c2) s + c1
            r = rows[0] * s + c0 - h
            step = r / rows[1]
            s = np.where(active, np.minimum(np.maximum(s - step, 0.0), 1.0), s)
            active &= ~(np.abs(step) <= 1e-9)  # quadratic convergence: s is now exact to rounding (NaN: not)
            if not active.any():
                break
        else:
            s = self._bracketed(c0, c1, c2, c3, h, s, active)
        if any_band:
            s = np.where(band, 0.0, s)
            j = np.where(band, nl, j)  # the band's u = 1 (vapour edge); values come from `_band`
        return xb, j, s, vapour, band, h_l, h_v, any_band

    def _bracketed(self, c0, c1, c2, c3, h, s, active):
        """Newton with bisection safeguard on [0, 1] for the `active` points (the fallback of `_solve`;
        as there, each point stops at its own convergence)."""
        lo, hi = np.zeros_like(s), np.ones_like(s)
        active = active.copy()
        for _ in range(100):
            r = ((c3 * s + c2) * s + c1) * s + c0 - h
            lo, hi = np.where(r < 0, s, lo), np.where(r > 0, s, hi)
            s_new = s - r / ((3 * c3 * s + 2 * c2) * s + c1)
            s_new = np.where(~np.isfinite(s_new) | (s_new < lo) | (s_new > hi), 0.5 * (lo + hi), s_new)
            s_new = np.where(active, s_new, s)
            # converged to rounding: h ~ 1e5..1e7 J/kg carries ~1e-16 relative noise
            active &= ~((np.abs(s_new - s) <= 1e-15) | (np.abs(r) <= 1e-14 * np.abs(h)))
            s = s_new
            if not active.any():
                return s
        raise DomainError(f"{self.name}: T(p, h) iteration did not converge")  # pragma: no cover

    # ---- the liquid-model interface ----------------------------------------------------------
    def h_from_T(self, p, T):
        """h(p, T) from the same table as `properties` (its exact inverse)."""
        shape, (p, T) = self._flat(p, T)
        xb = self._grid.x_basis(self._x(p))
        j, s = self._u_cell(T, self._T_seam(xb))
        c0, c1, c2, c3 = self._grid.h_cubic(xb, j).T
        sc = np.minimum(np.maximum(s, 0.0), 1.0)  # beyond the grid's first/last cell: the linear extension
        h = ((c3 * sc + c2) * sc + c1) * sc + c0 + ((3 * c3 * sc + 2 * c2) * sc + c1) * (s - sc)
        return h.reshape(shape)

    def properties(self, p: np.ndarray, h: np.ndarray) -> dict[str, np.ndarray]:
        """T, rho, drho_dp (at constant h), drho_dh (at constant p), cp, mu, k at (p, h)."""
        shape, (p, h) = self._flat(p, h)
        x = self._x(p)
        xb, j, s, vapour, band, h_l, h_v, any_band = self._solve(x, h)
        f, fx, fu = self._grid.evaluate(xb, j, s)
        # through u(x, h): du/dx|h = -h_x/h_u, du/dh|x = 1/h_u
        q, q_x, q_h = f[1:], fx[1:] - fu[1:] * (fx[0] / fu[0]), fu[1:] / fu[0]
        T_s = self._T_seam(xb)
        T = self._T(j, s, T_s)
        if any_band:
            q, q_x, q_h, T = self._band(xb, h, band, h_l, h_v, q, q_x, q_h, T, T_s)
        rho = np.exp(q[0])
        out = {"T": T, "rho": rho, "drho_dp": rho * q_x[0] / p, "drho_dh": rho * q_h[0],  # dx/dp = 1/p
               "cp": np.exp(q[1]), "mu": np.exp(q[2]), "k": np.exp(q[3])}
        if shape == T.shape:  # 1-d input (the common case): the arrays have its shape already
            return out
        return {key: value.reshape(shape) for key, value in out.items()}

    def _band(self, xb, h, band, h_l, h_v, q, q_x, q_h, T, T_s):
        """Linear blend in h across the two-phase band (p < p_c, h_l < h < h_v); flagged by `boiling`."""
        n = len(h)
        fl, flx, _ = self._grid.evaluate(xb, np.full(n, self._nl - 1), np.ones(n))
        fv, fvx, _ = self._grid.evaluate(xb, np.full(n, self._nl), np.zeros(n))
        width = np.where(band, h_v - h_l, 1.0)
        w = (h - h_l) / width
        w_x = -(flx[0] + w * (fvx[0] - flx[0])) / width
        qb = fl[1:] + w * (fv[1:] - fl[1:])
        qb_x = flx[1:] + w * (fvx[1:] - flx[1:]) + (fv[1:] - fl[1:]) * w_x
        qb_h = (fv[1:] - fl[1:]) / width
        return (np.where(band, qb, q), np.where(band, qb_x, q_x), np.where(band, qb_h, q_h),
                np.where(band, T_s, T))

    # ---- the boiling guard ---------------------------------------------------------------------
    limited = True  # nodes of this fluid have their accepted states checked (see _LiquidNode)

    def saturation_temperature(self, p):
        """T_sat(p) [K] below the critical pressure, NaN at and above it."""
        p = np.asarray(p, dtype=float)
        shape, (p,) = self._flat(p)
        T_s = self._T_seam(self._grid.x_basis(self._x(p)))
        return np.where(p < self.p_critical, T_s, np.nan).reshape(shape)

    def saturation_pressure(self, T):
        """Vapour pressure p_sat(T) [Pa] (tabulated); NaN above the critical temperature, where
        there is none (so a check `p < p_sat(T)` is False for supercritical fluid)."""
        T = np.asarray(T, dtype=float)
        lo, hi = self._T_vp_range
        if T.ndim == 1 and T.size and lo <= T.min() and T.max() <= hi:  # the usual case: all within the table
            return np.exp(self._ln_p_vp.value_inside(T))  # (the general formulas give these numbers there)
        p = np.exp(self._ln_p_vp.value(np.minimum(T, self.T_critical)))
        return np.where(T <= self.T_critical, p, np.nan)

    def boiling(self, p, h):
        """True where p < p_c and h lies between saturated liquid and saturated vapour at p: the fluid
        is boiling there. (A superheated vapour, hydrogen heated above T_c and throttled, say, is a
        single-phase state and is not flagged.)"""
        shape, (p, h) = self._flat(p, h)
        x = self._x(p)
        last = self._last_solve_at(x, h)
        if last is not None:
            h_l, h_v = last[5], last[6]  # the same numbers as below, from `_solve` at this state
        else:
            xb = self._grid.x_basis(x)
            h_l, h_v = self._h_saturated_liquid(xb), self._grid.h_edges(xb)[:, self._nl]
        return ((p < self.p_critical) & (h >= h_l) & (h <= h_v)).reshape(shape)

    def out_of_range(self, p, h):
        """True where (p, h) lies outside the table: p outside [p_min, p_max], T outside [T_min, T_max]."""
        shape, (p, h) = self._flat(p, h)
        _, j, s, *_ = self._solve(self._x(p), h)
        tol = 1e-9
        bad = ((p < self.p_min * (1 - tol)) | (p > self.p_max * (1 + tol))
               | ((j == 0) & (s < -tol)) | ((j == self._nu - 1) & (s > 1 + tol)))
        return bad.reshape(shape)

    def describe(self, p, h) -> str:
        """One state in words, for error messages: pressure, temperature and saturation temperature."""
        p, h = float(np.ravel(p)[0]), float(np.ravel(h)[0])
        T = float(self.properties(np.array([p]), np.array([h]))["T"][0])
        text = f"p = {p / 1e6:.4g} MPa, T = {T:.4g} K"
        if p < self.p_critical:
            return text + f", saturation temperature {float(self.saturation_temperature(p)):.4g} K at that pressure"
        return text + f" (above the critical pressure {self.p_critical / 1e6:.4g} MPa: no boiling)"


def tabulated(name: str, use_cache: bool = True) -> TabulatedFluid:
    """The tabulated model of a fluid in COOLPROP_FLUIDS (built or loaded from the disk cache)."""
    spec = COOLPROP_FLUIDS[name]
    nodes = load_nodes(name, spec, use_cache)
    return TabulatedFluid(name, spec, nodes, load_coefficients(name, spec, nodes, use_cache))


def table_coefficients(spec: FluidSpec, nodes: dict[str, np.ndarray]) -> np.ndarray:
    """Bicubic patch coefficients a[i, j, q, m, n] of the whole table (both sides of the seam, below
    and above p_c) from its node data."""
    p_c, T_c = (float(v) for v in nodes["critical"])
    x_sub, x_sup, u_liq, u_vap = nodes["x_sub"], nodes["x_sup"], nodes["u_liq"], nodes["u_vap"]
    nxs, nul = len(x_sub) - 1, len(u_liq) - 1
    coeff = np.empty((nxs + len(x_sup) - 1, nul + len(u_vap) - 1, len(QUANTITIES), 4, 4))
    seam = _seam(x_sub, nodes["T_sat"], T_c, float(x_sub[-1]), spec.T_max)
    for xname, xs, xsl in (("sub", x_sub, slice(0, nxs)), ("sup", x_sup, slice(nxs, None))):
        T_s = seam(xs)[0][:, None]
        for uname, us, usl in (("liq", u_liq, slice(0, nul)), ("vap", u_vap, slice(nul, None))):
            T = spec.T_min + us * (T_s - spec.T_min) if uname == "liq" else T_s + (us - 1) * (spec.T_max - T_s)
            near = (np.abs(np.exp(xs)[:, None] / p_c - 1) < 0.05) & (np.abs(T / T_c - 1) < 0.05)
            coeff[xsl, usl] = _patch_coefficients(xs, us, nodes[f"{xname}_{uname}"], near[None])
    return coeff


COEFF_FORMAT = 1  # bump when `table_coefficients` changes (invalidates the cached coefficients)


def load_coefficients(name: str, spec: FluidSpec, nodes: dict[str, np.ndarray], use_cache: bool = True) -> np.ndarray:
    """`table_coefficients` from the disk cache, or computed (and then cached if possible). They are
    a pure function of the node data, so the file is keyed by a hash of the nodes: building them
    (scipy splines and a 5-index einsum) takes 50-80 ms, a quarter to a third of loading a network
    with a real fluid; reading them takes a few."""
    if not use_cache:
        return table_coefficients(spec, nodes)
    digest = hashlib.sha256(str(COEFF_FORMAT).encode())
    for key in sorted(nodes):
        digest.update(key.encode())
        digest.update(np.ascontiguousarray(nodes[key]).tobytes())
    path = cache_dir() / "fluids" / f"{name}-coefficients-{digest.hexdigest()[:16]}.npy"
    if path.exists():
        try:
            return np.load(path)
        except (OSError, ValueError):  # a truncated or foreign file: rebuild it
            pass
    coeff = table_coefficients(spec, nodes)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp.npy")
        np.save(tmp, coeff)
        os.replace(tmp, path)
    except OSError:  # read-only cache: compute them every time
        pass
    return coeff

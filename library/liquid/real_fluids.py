"""Real-fluid liquid models: CoolProp equations of state, tabulated once, evaluated by compiled kernels.

`TabulatedFluid` has the interface of `ConstantLiquid` (`properties(p, h)`, `h_from_T(p, T)`,
`T_min`, `T_max`) plus the boiling guard (`boiling`, `saturation_pressure`, `saturation_temperature`,
`describe`, `out_of_range`). The tables are built from CoolProp's Helmholtz equations of state and
transport correlations on first use, cached on disk (see `cache_dir`), and from then on every call is
one compiled loop over its points (table_kernels.py, numba): no CoolProp call and no Python loop per
point.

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
iteration; it runs on the table's own h(x, u), point by point, with bisection safeguard, to machine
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
from hitecc.library.compiled import kernel_vector
from hitecc.library.liquid import table_kernels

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
# Piecewise cubic and bicubic Hermite coefficients (built with numpy and scipy; evaluated by the
# compiled kernels of table_kernels.py)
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


def _x_cubic(x_edges, values, slopes) -> np.ndarray:
    """Power coefficients (cells, 4) in t of the cubic Hermite function of x alone through nodal
    `values` and `slopes` on the x cells (the seam temperature T_s(x))."""
    hx = np.diff(x_edges)
    g = np.stack([values[:-1], values[1:], slopes[:-1] * hx, slopes[1:] * hx], axis=1)
    return g @ _HERMITE.T


class _Cubic1D:
    """A cubic spline y(x) (scipy coefficients), evaluated by a compiled kernel, extended linearly outside."""

    def __init__(self, x, y):
        from scipy.interpolate import CubicSpline

        spline = CubicSpline(x, y)
        self.x, self.c = np.asarray(x, float), spline.c
        self.d0, self.d1 = float(spline(x[0], 1)), float(spline(x[-1], 1))
        self.packed = table_kernels.pack_cubic(self.x, self.c, self.d0, self.d1)

    def __call__(self, x):
        """(y, dy/dx) at x (any shape)."""
        x = np.asarray(x, dtype=float)
        flat = kernel_vector(x)
        y, dy = np.empty_like(flat), np.empty_like(flat)
        table_kernels.cubic(self.packed, flat, y, dy)
        return y.reshape(x.shape), dy.reshape(x.shape)

    def value(self, x):
        """y at x (the first of `__call__`'s results)."""
        return self(x)[0]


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


# the keys of `properties` and their rows in the kernel's output
_PROPERTY_ROWS = tuple(zip(("T", "rho", "drho_dp", "drho_dh", "cp", "mu", "k"),
                           range(table_kernels.OUT_T, table_kernels.OUT_K + 1), strict=True))


class TabulatedFluid:
    """A CoolProp fluid on (ln p, T) tables; same interface as `ConstantLiquid` plus the boiling guard.

    All methods take arrays (or scalars) of p [Pa], h [J/kg] or T [K] and work elementwise. The
    evaluation is compiled (table_kernels.py): each call is one loop over its points.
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
        x_edges, u_edges = np.concatenate([x_sub, x_sup[1:]]), np.concatenate([u_liq, u_vap[1:]])
        self._nl, self._nu = nul, coeff.shape[1]  # liquid-side cells are 0 .. nl-1
        # ln p is floored at 1e-3 p_min: a (non-physical) p <= 0 from a Newton iterate stays finite
        self._table = table_kernels.pack_table(x_edges, u_edges, coeff, _x_cubic(x_edges, *seam(x_edges)), nul,
                                               self.T_min, self.T_max, 1e-3 * self.p_min, self.p_critical)
        self._ln_p_vp = _Cubic1D(nodes["T_vp"], nodes["ln_p_vp"])
        # enthalpy bounds of the table over its whole pressure range (h(p, T_min) and h(p, T_max)
        # depend on p: for hydrogen at 300 K, h(10 MPa) exceeds h(0.1 MPa) by 47 kJ/kg)
        p_sweep = np.geomspace(self.p_min, self.p_max, 64)
        self.h_range = (float(self.h_from_T(p_sweep, self.T_min).min()),
                        float(self.h_from_T(p_sweep, self.T_max).max()))

    # ---- coordinates -----------------------------------------------------------------------
    def _x(self, p):
        """ln p of a 1-d float64 array, floored at 1e-3 p_min (the kernels' own x)."""
        x = np.empty(len(p))
        table_kernels.ln_pressure(self._table, p, x)
        return x

    @staticmethod
    def _flat(*arrays):
        """(shape, the arrays broadcast together as 1-d contiguous writeable float64 arrays): the one
        argument type of the compiled kernels."""
        first = arrays[0]
        if type(first) is np.ndarray and first.ndim == 1 and first.dtype == np.float64 and first.flags.carray:
            shape, flat = first.shape, [first]
            for a in arrays[1:]:  # the common cases (node arrays, and an array with a scalar T): no broadcasting
                if type(a) is np.ndarray and a.shape == shape and a.dtype == np.float64 and a.flags.carray:
                    flat.append(a)
                elif type(a) is float:
                    b = np.empty(shape)
                    b.fill(a)  # (np.full costs three times as much)
                    flat.append(b)
                else:
                    break
            else:
                return shape, flat
        arrays = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in arrays))
        return arrays[0].shape, [np.array(a, dtype=float).reshape(-1) for a in arrays]  # copies: C, writeable

    def _check(self, status):
        """Raise the DomainError of a kernel's status (a table bug: neither happens on a sound table)."""
        if status == table_kernels.NOT_MONOTONIC:  # pragma: no cover
            raise DomainError(f"{self.name}: enthalpy not monotonic in the table")
        if status == table_kernels.NOT_CONVERGED:  # pragma: no cover
            raise DomainError(f"{self.name}: T(p, h) iteration did not converge")

    @staticmethod
    def _state(out, cells):
        """`_solve`'s result from a kernel's output rows: (x cell, u cell j, local s, vapour side,
        two-phase band, h_l, h_v), the seam enthalpies h_l, h_v of saturated liquid and vapour."""
        return (cells[table_kernels.I_X], cells[table_kernels.J_U], out[table_kernels.OUT_S],
                cells[table_kernels.VAPOUR].astype(bool), cells[table_kernels.BAND].astype(bool),
                out[table_kernels.OUT_H_L], out[table_kernels.OUT_H_V])

    def _solve(self, x, h):
        """Table state at (x = ln p, h), 1-d float64 arrays: `_state`'s tuple.

        At each point's x, h is a piecewise cubic in u: the cell is found from the cell-edge values,
        then Newton runs on that cell's cubic (bracketed fallback; beyond the grid the extension is
        linear and solved in one step): table_kernels.solve. The last call's result is kept (also by
        `properties`): the state checks at an output time (`out_of_range`, `boiling`) ask about the
        states whose properties were just computed."""
        found = self._last_solve_at(x, h)
        if found is not None:
            return found
        out, cells = np.empty((table_kernels.N_SOLVE, len(x))), np.empty((table_kernels.N_CELLS, len(x)), np.int64)
        self._check(table_kernels.solve(self._table, x, h, out, cells))
        self._last_solve = ((x.tobytes(), h.tobytes()), out, cells)
        return self._state(out, cells)

    def _last_solve_at(self, x, h):
        """The kept `_solve` result if it was computed at these very (x, h) (compared bit for bit:
        cheaper than np.array_equal, and equal bits give equal results), else None."""
        last = self.__dict__.get("_last_solve")
        if last is not None and last[0] == (x.tobytes(), h.tobytes()):
            return self._state(last[1], last[2])
        return None

    # ---- the liquid-model interface ----------------------------------------------------------
    def h_from_T(self, p, T):
        """h(p, T) from the same table as `properties` (its exact inverse)."""
        shape, (p, T) = self._flat(p, T)
        h = np.empty(len(p))
        table_kernels.h_of_T(self._table, p, T, h)
        return h if len(shape) == 1 else h.reshape(shape)

    def properties(self, p: np.ndarray, h: np.ndarray) -> dict[str, np.ndarray]:
        """T, rho, drho_dp (at constant h), drho_dh (at constant p), cp, mu, k at (p, h).

        drho/dp|h = rho (q_x - q_u h_x / h_u) / p, drho/dh|p = rho q_u / h_u (q = ln rho) are the
        derivatives of the same interpolant (chain rule through the implicit T(p, h)); in the
        two-phase band the quantities are blended linearly in h (table_kernels.properties)."""
        shape, (p, h) = self._flat(p, h)
        n = len(p)
        out, cells = np.empty((table_kernels.N_PROPERTIES, n)), np.empty((table_kernels.N_CELLS, n), np.int64)
        self._check(table_kernels.properties(self._table, p, h, out, cells))
        self._last_solve = ((out[table_kernels.OUT_X].tobytes(), h.tobytes()), out, cells)
        values = {key: out[row] for key, row in _PROPERTY_ROWS}  # rows (views): no copies
        if len(shape) == 1:  # 1-d input (the common case): the arrays have its shape already
            return values
        return {key: value.reshape(shape) for key, value in values.items()}

    # ---- the boiling guard ---------------------------------------------------------------------
    limited = True  # nodes of this fluid have their accepted states checked (see _LiquidNode)

    def saturation_temperature(self, p):
        """T_sat(p) [K] below the critical pressure, NaN at and above it."""
        shape, (p,) = self._flat(np.asarray(p, dtype=float))
        T_s = np.empty(len(p))
        table_kernels.seam_temperature(self._table, p, T_s)
        return T_s.reshape(shape)

    def saturation_pressure(self, T):
        """Vapour pressure p_sat(T) [Pa] (tabulated); NaN above the critical temperature, where
        there is none (so a check `p < p_sat(T)` is False for supercritical fluid)."""
        shape, (T,) = self._flat(np.asarray(T, dtype=float))
        p = np.empty(len(T))
        table_kernels.vapour_pressure(self._ln_p_vp.packed, self.T_critical, T, p)
        return p if len(shape) == 1 else p.reshape(shape)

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
            seam = np.empty((2, len(x)))
            table_kernels.seam_enthalpies(self._table, x, seam)
            h_l, h_v = seam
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

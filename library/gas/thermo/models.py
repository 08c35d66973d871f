"""The named gas models a network selects with `gas_model:`; all expose the same functions.

    nasa-frozen   air + frozen complete-combustion products, NASA 7 polynomials (variable cp)
    perfect       constant cp and gamma everywhere (R = cp (gamma - 1) / gamma)
    two-gas       constant cp, gamma per engine section: "cold" (air) and "hot" (products)
    equilibrium   products in chemical equilibrium at (T, p) (see equilibrium.py)

A component asks for the model of its section once, `gas = model.section("hot")`, and then
calls the functions below on `gas`; every model but two-gas returns itself. All functions are
vectorised: arguments broadcast against each other like numpy ufuncs. SI units: T in K, p in Pa,
h in J/kg, s, cp, R in J/(kg K); far is kg fuel per kg air.

    h(T, far=0, p=None)            cp(T, far=0, p=None)       gamma(T, far=0, p=None)
    R(T, far=0, p=None)            s(T, p, far=0)
    T_from_h(h, far=0, p=None, T_guess=None)     T_from_s(s, p, far=0, T_guess=None)
    isentropic_T(T1, p1, p2, far=0)             isentropic_dh(T1, p1, p2, far=0)
    static_from_total(Tt, pt, mach, far=0) -> (T, p)    total_from_static(T, p, mach, far=0) -> (Tt, pt)
    mach_from_pressure(Tt, pt, p, far=0)        mass_flux(Tt, pt, mach, far=0)    (see flow.py)
    h_cp_R(T, far=0, p=None) -> (h, cp, R)      hcsg(T, far=0) -> (h, cp, s(T, 1 bar), gamma)
    static_T(Tt, mach, far=0)   h_drop(T, Tt, far=0) = h(Tt) - h(T)   (several properties in one call)

`p` in h, cp, gamma, R and T_from_h is ignored by the frozen models and required by equilibrium.

Enthalpy datum: nasa-frozen uses the NASA absolute scale (h includes the enthalpy of formation,
so h_products(T) (1 + far) = h_air(T_air) + far h_fuel(T_fuel) is the burner's energy balance).
perfect and two-gas use h = cp T (sensible only): a burner then adds far LHV explicitly.

Speed (`python -m hitecc.library.gas.thermo.bench`, 1e3 points, one core of a shared Xeon VM):
nasa-frozen h(T, far) 0.14-0.2 us/point, T_from_h 0.5-0.9 us/point; perfect h 0.015 us/point;
equilibrium h 40-70 us/point, T_from_h 200-330 us/point. On one point (what a network element pays:
numpy's per-call overhead; a shared AMD EPYC VM, far already seen) nasa-frozen h costs ~6 us, hcsg
~9 us, T_from_h ~30 us, T_from_s ~40 us, isentropic_T ~45 us, static_from_total ~110 us: one fused
kernel call per property set (NasaFrozen), Halley inversions of two steps (newton.solve_T_halley),
and one-point paths on float64 scalars where a call would otherwise be a string of one-element ufuncs.
Table and accuracy against Cantera: docs/gas-thermo.md.
"""

from __future__ import annotations

import numpy as np
from scipy.special import xlogy

from hitecc.errors import InputError, did_you_mean

from . import flow
from .mixture import FrozenMixture, resolve_fuel
from .newton import as_scalar, solve_T_halley
from .species import R_UNIVERSAL, cp_poly, get_species, h_poly, reference_pressure, s_poly

SECTIONS = ("cold", "hot")
T_REF = 298.15  # K, entropy datum of the constant-property models
P_REF = 1.0e5  # Pa


def _f(x):
    return np.asarray(x, dtype=float)


def _out(x):
    """numpy scalar for 0-d results, the array otherwise."""
    return x[()] if isinstance(x, np.ndarray) and x.ndim == 0 else x


def _rows(q):
    """The k rows of kernel values q (..., k): float64 scalars when q is one point's (1-D), whose
    arithmetic costs a fraction of a ufunc call on a one-element array."""
    return tuple(q) if q.ndim == 1 else [q[..., i] for i in range(q.shape[-1])]


def _shaped(x, shape):
    """A one-point result (a float64 scalar) in the shape of the caller's arrays."""
    return np.array(x).reshape(shape) if shape else x


def check_section(name: str) -> str:
    if name not in SECTIONS:
        raise InputError(f"unknown gas-path section {name!r}", allowed=", ".join(SECTIONS),
                         suggestions=did_you_mean(name, SECTIONS))
    return name


class GasModel:
    """Interface and the model-independent relations (isentropic change, Mach relations)."""

    name = "?"
    needs_pressure = False  # True for equilibrium: h, cp, R depend on p

    def section(self, name: str) -> GasModel:
        """The model a component of section `name` ("cold" or "hot") should use."""
        check_section(name)
        return self

    # --- to be provided by the models
    def h(self, T, far=0.0, p=None):
        raise NotImplementedError

    def cp(self, T, far=0.0, p=None):
        raise NotImplementedError

    def R(self, T, far=0.0, p=None):
        raise NotImplementedError

    def s(self, T, p, far=0.0):
        raise NotImplementedError

    def T_from_h(self, h, far=0.0, p=None, T_guess=None):
        raise NotImplementedError

    def T_from_s(self, s, p, far=0.0, T_guess=None):
        raise NotImplementedError

    # --- derived
    def gamma(self, T, far=0.0, p=None):
        cp = self.cp(T, far, p)
        return cp / (cp - self.R(T, far, p))

    def h_cp_R(self, T, far=0.0, p=None):
        """(h, cp, R) at once (one kernel call in nasa-frozen)."""
        return self.h(T, far, p), self.cp(T, far, p), self.R(T, far, p)

    def hcsg(self, T, far=0.0):
        """(h, cp, s(T, P_REF), gamma) at once, P_REF = 1 bar: the static states of a frozen isentrope
        (library/engine/area_mach.py); one kernel call in nasa-frozen."""
        return self.h(T, far), self.cp(T, far), self.s(T, P_REF, far), self.gamma(T, far)

    def h_drop(self, T, Tt, far=0.0):
        """h(Tt) - h(T) for a frozen gas (the kinetic energy V^2/2 of a static state T of totals Tt)."""
        return self.h(Tt, far) - self.h(T, far)

    def static_T(self, Tt, mach, far=0.0, totals=None):
        """Static T at Mach number `mach` from total Tt (frozen models: independent of the pressure).
        totals: (h(Tt), cp(Tt)) when the caller has them (nasa-frozen saves a kernel call)."""
        return self.static_from_total(Tt, P_REF, mach, far)[0]

    def isentropic_T(self, T1, p1, p2, far=0.0):
        """T2 at p2 with s(T2, p2) = s(T1, p1)."""
        T1, p1, p2 = np.broadcast_arrays(_f(T1), _f(p1), _f(p2))  # far stays as given: a scalar far is cached
        cp1, R1 = self.cp(T1, far, p1), self.R(T1, far, p1)
        guess = T1 * (p2 / p1) ** (R1 / cp1)  # perfect gas at the inlet cp
        return self.T_from_s(self.s(T1, p1, far), p2, far, T_guess=guess)

    def isentropic_dh(self, T1, p1, p2, far=0.0):
        """h(T2) - h(T1) of the isentropic change from (T1, p1) to p2 (J/kg; > 0 for compression)."""
        T2 = self.isentropic_T(T1, p1, p2, far)
        return self.h(T2, far, p2) - self.h(T1, far, p1)

    def static_from_total(self, Tt, pt, mach, far=0.0):
        return flow.static_from_total(self, Tt, pt, mach, far)

    def total_from_static(self, T, p, mach, far=0.0):
        return flow.total_from_static(self, T, p, mach, far)

    def mach_from_pressure(self, Tt, pt, p, far=0.0):
        return flow.mach_from_pressure(self, Tt, pt, p, far)

    def mass_flux(self, Tt, pt, mach, far=0.0):
        return flow.mass_flux(self, Tt, pt, mach, far)

    def __repr__(self):
        return f"<gas model {self.name}>"


class PerfectGas(GasModel):
    """Constant cp and gamma: h = cp T, s = cp ln(T/T_ref) - R ln(p/p_ref); far is ignored."""

    name = "perfect"

    def __init__(self, cp: float = 1004.5, gamma: float = 1.4):
        if not (cp > 0 and gamma > 1):
            raise InputError(f"perfect gas needs cp > 0 and gamma > 1 (got cp={cp}, gamma={gamma})")
        self.cp_value = float(cp)
        self.gamma_value = float(gamma)
        self.R_value = self.cp_value * (self.gamma_value - 1.0) / self.gamma_value

    def _shape(self, *args):
        return np.broadcast_shapes(*(np.shape(a) for a in args if a is not None))

    def h(self, T, far=0.0, p=None):
        return _out(self.cp_value * np.broadcast_to(_f(T), self._shape(T, far)))

    def cp(self, T, far=0.0, p=None):
        return _out(np.full(self._shape(T, far), self.cp_value))

    def R(self, T, far=0.0, p=None):
        return _out(np.full(self._shape(T, far), self.R_value))

    def gamma(self, T, far=0.0, p=None):
        return _out(np.full(self._shape(T, far), self.gamma_value))

    def s(self, T, p, far=0.0):
        s = self.cp_value * np.log(_f(T) / T_REF) - self.R_value * np.log(_f(p) / P_REF)
        return _out(np.broadcast_to(s, self._shape(T, p, far)))

    def T_from_h(self, h, far=0.0, p=None, T_guess=None):
        return _out(np.broadcast_to(_f(h) / self.cp_value, self._shape(h, far)))

    def T_from_s(self, s, p, far=0.0, T_guess=None):
        T = T_REF * np.exp((_f(s) + self.R_value * np.log(_f(p) / P_REF)) / self.cp_value)
        return _out(np.broadcast_to(T, self._shape(s, p, far)))

    def __repr__(self):
        return f"<gas model {self.name} cp={self.cp_value:g} gamma={self.gamma_value:g}>"


class TwoGas(GasModel):
    """Two perfect gases: one for the cold section (air), one for the hot section (products).

    The functions are only available on a section: `model.section("cold").h(T)`. Calling them on
    the two-gas model itself raises, so no component can silently use the wrong gas.
    Defaults are the usual textbook values (Saravanamuttoo et al., Gas Turbine Theory, sec. 2.1):
    cold cp 1005 J/(kg K), gamma 1.40; hot cp 1148 J/(kg K), gamma 4/3.
    """

    name = "two-gas"

    def __init__(self, cp_cold: float = 1005.0, gamma_cold: float = 1.4, cp_hot: float = 1148.0,
                 gamma_hot: float = 4.0 / 3.0):
        self.sections = {"cold": PerfectGas(cp_cold, gamma_cold), "hot": PerfectGas(cp_hot, gamma_hot)}
        for key, gas in self.sections.items():
            gas.name = f"two-gas/{key}"

    def section(self, name: str) -> GasModel:
        return self.sections[check_section(name)]

    def _no_section(self, *args, **kwargs):
        raise TypeError("the two-gas model has one gas per section: call model.section('cold') or "
                        "model.section('hot') and use the gas it returns")

    h = cp = R = gamma = s = T_from_h = T_from_s = _no_section
    isentropic_T = isentropic_dh = _no_section
    static_from_total = total_from_static = mach_from_pressure = mass_flux = _no_section


def _select(coeffs, index):
    """Row `index` of coeffs (..., n_ranges, 7) per point, broadcast against index's shape."""
    if coeffs.ndim == 2:  # one far for all points: plain fancy indexing is the fast path
        return coeffs[index]
    shape = np.broadcast_shapes(coeffs.shape[:-2], np.shape(index))
    if coeffs.shape[:-2] == shape == np.shape(index):  # one row set per point: index rows directly
        flat = coeffs.reshape((-1,) + coeffs.shape[-2:])
        return flat[np.arange(flat.shape[0]), np.reshape(index, -1)].reshape(shape + coeffs.shape[-1:])
    coeffs = np.broadcast_to(coeffs, shape + coeffs.shape[-2:])
    index = np.broadcast_to(index, shape)
    return np.take_along_axis(coeffs, index[..., None, None], axis=-2)[..., 0, :]


class _FarState:
    """What a NasaFrozen property call needs at one far (a scalar, or an array of shape S).

    w: the weights (1, b, u)/(1 + far) of the three building blocks air, burnt fuel and unburnt fuel
    (b = min(far, far_st), u = max(far - far_st, 0); mixture.py), shape S + (3,): every mass-specific
    mixture property linear in the composition is w . (block values), R among them (shape S). The
    mixing entropy s_mix, s_ref = s_mix - R ln(P_REF/p0) and the kernel at 1000 K (the inversions'
    default guesses) are computed when first asked for.
    """

    __slots__ = ("w", "w_products", "R", "model", "_s_mix", "_s_ref", "at_1000", "_point")

    def __init__(self, w, R, model):
        if isinstance(R, np.ndarray):
            R.flags.writeable = False  # R() and h_cp_R() return it: shared between callers
        self.w, self.R, self.model = w, R, model
        self.w_products = w.take(PRODUCT_BLOCKS, axis=-1)  # w_b of each of the 18 products
        self._s_mix = self._s_ref = self.at_1000 = self._point = None

    @property
    def point(self):
        """This state of one far as a scalar far's (w of shape (3,), R a float64 scalar): a one-point
        Halley inversion runs on the kernel's rows as float64 scalars (_rows), with the same numbers."""
        if self._point is None:
            self._point = self if self.w.ndim == 1 else _FarState(self.w.reshape(3), as_scalar(self.R), self.model)
        return self._point

    @property
    def s_mix(self):
        """-R sum x ln x = -R_u sum m_i ln(m_i / sum m), m = w . (moles per kg of the blocks)."""
        if self._s_mix is None:
            m = np.maximum(self.w @ self.model._block_moles, 0.0)  # O2 at stoichiometric: round-off below 0
            # np.add.reduce: what ndarray.sum calls, without its Python wrapper
            self._s_mix = -R_UNIVERSAL * np.add.reduce(xlogy(m, m / np.add.reduce(m, axis=-1)[..., None]), axis=-1)
        return self._s_mix

    @property
    def s_ref(self):
        """The entropy's constant part at P_REF: s(T, P_REF) = s0(T) + s_ref."""
        if self._s_ref is None:
            self._s_ref = self.s_mix - self.R * self.model._ln_p_ref
        return self._s_ref


# Rows of the fused kernel NasaFrozen._eval, each a polynomial in T of degree <= 5 per range
# (a1..a7 the mass-specific NASA coefficients of one building block):
#   h = a6 + a1 T + a2 T^2/2 + a3 T^3/3 + a4 T^4/4 + a5 T^5/5
#   cp = a1 + a2 T + a3 T^2 + a4 T^3 + a5 T^4
#   dcp/dT = a2 + 2 a3 T + 3 a4 T^2 + 4 a5 T^3,  d2cp/dT2 = 2 a3 + 6 a4 T + 12 a5 T^2
#   s0 - a1 ln T = a7 + a2 T + a3 T^2/2 + a4 T^3/3 + a5 T^4/4,  and the constant a1 (s0 = row 4 + row 5 ln T)
# The order makes every caller's set of rows one slice (start, stop).
KERNEL_ROWS = ("h", "cp", "dcp", "d2cp", "s", "a1")
ROWS_H, ROWS_CP, ROWS_S = (0, 1), (1, 2), (4, 6)
ROWS_H_CP = (0, 2)
ROWS_H_D = (0, 3)  # h, cp, dcp: T(h) by Halley
ROWS_STATIC = (0, 4)  # h, cp, dcp, d2cp: the static temperature at a Mach number by Halley
ROWS_CP_S = (1, 6)  # cp, dcp, d2cp, s, a1: T(s) by Halley, the isentropic guess
ROWS_ALL = (0, 6)
ROW_SLICES = (ROWS_H, ROWS_CP, ROWS_S, ROWS_H_CP, ROWS_H_D, ROWS_STATIC, ROWS_CP_S, ROWS_ALL)
POWERS = np.arange(6.0)
# the 18 (power, block) products P_p w_b in the kernel's order (power-major): the power and block of each
PRODUCT_POWERS = np.repeat(POWERS, 3)
PRODUCT_BLOCKS = np.tile(np.arange(3), 6)
STATE_MEMO_ENTRIES = 64
STATE_MEMO_SIZE = 256  # far arrays up to this size keep their state between calls (by their bytes)
SMALL = 8  # arrays up to this size take the kernel path with fewer numpy calls (see _products)


def _products(of_powers, size, state):
    """The kernel's 18 (power, block) products P_k w_b, shape (..., 18), power-major, from P = of_powers(k)
    for a vector k of powers (shape (..., len(k))). On a few points (size) k runs over the 18 products'
    powers: one elementwise product, no broadcast outer product and reshape (numpy's per-call cost is
    the cost there); on many, over the 6 powers, each computed once per point."""
    if size <= SMALL:
        return of_powers(PRODUCT_POWERS) * state.w_products
    X = of_powers(POWERS)[..., :, None] * state.w[..., None, :]
    return X.reshape(X.shape[:-2] + (18,))


def kernel_table(a: np.ndarray) -> np.ndarray:
    """Power coefficients of the kernel rows from NASA coefficients a (..., n_ranges, 7):
    shape (..., 6 rows, n_ranges, 6 powers of T)."""
    z = np.zeros(a.shape[:-1])
    a1, a2, a3, a4, a5, a6, a7 = (a[..., k] for k in range(7))
    rows = [
        [a6, a1, a2 / 2, a3 / 3, a4 / 4, a5 / 5],  # h
        [a1, a2, a3, a4, a5, z],  # cp
        [a2, 2.0 * a3, 3.0 * a4, 4.0 * a5, z, z],  # dcp/dT
        [2.0 * a3, 6.0 * a4, 12.0 * a5, z, z, z],  # d2cp/dT2
        [a7, a2, a3 / 2, a4 / 3, a5 / 4, z],  # s0 - a1 ln T
        [a1, z, z, z, z, z],  # a1
    ]
    return np.stack([np.stack(r, axis=-1) for r in rows], axis=-3)


class NasaFrozen(GasModel):
    """Air and frozen complete-combustion products of `fuel` ("jet-a" or "h2"), NASA 7 polynomials.

    h(T, far) = sum_i Y_i(far) h_i(T)        (mixture.py: one mixed polynomial)
    s(T, p, far) = sum_i Y_i s0_i(T) - R ln(p/p0) - R sum_i x_i ln x_i,    p0 = 1 bar

    Every property comes from one fused kernel (`_eval`): with the powers P = (1, T, .., T^5) and the
    building-block weights w(far) (_FarState), all rows (h, cp, dcp/dT, d2cp/dT2, s0) of all
    temperature ranges are one matmul, (P outer w) @ M, and one np.where per range break picks each
    point's range: a handful of numpy calls whatever is asked, which is what small arrays (a network's
    nodes and elements) cost. The inversions use Halley's method (newton.solve_T_halley) with the
    exact second derivative: two kernel calls from the guesses below; a single point iterates on
    float64 scalars (_FarState.point, _rows), bit for bit the numbers of the array path. Same numbers
    as species.h_poly, cp_poly, s_poly on the mixed coefficients (mixture.coeffs) to round-off (1e-15
    relative).
    """

    name = "nasa-frozen"

    def __init__(self, fuel: str = "jet-a"):
        self.mixture = mix = FrozenMixture(fuel)
        self.fuel = self.mixture.fuel
        self.far_stoich = self.mixture.far_stoich
        self.p0 = reference_pressure()
        self._ln_p_ref = np.log(P_REF / self.p0)  # ln(P_REF/p0) of the entropy at P_REF
        # Newton starting guesses: h and cp of air at 1000 K, then one guess per target
        self._guess_T = 1000.0
        breaks = mix.breaks[1:-1]
        self._T_break = float(breaks[0]) if breaks.size == 1 else None  # two ranges: np.where picks
        # kernel matrices: row (power p, block b) -> column (kernel row r, range j), per slice of rows
        table = kernel_table(np.stack([mix._a_air, mix._a_burn, mix._a_fuel]))  # (3, rows, ranges, powers)
        full = np.transpose(table, (3, 0, 1, 2))  # (powers, blocks, rows, ranges)
        self._matrices = {rows: np.ascontiguousarray(full[:, :, rows[0]:rows[1], :].reshape(18, -1))
                          for rows in ROW_SLICES}
        # moles per kg of the blocks, for R and the mixing entropy
        self._block_moles = np.stack([mix.y_air, mix.dy_burn, mix.dy_fuel]) * mix._inv_m  # (3, n_species)
        self._block_R = R_UNIVERSAL * self._block_moles.sum(axis=-1)
        self._states: dict = {}

    # --- the fused kernel
    def _state(self, far) -> _FarState:
        """The _FarState of far (cached per scalar far, and per small far array by its bytes)."""
        if type(far) is float:
            key = far
        else:
            far = np.asarray(far, dtype=float)
            if far.ndim == 0:
                key = float(far)
            else:
                key = (far.tobytes(), far.shape) if far.size <= STATE_MEMO_SIZE else None
        state = self._states.get(key) if key is not None else None
        if state is None:
            state = self._new_state(np.asarray(far, dtype=float))
            if key is not None:
                if len(self._states) >= STATE_MEMO_ENTRIES:
                    self._states.clear()
                self._states[key] = state
        return state

    def _new_state(self, f) -> _FarState:
        """w = (1, b, u)/(1 + far) and R = R_u w . (moles per kg of the blocks, summed)."""
        w = np.empty(f.shape + (3,))
        w[..., 0] = 1.0
        np.minimum(f, self.far_stoich, out=w[..., 1])
        np.maximum(f - self.far_stoich, 0.0, out=w[..., 2])
        w /= (1.0 + f)[..., None]
        return _FarState(w, w @ self._block_R, self)

    def _eval(self, T: np.ndarray, state: _FarState, rows: tuple[int, int]) -> np.ndarray:
        """Kernel rows `rows` at T: shape broadcast(T, far) + (rows,), each row on the range of its T.

        q = (P outer w) @ M with P = T^(0..5) (_products): every row on every range in one matmul;
        then one np.where (two ranges; a slice for a single T) picks the range of each point, no gather.
        """
        q = _products(lambda k: np.power(T[..., None], k), T.size, state) @ self._matrices[rows]
        return self._on_range(q, T, rows[1] - rows[0])

    def _on_range(self, q, T, k):
        """The k rows on the range of each T from q, whose columns are (row, range), range fastest."""
        if self._T_break is not None:
            if T.size == 1:  # one T (the network's usual call): slice its range, no comparison or np.where
                return q[..., 1::2] if T.item() >= self._T_break else q[..., 0::2]
            return np.where((T >= self._T_break)[..., None], q[..., 1::2], q[..., 0::2])
        q = q.reshape(q.shape[:-1] + (k, q.shape[-1] // k))
        index = np.broadcast_to(self.mixture.range_index(T), q.shape[:-2])
        return np.take_along_axis(q, np.broadcast_to(index[..., None, None], q.shape[:-1] + (1,)), axis=-1)[..., 0]

    def _at_1000(self, state):
        """(h, cp, s0) at the guesses' linearisation point, 1000 K."""
        if state.at_1000 is None:
            q = self._eval(np.asarray(self._guess_T), state, ROWS_ALL)
            state.at_1000 = (q[..., 0], q[..., 1], self._s0(self._guess_T, q, 4))
        return state.at_1000

    def _s0(self, T, q, i):
        """s0(T) from kernel rows q whose s row is at position i (the a1 row follows it)."""
        return q[..., i] + q[..., i + 1] * np.log(T)

    def h(self, T, far=0.0, p=None):
        return _out(self._eval(_f(T), self._state(far), ROWS_H)[..., 0])

    def cp(self, T, far=0.0, p=None):
        return _out(self._eval(_f(T), self._state(far), ROWS_CP)[..., 0])

    def gamma(self, T, far=0.0, p=None):
        state = self._state(far)
        cp = self._eval(_f(T), state, ROWS_CP)[..., 0]
        return _out(cp / (cp - state.R))

    def R(self, T, far=0.0, p=None):
        return _out(self._R_like(self._state(far).R, np.shape(T)))

    @staticmethod
    def _R_like(R, shape):
        """R broadcast to shape (R itself, read-only, when it has that shape already: broadcast_to is slow)."""
        if shape == np.shape(R):
            return R
        return np.broadcast_to(R, np.broadcast_shapes(shape, np.shape(R)))

    def s(self, T, p, far=0.0):
        T = _f(T)
        state = self._state(far)
        s0 = self._s0(T, self._eval(T, state, ROWS_S), 0)
        return _out(s0 - state.R * np.log(_f(p) / self.p0) + state.s_mix)

    def h_cp_R(self, T, far=0.0, p=None):
        state = self._state(far)
        q = self._eval(_f(T), state, ROWS_H_CP)
        return _out(q[..., 0]), _out(q[..., 1]), _out(self._R_like(state.R, q.shape[:-1]))

    def hcsg(self, T, far=0.0):
        T = _f(T)
        state = self._state(far)
        q = self._eval(T, state, ROWS_ALL)
        cp = q[..., 1]
        return q[..., 0], cp, self._s0(T, q, 4) + state.s_ref, cp / (cp - state.R)

    def h_drop(self, T, Tt, far=0.0):
        """h(Tt) - h(T) without the cancellation of the difference near Tt (a low Mach number):

            h(Tt) - h(T) = sum_k c_k (Tt^k - T^k),   Tt^k - T^k = T^k expm1(k ln(Tt/T))

        with ln(Tt/T) = log1p((Tt - T)/T): each term to a few ulps of itself. Where T and Tt fall in
        different ranges of the fits, the plain difference h(Tt) - h(T).
        """
        T, Tt = _f(T), _f(Tt)
        state = self._state(far)
        if self._T_break is None:
            return self.h(Tt, far) - self.h(T, far)
        ln_ratio = np.log1p((Tt - T) / T)[..., None]
        D = _products(lambda k: np.power(T[..., None], k) * np.expm1(ln_ratio * k), ln_ratio.size, state)
        q = D @ self._matrices[ROWS_H]
        if T.size == 1 and Tt.size == 1:  # one pair (the network's usual call): no ufunc for the range test
            hot = T.item() >= self._T_break
            if hot == (Tt.item() >= self._T_break):
                return _out(q[..., int(hot)])
            return _out(self.h(Tt, far) - self.h(T, far))
        hot = T >= self._T_break
        dh = np.where(hot, q[..., 1], q[..., 0])
        crossed = hot != (Tt >= self._T_break)
        if crossed.any():
            dh = np.where(crossed, self.h(Tt, far) - self.h(T, far), dh)
        return _out(dh)

    def _initial_T(self, target_h, coeffs):
        # linear in h about 1000 K: within ~15 % from 200 to 3500 K, enough for Newton
        a = _select(coeffs, self.mixture.range_index(self._guess_T))
        return self._guess_T + (target_h - h_poly(a, self._guess_T)) / cp_poly(a, self._guess_T)

    def _initial_T_s(self, s0, coeffs):
        a = _select(coeffs, self.mixture.range_index(self._guess_T))
        return self._guess_T * np.exp((s0 - s_poly(a, self._guess_T)) / cp_poly(a, self._guess_T))

    def _solve_h(self, h, state, T0):
        shape = np.shape(T0)
        if T0.size == 1:  # one point: scalars through the iteration (_FarState.point)
            h, state, T0 = as_scalar(h), state.point, T0.reshape(())

        def residual(T):
            h_T, cp, dcp = _rows(self._eval(T, state, ROWS_H_D))
            return h_T - h, cp, dcp

        return _shaped(solve_T_halley(residual, T0, what="T(h)", T_break=self._T_break), shape)

    def _solve_s0(self, s0, state, T0):
        """T with s0(T) = s0 (the standard-state entropy of the mixture polynomial), Halley in ln T:
        d s0/d ln T = cp, d2 s0/d (ln T)^2 = T dcp/dT."""
        shape = np.shape(T0)
        if T0.size == 1:  # one point: scalars through the iteration (_FarState.point)
            s0, state, T0 = as_scalar(s0), state.point, T0.reshape(())

        def residual(T):
            cp, dcp, _, s_poly, a1 = _rows(self._eval(T, state, ROWS_CP_S))
            return s_poly + a1 * np.log(T) - s0, cp, T * dcp

        return _shaped(solve_T_halley(residual, T0, log_space=True, what="T(s, p)", T_break=self._T_break), shape)

    def T_from_h(self, h, far=0.0, p=None, T_guess=None):
        state = self._state(far)
        h = _f(h)
        if np.ndim(state.R) and np.shape(state.R) != h.shape:
            h = np.broadcast_to(h, np.broadcast_shapes(h.shape, np.shape(state.R)))
        if T_guess is None:  # linear in h about 1000 K: within ~15 % from 200 to 3500 K
            h_1000, cp_1000, _ = self._at_1000(state)
            T0 = self._guess_T + (h - h_1000) / cp_1000
        else:
            T0 = np.broadcast_to(_f(T_guess), h.shape)
        return self._solve_h(h, state, T0)

    def T_from_s(self, s, p, far=0.0, T_guess=None):
        state = self._state(far)
        # s0_mix(T) target: move the pressure and mixing terms to the right-hand side
        s0 = _f(s) + state.R * np.log(_f(p) / self.p0) - state.s_mix
        if np.ndim(state.R) and np.shape(state.R) != s0.shape:
            s0 = np.broadcast_to(s0, np.broadcast_shapes(s0.shape, np.shape(state.R)))
        if T_guess is None:
            _, cp_1000, s0_1000 = self._at_1000(state)
            T0 = self._guess_T * np.exp((s0 - s0_1000) / cp_1000)
        else:
            T0 = np.broadcast_to(_f(T_guess), s0.shape)
        return self._solve_s0(s0, state, T0)

    def isentropic_T(self, T1, p1, p2, far=0.0):
        """T2 at p2 with s(T2, p2) = s(T1, p1): s0(T2) = s0(T1) + R ln(p2/p1) (frozen R and mixing term).

        Guess: the perfect gas at the inlet cp, T1 (p2/p1)^(R/cp(T1)); one kernel call at T1 gives
        both s0(T1) and cp(T1).
        """
        T1 = _f(T1)
        state = self._state(far)
        q = self._eval(T1, state, ROWS_CP_S)
        R_ln = state.R * np.log(_f(p2) / _f(p1))
        T0 = T1 * np.exp(R_ln / q[..., 0])
        return self._solve_s0(self._s0(T1, q, 3) + R_ln, state, T0)

    def static_T(self, Tt, mach, far=0.0, totals=None):
        """Static T at Mach number `mach` from total Tt: h(T) + M^2 gamma(T) R T / 2 = h(Tt), by Halley.

        With D = cp - R, gamma = cp/D, gamma' = -R cp'/D^2, gamma'' = -R (cp'' D - 2 cp'^2)/D^3, the
        residual r = h(T) + k gamma T - h(Tt) (k = M^2 R/2) has r' = cp + k (gamma + T gamma') and
        r'' = cp' + k (2 gamma' + T gamma''). Guess Tt/(1 + (gamma(Tt) - 1) M^2/2). totals: (h(Tt),
        cp(Tt)) if the caller has them.
        """
        Tt, mach = _f(Tt), _f(mach)
        state = self._state(far)
        R = state.R
        if totals is None:
            q = self._eval(Tt, state, ROWS_H_CP)
            totals = q[..., 0], q[..., 1]
        ht, cp_t = totals
        half_m2 = 0.5 * mach * mach
        k = half_m2 * R
        T0 = Tt / (1.0 + R / (cp_t - R) * half_m2)
        shape = T0.shape
        if T0.size == 1:  # one point: scalars through the iteration (_FarState.point)
            state, k, ht, T0 = state.point, as_scalar(k), as_scalar(ht), T0.reshape(())
            R = state.R

        def residual(T):
            h, cp, dcp, d2cp = _rows(self._eval(T, state, ROWS_STATIC))
            D = cp - R
            g = cp / D
            dg = -R * dcp / (D * D)
            d2g = -R * (d2cp * D - 2.0 * dcp * dcp) / (D * D * D)
            return h + k * g * T - ht, cp + k * (g + T * dg), dcp + k * (2.0 * dg + T * d2g)

        return _shaped(solve_T_halley(residual, T0, what="static T from total", T_break=self._T_break), shape)

    def static_from_total(self, Tt, pt, mach, far=0.0):
        """(T, p) static from totals: T by static_T, p = pt exp((s0(T) - s0(Tt))/R)."""
        Tt, pt, mach = _f(Tt), _f(pt), _f(mach)
        if not (Tt.shape == pt.shape == mach.shape):
            Tt, pt, mach = np.broadcast_arrays(Tt, pt, mach)
        T = _f(self.static_T(Tt, mach, far))
        state = self._state(far)
        both = np.stack([T, np.broadcast_to(Tt, T.shape)])
        s0 = self._s0(both, self._eval(both, state, ROWS_S), 0)
        return _out(T), _out(pt * np.exp((s0[0] - s0[1]) / state.R))

    # --- fuel properties for the burner energy balance
    def fuel_h(self, T, liquid: bool = False):
        """Enthalpy of the fuel, J/kg (NASA absolute scale): gas phase, or liquid when the data has it."""
        name = self.fuel.liquid if liquid else self.fuel.species
        if name is None:
            raise InputError(f"no liquid-phase data for fuel {self.fuel.key!r}")
        sp = get_species(name)
        return _out(sp.h_RT(T) * sp.R * _f(T))

    def lower_heating_value(self, T=298.15, liquid: bool = False):
        """LHV at T (J/kg fuel): h of the reactants minus h of the products, water as vapour, per kg fuel.

        Evaluated at the stoichiometric FAR (lean gives the same: the excess air is inert).
        """
        f = self.far_stoich
        reactants = self.h(T, 0.0) + f * self.fuel_h(T, liquid)
        return _out((reactants - (1.0 + f) * self.h(T, f)) / f)

    def __repr__(self):
        return f"<gas model {self.name} fuel={self.fuel.key}>"


def _make_equilibrium(**options):
    from .equilibrium import Equilibrium

    return Equilibrium(**options)


GAS_MODELS = {
    "nasa-frozen": NasaFrozen,
    "perfect": PerfectGas,
    "two-gas": TwoGas,
    "equilibrium": _make_equilibrium,
}

# The options each model takes in a network's `gas_model:` section: option -> SI unit (None: a name)
GAS_MODEL_OPTIONS = {
    "nasa-frozen": {"fuel": None},
    "perfect": {"cp": "J/(kg*K)", "gamma": "1"},
    "two-gas": {"cp_cold": "J/(kg*K)", "gamma_cold": "1", "cp_hot": "J/(kg*K)", "gamma_hot": "1"},
    "equilibrium": {"fuel": None},
}


def get_gas_model(name: str, **options) -> GasModel:
    """The gas model called `name` with its options (e.g. fuel="h2", cp=1004.5, gamma=1.4)."""
    if name not in GAS_MODELS:
        raise InputError(f"unknown gas model {name!r}", allowed=", ".join(GAS_MODELS),
                         suggestions=did_you_mean(name, GAS_MODELS))
    try:
        return GAS_MODELS[name](**options)
    except TypeError as exc:  # an option the model does not take
        raise InputError(f"gas model {name!r}: {exc}") from None


__all__ = ["GAS_MODELS", "GAS_MODEL_OPTIONS", "SECTIONS", "GasModel", "NasaFrozen", "PerfectGas", "TwoGas",
           "get_gas_model", "resolve_fuel"]

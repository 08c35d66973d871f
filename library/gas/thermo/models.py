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

Speed (`python -m hitecc.library.gas.thermo.bench`, 1e3 points, one core of a shared 2-core VM):
nasa-frozen h(T, far) 0.1 us/point, T_from_h 0.37 us/point, isentropic_T 0.4 us/point; perfect h
0.015 us/point; equilibrium h 40-70 us/point, T_from_h 200-330 us/point. On one point (what a network
element pays) nasa-frozen h costs ~2.4 us, hcsg ~3.9 us, T_from_h ~2.8 us, isentropic_T ~3.2 us,
static_from_total ~4 us (1-element arrays; ~2 us on floats): one compiled call per property set,
the Halley inversion inside it (kernels.py), where numpy's per-call overhead made these 6-110 us.
Table and accuracy against Cantera: docs/gas-thermo.md.
"""

from __future__ import annotations

import numpy as np

from hitecc.errors import InputError, did_you_mean

from . import flow, kernels
from .mixture import FrozenMixture, resolve_fuel
from .newton import solve_T
from .species import R_UNIVERSAL, cp_poly, get_species, h_poly, reference_pressure, s_poly

SECTIONS = ("cold", "hot")
T_REF = 298.15  # K, entropy datum of the constant-property models
P_REF = 1.0e5  # Pa


def _f(x):
    return np.asarray(x, dtype=float)


def _out(x):
    """numpy scalar for 0-d results, the array otherwise."""
    return x[()] if isinstance(x, np.ndarray) and x.ndim == 0 else x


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
        # the compiled kernels' packed data of this gas (kernels.pack), for compiled consumers (the
        # nozzle's isentrope: library/engine/isentrope_kernels.py): one range of NASA coefficients
        # a1 = cp, a7 = -cp ln T_REF (h = cp T, s0 = cp ln(T/T_REF)), the same for the three building
        # blocks (far changes nothing), one species (no mixing entropy), p0 = P_REF
        a = np.array([self.cp_value, 0.0, 0.0, 0.0, 0.0, 0.0, -self.cp_value * np.log(T_REF)])
        self.kernel_data = kernels.pack(np.tile(a, (3, 1, 1)), np.zeros(0), np.full((3, 1), self.R_value / R_UNIVERSAL),
                                        1.0, np.full(3, self.R_value), P_REF, R_UNIVERSAL)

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


_PAD = (0.0,) * 5  # the unused float arguments of kernels.point
_INVERSIONS = {  # kind -> (the residual kernels.halley solved, index of the far argument, what it solves)
    kernels.K_T_OF_H: (kernels.RES_H, 1, "T(h)"),
    kernels.K_T_OF_H_GUESS: (kernels.RES_H, 1, "T(h)"),
    kernels.K_T_OF_S: (kernels.RES_S0, 2, "T(s, p)"),
    kernels.K_T_OF_S_GUESS: (kernels.RES_S0, 2, "T(s, p)"),
    kernels.K_ISENTROPIC: (kernels.RES_S0, 3, "T(s, p)"),
    kernels.K_STATIC: (kernels.RES_STATIC, 2, "static T from total"),
    kernels.K_STATIC_TOTALS: (kernels.RES_STATIC, 2, "static T from total"),
    kernels.K_STATIC_P: (kernels.RES_STATIC, 3, "static T from total"),
}


def _common_shape(args):
    """The broadcast shape of args (np.broadcast_shapes only when they differ other than by 0-d ones:
    it costs more than a whole kernel call)."""
    shape = ()
    for a in args:
        if type(a) is float:
            continue
        s = a.shape if type(a) is np.ndarray else np.shape(a)
        if s != shape and s != ():
            if shape != ():
                return np.broadcast_shapes(*(np.shape(b) for b in args))
            shape = s
    return shape


class NasaFrozen(GasModel):
    """Air and frozen complete-combustion products of `fuel` ("jet-a" or "h2"), NASA 7 polynomials.

    h(T, far) = sum_i Y_i(far) h_i(T)        (mixture.py: one mixed polynomial)
    s(T, p, far) = sum_i Y_i s0_i(T) - R ln(p/p0) - R sum_i x_i ln x_i,    p0 = 1 bar

    Every method is one compiled call (kernels.py) per property set: the building-block weights of
    far, the kernel rows (h, cp, dcp/dT, d2cp/dT2, s0) on each point's range and, for the inversions,
    Halley's iteration with the exact second derivative (two kernel evaluations from the guesses),
    all inside it. When every argument has one element (a network element's usual call) the floats
    go to kernels.point directly; otherwise the arguments are broadcast into one (5, n) block for
    kernels.points, which runs the same per-point code, so a point gives the same numbers in either.
    A point Halley does not converge in 8 steps goes to the bracketed newton.solve_T (the residual
    from kernels.points), which raises DomainError if that fails too. Same numbers as species.h_poly,
    cp_poly, s_poly on the mixed coefficients (mixture.coeffs) to round-off (1e-15 relative).
    """

    name = "nasa-frozen"

    def __init__(self, fuel: str = "jet-a"):
        self.mixture = mix = FrozenMixture(fuel)
        self.fuel = self.mixture.fuel
        self.far_stoich = self.mixture.far_stoich
        self.p0 = reference_pressure()
        # the linear guesses about 1000 K (the equilibrium model's too: _initial_T, _initial_T_s)
        self._guess_T = kernels.T_GUESS
        # moles per kg of the building blocks air, burnt and unburnt fuel, for R and the mixing entropy
        self._block_moles = np.stack([mix.y_air, mix.dy_burn, mix.dy_fuel]) * mix._inv_m  # (3, n_species)
        self._block_R = R_UNIVERSAL * self._block_moles.sum(axis=-1)
        self._data = kernels.pack(np.stack([mix._a_air, mix._a_burn, mix._a_fuel]), mix.breaks[1:-1],
                                  self._block_moles, self.far_stoich, self._block_R, self.p0, R_UNIVERSAL)
        self.kernel_data = self._data  # for compiled consumers (library/engine/isentrope_kernels.py)

    # --- the compiled kernels
    def _call(self, kind, out, *args):
        """Output `out` (a position, or a tuple of positions) of kernel `kind` at args broadcast against
        each other like a ufunc: float64 scalars if every argument is 0-d, else arrays of their shape.

        Arguments of one element each (a network element's call) go to kernels.point as floats: one
        compiled call, and one small array per output at most."""
        x = list(_PAD)
        ndim = 0
        for i, a in enumerate(args):
            if type(a) is float:
                x[i] = a
                continue
            if type(a) is not np.ndarray:
                a = np.asarray(a, dtype=float)
            if a.size != 1:
                return self._call_points(kind, out, args)
            if a.ndim > ndim:
                ndim = a.ndim
            x[i] = float(a.item())  # float: an integer array's item must not type the kernel as int
        v = kernels.point(kind, x[0], x[1], x[2], x[3], x[4], self._data)
        if kind >= kernels.K_T_OF_H and v[1] != 1.0:  # Halley did not converge: the bracketed Newton
            o = np.array(v).reshape(6, 1)
            self._polish(kind, o, np.array(x).reshape(5, 1))
            v = tuple(o[:, 0])
        if type(out) is int:
            return np.float64(v[out]) if ndim == 0 else np.array(v[out], ndmin=ndim)
        if ndim == 0:
            return tuple([np.float64(v[i]) for i in out])
        return tuple([np.array(v[i], ndmin=ndim) for i in out])

    def _call_points(self, kind, out, args):
        """_call for arrays: args broadcast into the rows of one (5, n) block for kernels.points."""
        shape = _common_shape(args)
        n = 1
        for k in shape:
            n *= k
        x = np.empty((5, n))
        xs = x if len(shape) == 1 else x.reshape((5,) + shape)
        for i, a in enumerate(args):
            xs[i] = a  # numpy broadcasts a to the row
        rows = 5 if kind >= kernels.K_T_OF_H else (out + 1 if type(out) is int else max(out) + 1)
        y = np.empty((rows, n))
        if kernels.points(kind, x, self._data, y):  # points Halley did not converge: the bracketed Newton
            self._polish(kind, y, x)
        if type(out) is int:
            return y[out] if len(shape) == 1 else y[out].reshape(shape)
        return tuple([y[i] if len(shape) == 1 else y[i].reshape(shape) for i in out])

    def _polish(self, kind, out, x):
        """The points of an inversion's kernel outputs `out` (T, converged, target, aux[, p]; columns
        of the arguments x) that Halley did not converge, by newton.solve_T from its last iterate."""
        bad = out[1] != 1.0
        res_kind, far_row, what = _INVERSIONS[kind]
        y = np.empty((5, int(np.count_nonzero(bad))))
        y[1], y[2], y[3] = out[2, bad], out[3, bad], x[far_row, bad]
        r = np.empty((3, y.shape[1]))

        def residual(T):
            y[0] = T
            kernels.points(res_kind, y, self._data, r)
            return r[0].copy(), r[1].copy()

        T = solve_T(residual, out[0, bad], log_space=res_kind == kernels.RES_S0, what=what)
        out[0, bad], out[1, bad] = T, 1.0
        if kind == kernels.K_STATIC_P:  # p of the polished static T
            y[0], y[1], y[2] = T, x[0, bad], x[1, bad]
            p = np.empty((1, y.shape[1]))
            kernels.points(kernels.K_P_STATIC, y, self._data, p)
            out[4, bad] = p[0]

    # --- properties
    def h(self, T, far=0.0, p=None):
        return self._call(kernels.K_PROPS, 0, T, far)

    def cp(self, T, far=0.0, p=None):
        return self._call(kernels.K_PROPS, 1, T, far)

    def gamma(self, T, far=0.0, p=None):
        return self._call(kernels.K_PROPS, 2, T, far)

    def R(self, T, far=0.0, p=None):
        return self._call(kernels.K_PROPS, 3, T, far)

    def s(self, T, p, far=0.0):
        return self._call(kernels.K_PROPS_S, 4, T, far, p)

    def h_cp_R(self, T, far=0.0, p=None):
        return self._call(kernels.K_PROPS, (0, 1, 3), T, far)

    def hcsg(self, T, far=0.0):
        return self._call(kernels.K_PROPS_S, (0, 1, 4, 2), T, far, P_REF)

    def h_drop(self, T, Tt, far=0.0):
        """h(Tt) - h(T) without the cancellation of the difference near Tt (a low Mach number):
        sum_k c_k T^k expm1(k ln(Tt/T)), ln(Tt/T) = log1p((Tt - T)/T), each term to a few ulps of
        itself; where T and Tt fall in different ranges of the fits, the plain difference."""
        return self._call(kernels.K_H_DROP, 0, T, Tt, far)

    # --- inversions (kernels.halley)
    def _initial_T(self, target_h, coeffs):
        """Linear in h about 1000 K: within ~15 % from 200 to 3500 K (the equilibrium model's guess)."""
        a = _select(coeffs, self.mixture.range_index(self._guess_T))
        return self._guess_T + (target_h - h_poly(a, self._guess_T)) / cp_poly(a, self._guess_T)

    def _initial_T_s(self, s0, coeffs):
        """T with s0(T) = s0 for a constant cp(1000 K) (the equilibrium model's guess)."""
        a = _select(coeffs, self.mixture.range_index(self._guess_T))
        return self._guess_T * np.exp((s0 - s_poly(a, self._guess_T)) / cp_poly(a, self._guess_T))

    def T_from_h(self, h, far=0.0, p=None, T_guess=None):
        """T with h(T, far) = h, by Halley from T_guess or the linear guess about 1000 K."""
        if T_guess is None:
            return self._call(kernels.K_T_OF_H, 0, h, far)
        return self._call(kernels.K_T_OF_H_GUESS, 0, h, far, T_guess)

    def T_from_s(self, s, p, far=0.0, T_guess=None):
        """T with s(T, p, far) = s, by Halley in ln T from T_guess or the constant-cp guess about 1000 K."""
        if T_guess is None:
            return self._call(kernels.K_T_OF_S, 0, s, p, far)
        return self._call(kernels.K_T_OF_S_GUESS, 0, s, p, far, T_guess)

    def isentropic_T(self, T1, p1, p2, far=0.0):
        """T2 at p2 with s(T2, p2) = s(T1, p1): s0(T2) = s0(T1) + R ln(p2/p1) (frozen R and mixing term),
        by Halley in ln T from the perfect gas at the inlet cp, T1 (p2/p1)^(R/cp(T1))."""
        return self._call(kernels.K_ISENTROPIC, 0, T1, p1, p2, far)

    def static_T(self, Tt, mach, far=0.0, totals=None):
        """Static T at Mach number `mach` from total Tt: h(T) + M^2 gamma(T) R T / 2 = h(Tt), by Halley
        from Tt/(1 + (gamma(Tt) - 1) M^2/2) (kernels.static_T). totals: (h(Tt), cp(Tt)) if the caller
        has them."""
        if totals is None:
            return self._call(kernels.K_STATIC, 0, Tt, mach, far)
        return self._call(kernels.K_STATIC_TOTALS, 0, Tt, mach, far, *totals)

    def static_from_total(self, Tt, pt, mach, far=0.0):
        """(T, p) static from totals: T by static_T, p = pt exp((s0(T) - s0(Tt))/R)."""
        return self._call(kernels.K_STATIC_P, (0, 4), Tt, pt, mach, far)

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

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

`p` in h, cp, gamma, R and T_from_h is ignored by the frozen models and required by equilibrium.

Enthalpy datum: nasa-frozen uses the NASA absolute scale (h includes the enthalpy of formation,
so h_products(T) (1 + far) = h_air(T_air) + far h_fuel(T_fuel) is the burner's energy balance).
perfect and two-gas use h = cp T (sensible only): a burner then adds far LHV explicitly.

Speed (`python -m hitecc.library.gas.thermo.bench`, 1e3 points, one core of a shared Xeon VM):
nasa-frozen h(T, far) 0.06 us/point with one far for all points, 0.19 us/point with a far per point;
T_from_h 0.5-1.0 us/point (3-5 Newton steps); perfect h 0.015 us/point; equilibrium h 40-70 us/point,
T_from_h 200-330 us/point. A scalar call costs ~20 us (h), ~150-260 us (T_from_h) of numpy overhead.
Table and accuracy against Cantera: docs/gas-thermo.md.
"""

from __future__ import annotations

import numpy as np

from hitecc.errors import InputError, did_you_mean

from . import flow
from .mixture import FrozenMixture, resolve_fuel
from .newton import solve_T
from .species import cp_poly, get_species, h_poly, reference_pressure, s_poly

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


class NasaFrozen(GasModel):
    """Air and frozen complete-combustion products of `fuel` ("jet-a" or "h2"), NASA 7 polynomials.

    h(T, far) = sum_i Y_i(far) h_i(T)        (mixture.py: one mixed polynomial)
    s(T, p, far) = sum_i Y_i s0_i(T) - R ln(p/p0) - R sum_i x_i ln x_i,    p0 = 1 bar
    """

    name = "nasa-frozen"

    def __init__(self, fuel: str = "jet-a"):
        self.mixture = FrozenMixture(fuel)
        self.fuel = self.mixture.fuel
        self.far_stoich = self.mixture.far_stoich
        self.p0 = reference_pressure()
        # Newton starting guesses: h and cp of air at 1000 K, then one guess per target
        self._guess_T = 1000.0

    def _rows(self, T, far):
        T = _f(T)
        return T, _select(self.mixture.coeffs(far), self.mixture.range_index(T))

    def h(self, T, far=0.0, p=None):
        T, a = self._rows(T, far)
        return _out(h_poly(a, T))

    def cp(self, T, far=0.0, p=None):
        T, a = self._rows(T, far)
        return _out(cp_poly(a, T))

    def R(self, T, far=0.0, p=None):
        R = self.mixture.R(far)
        return _out(np.broadcast_to(R, np.broadcast_shapes(np.shape(T), np.shape(R))))

    def s(self, T, p, far=0.0):
        T, a = self._rows(T, far)
        R = self.mixture.R(far)
        return _out(s_poly(a, T) - R * np.log(_f(p) / self.p0) + self.mixture.mixing_entropy(far))

    def _initial_T(self, target_h, coeffs):
        # linear in h about 1000 K: within ~15 % from 200 to 3500 K, enough for Newton
        a = _select(coeffs, self.mixture.range_index(self._guess_T))
        return self._guess_T + (target_h - h_poly(a, self._guess_T)) / cp_poly(a, self._guess_T)

    def T_from_h(self, h, far=0.0, p=None, T_guess=None):
        far = _f(far)
        h = np.broadcast_to(_f(h), np.broadcast_shapes(np.shape(h), far.shape))
        coeffs = self.mixture.coeffs(far)  # one row set per far, not per point: a scalar far stays cheap
        T0 = self._initial_T(h, coeffs) if T_guess is None else np.broadcast_to(_f(T_guess), h.shape)

        def residual(T):
            a = _select(coeffs, self.mixture.range_index(T))
            return h_poly(a, T) - h, cp_poly(a, T)

        return solve_T(residual, T0, what="T(h)")

    def T_from_s(self, s, p, far=0.0, T_guess=None):
        far = _f(far)
        shape = np.broadcast_shapes(np.shape(s), np.shape(p), far.shape)
        coeffs = self.mixture.coeffs(far)
        # s0_mix(T) target: move the pressure and mixing terms to the right-hand side
        s0 = np.broadcast_to(_f(s) + self.mixture.R(far) * np.log(_f(p) / self.p0)
                             - self.mixture.mixing_entropy(far), shape)
        if T_guess is None:
            T_guess = self._initial_T_s(s0, coeffs)

        def residual(T):
            a = _select(coeffs, self.mixture.range_index(T))
            return s_poly(a, T) - s0, cp_poly(a, T)  # ds0/dlnT = cp

        return solve_T(residual, np.broadcast_to(_f(T_guess), shape), log_space=True, what="T(s, p)")

    def _initial_T_s(self, s0, coeffs):
        a = _select(coeffs, self.mixture.range_index(self._guess_T))
        return self._guess_T * np.exp((s0 - s_poly(a, self._guess_T)) / cp_poly(a, self._guess_T))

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


__all__ = ["GAS_MODELS", "GAS_MODEL_OPTIONS", "SECTIONS", "GasModel", "NasaFrozen", "PerfectGas", "TwoGas", "get_gas_model",
           "resolve_fuel"]

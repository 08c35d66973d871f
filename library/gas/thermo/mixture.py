"""Dry air and its frozen complete-combustion products with a CxHy fuel, as functions of FAR.

Air (per kg): the dry-air mole fractions of the U.S. Standard Atmosphere 1976 (NOAA/NASA/USAF,
Table 3): N2 0.78084, O2 0.209476, Ar 0.00934, CO2 0.000314. The trace gases (Ne, He, Kr, Xe, CH4,
H2; 0.003 % together) are left out and the four fractions renormalised to sum to one.

Combustion: per kg of air, FAR kg of fuel CxHy burns completely with the oxygen available,

    CxHy + (x + y/4) O2 -> x CO2 + (y/2) H2O,

so the mass of each species per kg of air is linear in FAR up to the stoichiometric FAR_st (all
O2 consumed). Above it the products are frozen at the stoichiometric ones and the excess fuel stays
as unburnt fuel vapour (Jet-A(g), H2): a well-defined frozen state, continuous in FAR, whose
enthalpy still balances the energy of the inflow. (Real rich products hold CO and H2 instead: that
is the equilibrium model's job.) Per kg of mixture

    Y_i(FAR) = (Y_i,air + min(FAR, FAR_st) dY_i,burn + max(FAR - FAR_st, 0) dY_i,fuel) / (1 + FAR)

where dY_burn is the change per kg of fuel burnt (sum 1) and dY_fuel is the fuel itself. Because
each species' NASA polynomial is linear in its coefficients, the mixture is itself a NASA polynomial
whose mass-specific coefficients are the Y-weighted species coefficients (on the union of the
species' temperature break points): h(T, FAR) costs one polynomial, whatever the species count.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .species import R_UNIVERSAL, Species, load_species

# U.S. Standard Atmosphere 1976, Table 3 (mole fractions of dry air at sea level), four main gases
DRY_AIR_MOLE_FRACTIONS = {"N2": 0.78084, "O2": 0.209476, "Ar": 0.00934, "CO2": 0.000314}


ARRAY_MEMO_SIZE = 256  # far arrays up to this size are memoised (node and element arrays)
ARRAY_MEMO_ENTRIES = 64


@dataclass(frozen=True)
class Fuel:
    """A fuel by its gas-phase species (and liquid species, when the data has one)."""

    key: str
    species: str
    liquid: str | None = None
    doc: str = ""


FUELS = {
    "jet-a": Fuel("jet-a", "Jet-A(g)", "Jet-A(L)", "kerosene Jet-A / JP class as the NASA surrogate C12H23"),
    "h2": Fuel("h2", "H2", None, "hydrogen"),
}
FUEL_ALIASES = {"jeta": "jet-a", "jet_a": "jet-a", "kerosene": "jet-a", "jp-8": "jet-a", "hydrogen": "h2"}

# Species order of the frozen model: air, then the products, then the unburnt fuel.
AIR_SPECIES = ["N2", "O2", "Ar", "CO2"]
PRODUCT_SPECIES = ["H2O"]


def resolve_fuel(name: str) -> Fuel:
    key = str(name).strip().lower()
    key = FUEL_ALIASES.get(key, key)
    if key not in FUELS:
        from hitecc.errors import InputError, did_you_mean

        raise InputError(f"unknown fuel {name!r}", allowed=", ".join(FUELS),
                         suggestions=did_you_mean(key, list(FUELS) + list(FUEL_ALIASES)))
    return FUELS[key]


def common_breaks(species: list[Species]) -> np.ndarray:
    """Union of the species' interior break points, between the widest end points."""
    interior = sorted({float(t) for s in species for t in s.breaks[1:-1]})
    lo = min(s.breaks[0] for s in species)
    hi = max(s.breaks[-1] for s in species)
    return np.array([lo, *interior, hi])


class FrozenMixture:
    """Air + fuel frozen products: mass fractions, gas constant and NASA coefficients at a FAR."""

    def __init__(self, fuel: str = "jet-a"):
        self.fuel = resolve_fuel(fuel)
        table = load_species()
        names = AIR_SPECIES + PRODUCT_SPECIES
        if self.fuel.species not in names:
            names = names + [self.fuel.species]
        self.species_names = names
        self.species = [table[n] for n in names]
        self.molar_mass = np.array([s.molar_mass for s in self.species])  # kg/mol
        index = {n: i for i, n in enumerate(names)}
        fuel = table[self.fuel.species]
        self.fuel_species = fuel

        x_air = np.zeros(len(names))
        for n, x in DRY_AIR_MOLE_FRACTIONS.items():
            x_air[index[n]] = x
        x_air /= x_air.sum()
        self.y_air = x_air * self.molar_mass / (x_air @ self.molar_mass)

        # per kg of fuel burnt: -O2, +CO2, +H2O (mass conserving: the entries sum to 1)
        c, h = fuel.composition.get("C", 0.0), fuel.composition.get("H", 0.0)
        if set(fuel.composition) - {"C", "H"}:
            raise ValueError(f"fuel {fuel.name} is not a hydrocarbon CxHy")
        mol_fuel = 1.0 / fuel.molar_mass
        self.dy_burn = np.zeros(len(names))
        self.dy_burn[index["O2"]] -= mol_fuel * (c + h / 4) * self.molar_mass[index["O2"]]
        self.dy_burn[index["CO2"]] += mol_fuel * c * self.molar_mass[index["CO2"]]
        self.dy_burn[index["H2O"]] += mol_fuel * h / 2 * self.molar_mass[index["H2O"]]
        self.dy_fuel = np.zeros(len(names))
        self.dy_fuel[index[fuel.name]] = 1.0
        self.far_stoich = float(self.y_air[index["O2"]] / -self.dy_burn[index["O2"]])

        # mass-specific NASA coefficients (J/kg-based) of the three building blocks
        self.breaks = common_breaks(self.species)
        per_species = np.array([s.coeffs_on(self.breaks) * s.R for s in self.species])  # (n_sp, n_ranges, 7)
        self._a_air = np.einsum("i,irk->rk", self.y_air, per_species)
        self._a_burn = np.einsum("i,irk->rk", self.dy_burn, per_species)
        self._a_fuel = np.einsum("i,irk->rk", self.dy_fuel, per_species)
        self._inv_m = 1.0 / self.molar_mass
        # the mixture is only as valid as its narrowest species (Jet-A(g) from 273.15 K, when present)
        self.T_min_air = max(s.breaks[0] for s in self.species[:4])
        self.T_max = min(s.breaks[-1] for s in self.species)
        self._scalar = {}  # far -> (coeffs, R, mixing entropy): a component calls with the same far again and again
        # the same for small far arrays (a network's nodes): one residual evaluation asks for the
        # coefficients of the same far array dozens of times (h, cp, s, R inside every Newton inversion)
        self._arrays: dict[bytes, dict] = {}

    def _scalar_state(self, far: float):
        state = self._scalar.get(far)
        if state is None:
            if len(self._scalar) > 1024:
                self._scalar.clear()
            f = np.asarray(far)
            state = (self._coeffs(f), self._R(f), self._mixing_entropy(f))
            self._scalar[far] = state
        return state

    def _array_memo(self, far, what: str, compute):
        far = np.asarray(far, dtype=float)
        if far.size > ARRAY_MEMO_SIZE:
            return compute(far)
        key = far.tobytes() + bytes(str(far.shape), "ascii")
        entry = self._arrays.get(key)
        if entry is None:
            if len(self._arrays) >= ARRAY_MEMO_ENTRIES:
                self._arrays.clear()
            entry = self._arrays[key] = {}
        value = entry.get(what)
        if value is None:
            value = entry[what] = compute(far)
            value.flags.writeable = False  # shared between callers
        return value

    def _split(self, far):
        far = np.asarray(far, dtype=float)
        burnt = np.minimum(far, self.far_stoich)
        unburnt = np.maximum(far - self.far_stoich, 0.0)
        return far, burnt, unburnt

    def mass_fractions(self, far=0.0) -> np.ndarray:
        """Y_i, shape far.shape + (n_species,), order `species_names`."""
        far, burnt, unburnt = self._split(far)
        y = self.y_air + burnt[..., None] * self.dy_burn + unburnt[..., None] * self.dy_fuel
        return y / (1.0 + far)[..., None]

    def mole_fractions(self, far=0.0) -> np.ndarray:
        moles = self.mass_fractions(far) * self._inv_m
        return moles / moles.sum(axis=-1, keepdims=True)

    def R(self, far=0.0):
        """Specific gas constant R_u sum Y_i / M_i, J/(kg K)."""
        if np.ndim(far) == 0:
            return self._scalar_state(float(far))[1]
        return self._array_memo(far, "R", self._R)

    def _R(self, far):
        return R_UNIVERSAL * (self.mass_fractions(far) @ self._inv_m)

    def mixing_entropy(self, far=0.0):
        """-R sum x_i ln x_i, J/(kg K): the ideal-mixing term of the mixture entropy."""
        if np.ndim(far) == 0:
            return self._scalar_state(float(far))[2]
        return self._array_memo(far, "s_mix", self._mixing_entropy)

    def _mixing_entropy(self, far):
        x = self.mole_fractions(far)
        with np.errstate(divide="ignore", invalid="ignore"):
            xlnx = np.where(x > 0.0, x * np.log(np.where(x > 0.0, x, 1.0)), 0.0)
        return -self._R(far) * xlnx.sum(axis=-1)

    def coeffs(self, far=0.0) -> np.ndarray:
        """Mass-specific mixture NASA coefficients, shape far.shape + (n_ranges, 7)."""
        if np.ndim(far) == 0:
            return self._scalar_state(float(far))[0]
        return self._array_memo(far, "coeffs", self._coeffs)

    def _coeffs(self, far):
        far, burnt, unburnt = self._split(far)
        if far.ndim == 0:
            return (self._a_air + burnt * self._a_burn + unburnt * self._a_fuel) / (1.0 + far)
        b = burnt[..., None, None]
        u = unburnt[..., None, None]
        return (self._a_air + b * self._a_burn + u * self._a_fuel) / (1.0 + far)[..., None, None]

    def range_index(self, T):
        return np.searchsorted(self.breaks[1:-1], T, side="right")

    def elements(self, far=0.0) -> tuple[list[str], np.ndarray]:
        """Element amounts, mol per kg of mixture, shape far.shape + (n_elements,)."""
        names = sorted({el for s in self.species for el in s.composition})
        matrix = np.array([[s.composition.get(el, 0.0) for el in names] for s in self.species])  # (n_sp, n_el)
        moles = self.mass_fractions(far) * self._inv_m
        return names, moles @ matrix

"""Liquid property models, vectorised in (p, h).

`ConstantLiquid` is a compressible liquid with constant cp, viscosity and
conductivity, linearised density rho = rho0 [1 + (p - p0)/beta - alpha (T - T0)]
and h = cp (T - T_ref). It is the model for networks that need a liquid but
not its real-fluid behaviour. Real fluids (fuels, hydrogen) come through
CoolProp tables in the fuel/thermal work.

Data: water at T0 = 300 K, p0 = 0.101325 MPa, from the IAPWS formulations
(IAPWS-95 density and cp; IAPWS 2008 viscosity; IAPWS 2011 conductivity),
as tabulated by NIST Chemistry WebBook (Saturation-free liquid state).
tests/validation/test_fluids.py checks them against CoolProp.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hitecc.errors import DomainError


@dataclass(frozen=True)
class ConstantLiquid:
    name: str
    rho0: float  # kg/m3 at (p0, T0)
    p0: float  # Pa
    T0: float  # K
    beta: float  # isothermal bulk modulus, Pa
    alpha: float  # volumetric expansion coefficient, 1/K
    cp: float  # J/(kg K)
    mu: float  # Pa s
    k: float  # W/(m K)
    T_ref: float = 298.15  # K, where h = 0
    T_min: float = 250.0
    T_max: float = 400.0
    doc: str = ""

    def h_from_T(self, p, T):
        return self.cp * (np.asarray(T, dtype=float) - self.T_ref)

    def properties(self, p: np.ndarray, h: np.ndarray) -> dict[str, np.ndarray]:
        T = self.T_ref + h / self.cp
        rho = self.rho0 * (1.0 + (p - self.p0) / self.beta - self.alpha * (T - self.T0))
        if np.any(rho <= 0):
            raise DomainError(f"{self.name}: non-positive density")
        ones = np.ones_like(p)
        return {
            "T": T,
            "rho": rho,
            "drho_dp": self.rho0 / self.beta * ones,
            "drho_dh": -self.rho0 * self.alpha / self.cp * ones,
            "cp": self.cp * ones,
            "mu": self.mu * ones,
            "k": self.k * ones,
        }


FLUIDS: dict[str, ConstantLiquid] = {
    "water": ConstantLiquid(
        "water", rho0=996.51, p0=101325.0, T0=300.0, beta=2.2197e9, alpha=2.748e-4,
        cp=4180.6, mu=853.8e-6, k=0.6103,
        doc="liquid water linearised about 300 K, 1 atm (IAPWS values)"),
}


def fluid(name: str) -> ConstantLiquid:
    return FLUIDS[name]

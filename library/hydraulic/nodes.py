"""Hydraulic node models: junction, compliant volume, pressure boundary.

All carry the pressure p [Pa, absolute] and publish, for the elements on their ports, the
oil's density `rho`, dynamic viscosity `mu` and effective bulk modulus `beta` at the node's
pressure and its (fixed) temperature: hydraulic circuits here are isothermal, the oil
temperature is a node parameter.
"""

from __future__ import annotations

import numpy as np

from hitecc.library.hydraulic.oil import effective_bulk_modulus, oil, oil_names
from hitecc.model.component import Component
from hitecc.model.declarations import Equation, Input, Output, Param, Unknown
from hitecc.model.registry import register

# Residuals are SI (m^3/s, Pa) with nominal SI scales: the linear solver equilibrates the
# Jacobian (hitecc/solve/linear.py), so entries of 1e-11 m^3/(s Pa) next to 1e3 are no problem.

OIL_PARAMS = {
    "fluid": Param(choices=oil_names(), default="mil-prf-5606", doc="hydraulic oil (library/data/hydraulic)"),
    "temperature": Param("K", 313.15, (200.0, 450.0), "oil temperature (fixed: isothermal circuit)"),
    "air_fraction": Param("1", 0.0, (0.0, 0.5), "entrained free-air volume fraction at 1 atm"),
    "polytropic_index": Param("1", 1.0, (1.0, 1.67), "air polytropic exponent n (1 isothermal)"),
    "bulk_modulus": Param("Pa", 0.0, (0.0, None),
                          "liquid bulk modulus override (0: the oil's beta_l(p, T)); air still reduces it"),
}


class _HydraulicNode(Component):
    kind = "node"
    domain = "hydraulic"
    params = OIL_PARAMS
    outputs = {"rho": Output("kg/m^3", 850.0, "oil density"),
               "beta": Output("Pa", 1e9, "effective bulk modulus")}

    @staticmethod
    def oil_groups(group) -> list[tuple[object, np.ndarray, dict]]:
        """(oil model, instance indices, its temperature terms) per oil of the group, computed once:
        node temperatures are parameters."""
        groups = group.cache.get("oils")
        if groups is None:
            names, T = group.params["fluid"], group.params["temperature"]
            groups = []
            for name in np.unique(names):
                sel = np.flatnonzero(names == name)
                groups.append((oil(name), sel, oil(name).temperature_terms(T[sel])))
            group.cache["oils"] = groups
        return groups

    @staticmethod
    def _flags(v) -> tuple[bool, bool]:
        """(any bulk-modulus override, any entrained air) of the group: parameters, computed once.
        Without them beta_e = beta_l exactly, so the two steps are skipped."""
        flags = v.group.cache.get("oil_flags")
        if flags is None:
            flags = (bool(np.any(v["bulk_modulus"] > 0.0)), bool(np.any(v["air_fraction"] > 0.0)))
            v.group.cache["oil_flags"] = flags
        return flags

    def properties(self, v) -> None:
        p = v["p"]
        groups = self.oil_groups(v.group)
        if len(groups) == 1:
            model, _, terms = groups[0]
            rho, beta_l = model.liquid_state(p, terms)
            mu = rho * terms["nu"]
        else:
            rho, mu, beta_l = np.empty(v.n), np.empty(v.n), np.empty(v.n)
            for model, sel, terms in groups:
                rho[sel], beta_l[sel] = model.liquid_state(p[sel], terms)
                mu[sel] = rho[sel] * terms["nu"]
        override, air = self._flags(v)
        if override:
            beta_l = np.where(v["bulk_modulus"] > 0.0, v["bulk_modulus"], beta_l)
        beta = effective_bulk_modulus(beta_l, p, v["air_fraction"], v["polytropic_index"]) if air else beta_l
        v.set_prop("rho", rho)
        v.set_prop("mu", mu)
        v.set_prop("beta", beta)
        v.output("rho", rho)
        v.output("beta", beta)


@register("hydraulic-junction")
class HydraulicJunction(_HydraulicNode):
    """Hydraulic junction: no storage.

    Unknown: p [Pa] (algebraic). Equation: sum(Q into elements) = 0.
    Parameters: fluid, temperature, air_fraction, polytropic_index, bulk_modulus (for the
    properties it publishes: rho, mu, beta).
    """

    unknowns = {"p": Unknown("Pa", 1e6)}
    equations = {"volume": Equation("m^3/s", 1e-4)}

    def evaluate(self, v) -> None:
        v.residual("volume", v.inflow("Q"))


@register("hydraulic-volume")
class HydraulicVolume(_HydraulicNode):
    """Compliant oil volume (a manifold, a hose's lumped volume): YAML `storage: {volume: ...}`.

    Unknown: p [Pa] (differential).
    Equation: (V / beta_e(p)) dp/dt + sum(Q into elements) = 0, beta_e the effective bulk modulus
    (oil, temperature and entrained air, see hitecc.library.hydraulic.oil).
    Parameters: volume V [m^3] (> 0), fluid, temperature, air_fraction, polytropic_index, bulk_modulus.
    Outputs: rho, beta, compression_flow [m^3/s] = (V / beta_e) dp/dt, the flow the volume absorbs by
    compressing (for flow balances: sum of element inflows = -compression_flow).
    """

    params = {**OIL_PARAMS, "volume": Param("m^3", bounds=(0.0, None), strictly_positive=True, doc="oil volume")}
    outputs = {**_HydraulicNode.outputs,
               "compression_flow": Output("m^3/s", 1e-5, "(V / beta) dp/dt, absorbed by compression")}
    unknowns = {"p": Unknown("Pa", 1e6, differential=True)}
    equations = {"volume": Equation("m^3/s", 1e-4)}

    def evaluate(self, v) -> None:
        stored = v["volume"] / v.prop("beta") * v.der("p")
        v.residual("volume", stored + v.inflow("Q"))
        v.output("compression_flow", stored)


@register("hydraulic-boundary")
class HydraulicBoundary(_HydraulicNode):
    """Fixed pressure (a reservoir, a return line to tank): YAML `boundary: {p: ...}`.

    Unknown: p [Pa]. Equation: p = p_set (it absorbs any flow). Input: p_set (actuated).
    A reservoir is this node: its level is not modelled (a boost-pressurised tank holds its pressure).
    """

    inputs = {"p_set": Input("Pa", bounds=(0.0, None), doc="boundary pressure (absolute)")}
    boundary_keys = {"p": "p_set"}
    actuated = "p_set"
    balance_equations = ()
    unknowns = {"p": Unknown("Pa", 1e6)}
    equations = {"p_fixed": Equation("Pa", 1e6)}

    def evaluate(self, v) -> None:
        v.residual("p_fixed", v["p"] - v["p_set"])

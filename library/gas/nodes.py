"""Gas node models for a calorically perfect gas: junction, rigid volume, boundary.

Unknowns p [Pa] and T [K]; published properties R, gamma, cp for the elements.
Parameters R [J/(kg K)] and gamma default to dry air (R = 287.05, gamma = 1.4).
"""

from __future__ import annotations

from hitecc.model.component import Component
from hitecc.model.declarations import Equation, Input, Param, Unknown
from hitecc.model.registry import register

GAS_PARAMS = {
    "R": Param("J/(kg*K)", 287.05, (0.0, None), "specific gas constant", strictly_positive=True),
    "gamma": Param("1", 1.4, (1.0, None), "ratio of specific heats", strictly_positive=True),
}


class _GasNode(Component):
    kind = "node"
    domain = "gas"
    params = dict(GAS_PARAMS)

    def properties(self, v) -> None:
        R, gamma = v["R"], v["gamma"]
        v.set_prop("R", R)
        v.set_prop("gamma", gamma)
        v.set_prop("cp", gamma * R / (gamma - 1.0))


@register("gas-junction")
class GasJunction(_GasNode):
    """Massless gas node. Equations: sum(m_dot out) = 0; sum(H_dot out) = 0."""

    carried = {"T": "energy"}
    balance_sources = {"mass": ("m_dot",), "energy": ("H_dot",)}
    unknowns = {"p": Unknown("Pa", 1e5), "T": Unknown("K", 300.0)}
    equations = {"mass": Equation("kg/s", 1.0), "energy": Equation("W", 3e5)}

    def evaluate(self, v) -> None:
        v.residual("mass", v.inflow("m_dot"))
        v.residual("energy", v.inflow("H_dot"))


@register("gas-volume")
class GasVolume(_GasNode):
    """Rigid adiabatic gas volume (a vessel, a plenum).

    Unknowns: p, T (differential). With m = p V / (R T) and U = p V / (gamma - 1):
      mass   (V / (R T)) dp/dt - (p V / (R T^2)) dT/dt + sum(m_dot out) = 0
      energy V / (gamma - 1) dp/dt + sum(H_dot out) = 0
    Parameters: volume [m^3] (> 0), R, gamma.
    """

    params = {**GAS_PARAMS, "volume": Param("m^3", bounds=(0.0, None), strictly_positive=True,
                                             doc="gas volume")}
    carried = {"T": "energy"}
    balance_sources = {"mass": ("m_dot",), "energy": ("H_dot",)}
    unknowns = {"p": Unknown("Pa", 1e5, differential=True), "T": Unknown("K", 300.0, differential=True)}
    equations = {"mass": Equation("kg/s", 1.0), "energy": Equation("W", 3e5)}

    def evaluate(self, v) -> None:
        vol, R, gamma = v["volume"], v["R"], v["gamma"]
        p, T = v["p"], v["T"]
        v.residual("mass", vol / (R * T) * v.der("p") - p * vol / (R * T * T) * v.der("T") + v.inflow("m_dot"))
        v.residual("energy", vol / (gamma - 1.0) * v.der("p") + v.inflow("H_dot"))


@register("gas-boundary")
class GasBoundary(_GasNode):
    """Fixed p, T gas reservoir.

    Unknowns: p [Pa], T [K]. Equations: p = p_set; T = T_set (it absorbs any flow).
    Inputs: p_set, T_set (YAML `boundary: {p: ..., T: ...}`).
    """

    inputs = {"p_set": Input("Pa", bounds=(0.0, None), doc="boundary pressure (absolute)"),
              "T_set": Input("K", bounds=(0.0, None), doc="boundary temperature")}
    boundary_keys = {"p": "p_set", "T": "T_set"}
    actuated = "p_set"
    carried = {"T": "T_fixed"}
    balance_equations = ()
    unknowns = {"p": Unknown("Pa", 1e5), "T": Unknown("K", 300.0)}
    equations = {"p_fixed": Equation("Pa", 1e5), "T_fixed": Equation("K", 300.0)}

    def evaluate(self, v) -> None:
        v.residual("p_fixed", v["p"] - v["p_set"])
        v.residual("T_fixed", v["T"] - v["T_set"])

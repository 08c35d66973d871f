"""Liquid node models: junction, rigid volume (storage), boundary.

All carry pressure p and specific enthalpy h and publish the fluid's
properties (T, rho, cp, mu, k) for the elements on their ports.
"""

from __future__ import annotations

import numpy as np

from hitecc.library.liquid.fluids import FLUIDS, fluid
from hitecc.model.component import Component
from hitecc.model.declarations import Equation, Input, Param, Unknown
from hitecc.model.registry import register


class _LiquidNode(Component):
    kind = "node"
    domain = "liquid"
    params = {"fluid": Param(choices=tuple(FLUIDS), default="water", doc="fluid name")}

    @staticmethod
    def fluid_groups(group) -> list[tuple[object, np.ndarray]]:
        """(fluid model, instance indices) per fluid used by the group, computed once."""
        groups = group.cache.get("fluids")
        if groups is None:
            names = group.params["fluid"]
            groups = [(fluid(name), np.flatnonzero(names == name)) for name in np.unique(names)]
            group.cache["fluids"] = groups
        return groups

    @classmethod
    def unknown_bounds(cls, group) -> dict:
        """Enthalpy stays within the fluid model's temperature range (keeps Newton in it)."""
        lo, hi = np.empty(group.n), np.empty(group.n)
        for model, sel in cls.fluid_groups(group):
            lo[sel] = model.h_from_T(1e5, model.T_min)
            hi[sel] = model.h_from_T(1e5, model.T_max)
        return {"h": (lo, hi)}

    def properties(self, v) -> None:
        p, h = v["p"], v["h"]
        groups = self.fluid_groups(v.group)
        if len(groups) == 1:
            for key, values in groups[0][0].properties(p, h).items():
                v.set_prop(key, values)
        else:
            size = v.ctx.layout.domain_sizes["liquid"]
            for model, sel in groups:
                for key, values in model.properties(p[sel], h[sel]).items():
                    full = v.ctx.props["liquid"].setdefault(key, np.full(size, np.nan))
                    full[v.group.domain_nodes[sel]] = values
        v.output("T", v.prop("T"))
        v.output("rho", v.prop("rho"))

    def initial_values(self, v, init: dict) -> None:
        # Users give temperature; the unknown is enthalpy.
        for key, value in init.items():
            if key == "T":
                i = v.instance
                v.set_initial("h", fluid(v.group.params["fluid"][i]).h_from_T(init.get("p", v.get("p")), value))
            else:
                v.set_initial(key, value)


def _liquid_outputs():
    from hitecc.model.declarations import Output
    return {"T": Output("K", 300.0, "temperature"), "rho": Output("kg/m^3", 1000.0, "density")}


@register("liquid-junction")
class LiquidJunction(_LiquidNode):
    """Liquid junction: no storage.

    Ports: any number of liquid element ports.
    Unknowns: p [Pa], h [J/kg] (algebraic).
    Equations: mass  sum(m_dot into elements) = 0;
               energy sum(H_dot into elements) = 0.
    Parameters: fluid.
    """

    carried = {"h": "energy"}
    balance_sources = {"mass": ("m_dot",), "energy": ("H_dot",)}
    unknowns = {"p": Unknown("Pa", 1e5), "h": Unknown("J/kg", 1e5)}
    equations = {"mass": Equation("kg/s", 1.0), "energy": Equation("W", 1e5)}
    outputs = _liquid_outputs()

    def evaluate(self, v) -> None:
        v.residual("mass", v.inflow("m_dot"))
        v.residual("energy", v.inflow("H_dot"))


@register("liquid-volume")
class LiquidVolume(_LiquidNode):
    """Rigid liquid-filled volume (a tank, a manifold): mass and energy storage.

    Unknowns: p [Pa], h [J/kg] (differential; `trim: freeze` holds both).
    Equations: mass   V (drho/dp dp/dt + drho/dh dh/dt) + sum(m_dot out) = 0;
               energy rho V dh/dt - V dp/dt + sum(H_dot out) - h sum(m_dot out) = 0
               (from d(m u)/dt with u = h - p/rho and the mass balance).
    Parameters: volume [m^3] (> 0), fluid.
    """

    params = {**_LiquidNode.params, "volume": Param("m^3", bounds=(0.0, None), strictly_positive=True,
                                                     doc="liquid volume")}
    carried = {"h": "energy"}
    balance_sources = {"mass": ("m_dot",), "energy": ("H_dot", "m_dot")}
    unknowns = {"p": Unknown("Pa", 1e5, differential=True), "h": Unknown("J/kg", 1e5, differential=True)}
    equations = {"mass": Equation("kg/s", 1.0), "energy": Equation("W", 1e5)}
    outputs = _liquid_outputs()

    def evaluate(self, v) -> None:
        vol = v["volume"]
        m_out = v.inflow("m_dot")
        v.residual("mass", vol * (v.prop("drho_dp") * v.der("p") + v.prop("drho_dh") * v.der("h")) + m_out)
        v.residual("energy", v.prop("rho") * vol * v.der("h") - vol * v.der("p")
                   + v.inflow("H_dot") - v["h"] * m_out)


@register("liquid-boundary")
class LiquidBoundary(_LiquidNode):
    """Liquid pressure and temperature boundary (a reservoir of fixed state).

    Unknowns: p, h. Equations: p = p_set; h = h(p_set, T_set). It absorbs any flow.
    Inputs: p [Pa], T [K] (constants or schedules).
    """

    inputs = {"p_set": Input("Pa", bounds=(0.0, None), doc="boundary pressure (absolute)"),
              "T_set": Input("K", bounds=(0.0, None), doc="boundary temperature")}
    boundary_keys = {"p": "p_set", "T": "T_set"}
    actuated = "p_set"
    carried = {"h": "h_fixed"}
    balance_equations = ()
    unknowns = {"p": Unknown("Pa", 1e5), "h": Unknown("J/kg", 1e5)}
    equations = {"p_fixed": Equation("Pa", 1e5), "h_fixed": Equation("J/kg", 1e5)}
    outputs = _liquid_outputs()

    def evaluate(self, v) -> None:
        h_set = np.empty(v.n)
        T_set, p_set = v["T_set"], v["p_set"]
        for model, sel in self.fluid_groups(v.group):
            h_set[sel] = model.h_from_T(p_set[sel], T_set[sel])
        v.residual("p_fixed", v["p"] - v["p_set"])
        v.residual("h_fixed", v["h"] - h_set)

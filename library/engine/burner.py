"""Main combustor: fuel from a liquid port, pressure loss, exit state from the energy balance."""

from __future__ import annotations

import numpy as np

from hitecc.library.engine.fuel import (
    FUEL_FLUIDS,
    formation_enthalpy,
    fuel_port_reference,
    lower_heating_value,
    port_fluids,
)
from hitecc.library.engine.gas import is_sensible, network_gas
from hitecc.library.engine.transport import FLOW_EPS, carry, pressure_loss
from hitecc.model.component import Component
from hitecc.model.declarations import Equation, Output, Param, Port, Unknown
from hitecc.model.registry import register


def fuel_enthalpy(v, w_fuel_port: str = "fuel") -> tuple[np.ndarray, np.ndarray]:
    """(h_fuel on the gas model's datum, LHV) per instance for the fuel arriving on the liquid port."""
    layout = v.ctx.layout
    model = network_gas(layout)
    if is_sensible(model):
        lhv = v["lhv"]
        return lhv, lhv
    fuel = model.fuel.key
    _check_fluids(v, fuel)
    fp = v.port(w_fuel_port)
    h_ref = fuel_port_reference(v, w_fuel_port)
    return formation_enthalpy(fuel) + fp.h - h_ref, np.full(v.n, lower_heating_value(model.name, fuel))


def combustor(v, m, w, m_eps, dPqP, eta, with_fuel_mass=1.0) -> tuple[np.ndarray, np.ndarray]:
    """Residuals and port flows shared by the burner and the afterburner stages; returns (LHV, m_fuel out).

    loss: the fractional pressure loss (transport.pressure_loss); injection: p_fuel = Pt_a.
    H_b = m h_up + w (h_fuel - (1 - eta) LHV); m_dot at b is m + with_fuel_mass w, m_fuel at b m x_up + w;
    the fuel port gives w at its own (fluid-datum) enthalpy."""
    pa, fp = v.port("a"), v.port("fuel")
    v.residual("loss", pressure_loss(v, m, m_eps, dPqP))
    v.residual("injection", fp.p - pa.Pt)
    h_fuel, lhv = fuel_enthalpy(v)
    H_gas, fuel_gas = carry(v, m, m_eps)
    fuel_out = fuel_gas + w
    v.flow("a", m_dot=m, H_dot=H_gas, m_fuel=fuel_gas)
    v.flow("b", m_dot=-(m + with_fuel_mass * w), H_dot=-(H_gas + w * (h_fuel - (1.0 - eta) * lhv)), m_fuel=-fuel_out)
    v.flow("fuel", m_dot=w, H_dot=w * fp.h)
    return lhv, fuel_out


def _check_fluids(v, fuel: str) -> None:
    """The fuel network's fluid must be one that carries the gas model's fuel (checked once)."""
    if v.group.cache.get("fluids_checked"):
        return
    allowed = FUEL_FLUIDS[fuel]
    for model, pos in port_fluids(v.ctx.layout, v.port("fuel").node_index):
        if model.name not in allowed:
            raise v.group.error(int(pos[0]), f"the fuel port carries {model.name!r} but the gas model burns "
                                f"{fuel!r}", allowed="fuel fluids " + ", ".join(allowed))
    v.group.cache["fluids_checked"] = True


@register("burner")
class Burner(Component):
    """Main combustor with a fuel port from the fuel network.

    Ports: a (inlet air or gas), b (outlet): gas path; fuel (liquid: the fuel manifold node).
    Unknowns: m_dot [kg/s] (gas entering at a), w_fuel [kg/s] (fuel taken from the fuel port).
    Equations:
      loss       Pt_a - Pt_b = dPqP s Pt_up   (as the duct: Pt_b = (1 - dPqP) Pt_a in forward flow)
      injection  p_fuel = Pt_a                (the fuel network delivers into the chamber pressure; its
                                               injector and valves carry their own pressure drops)
    so w_fuel is what the fuel network delivers into the fuel node.
    Energy (the exit state follows from the outlet node's balance):
      H_b = m_dot h_up + w_fuel (h_fuel - (1 - eta) LHV)     (h_up, x_up: smoothed upwind of a and b)
    with h_fuel the fuel's enthalpy on the gas model's datum (library/engine/fuel.py: h_f(298.15 K) plus the
    fuel's own integral of cp dT for nasa-frozen/equilibrium; `lhv` for the perfect and two-gas models, which
    have no heats of formation). Mass: m_dot + w_fuel leaves at b and the fuel-derived flow m_dot x_up + w_fuel;
    `fuel_mass: neglected` (an idealisation of textbook cycles) leaves the fuel's mass out of the outlet flow.
    Fuel port flows: m_dot = w_fuel, H_dot = w_fuel h_node (on the fluid's datum).
    Parameters: dPqP, eta (combustion efficiency), lhv [J/kg] (perfect/two-gas only), fuel_mass,
    m_nominal [kg/s], w_nominal [kg/s].
    Outputs: far_out (fuel-air ratio leaving), heat_release [W] (eta w_fuel LHV), lhv_used [J/kg].
    """

    ports = {"a": Port("gaspath"), "b": Port("gaspath"), "fuel": Port("liquid")}
    # through names are shared by the gas and the liquid ports: each entry is the union of their dependencies
    flow_sources = {"m_dot": ("m_dot", "w_fuel"), "m_fuel": ("m_dot", "w_fuel", "a.far", "b.far"),
                    "H_dot": ("m_dot", "w_fuel", "a.Tt", "b.Tt", "a.far", "b.far", "fuel.p", "fuel.h")}
    params = {
        "dPqP": Param("1", 0.0, (0.0, 0.9), "total-pressure loss as a fraction of the inlet's"),
        "eta": Param("1", 1.0, (0.0, 1.0), "combustion efficiency"),
        "lhv": Param("J/kg", 42.8e6, (0.0, None), "lower heating value (perfect and two-gas models only)",
                     strictly_positive=True),
        "fuel_mass": Param(choices=("included", "neglected"), default="included",
                           doc="whether the fuel's mass joins the outlet flow"),
        "m_nominal": Param("kg/s", 10.0, (0.0, None), "nominal gas flow", strictly_positive=True),
        "w_nominal": Param("kg/s", 0.2, (0.0, None), "nominal fuel flow", strictly_positive=True),
    }
    unknowns = {"m_dot": Unknown("kg/s", "m_nominal", init="m_nominal"),
                "w_fuel": Unknown("kg/s", "w_nominal", init="w_nominal")}
    equations = {"loss": Equation("Pa", 1e5), "injection": Equation("Pa", 1e5)}
    outputs = {"far_out": Output("1", 0.02), "heat_release": Output("W", 1e7), "lhv_used": Output("J/kg", 4e7)}
    sizing = {"peak_fuel_flow": ("max", "w_fuel"), "peak_heat_release": ("max", "heat_release")}

    def evaluate(self, v) -> None:
        m, w = v["m_dot"], v["w_fuel"]
        with_fuel = (v["fuel_mass"] == "included").astype(float)
        lhv, fuel_out = combustor(v, m, w, FLOW_EPS * v["m_nominal"], v["dPqP"], v["eta"], with_fuel)
        m_out = m + with_fuel * w
        v.output("far_out", fuel_out / np.maximum(m_out - fuel_out, 1e-12))
        v.output("heat_release", v["eta"] * w * lhv)
        v.output("lhv_used", lhv)

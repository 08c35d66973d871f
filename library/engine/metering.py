"""Fuel metering: the flow a fuel control commands, delivered from a supply to a manifold."""

from __future__ import annotations

from hitecc.model.component import Component
from hitecc.model.declarations import Equation, Input, Param, Port, Unknown
from hitecc.model.registry import register
from hitecc.model.smooth import upwind


@register("fuel-metering")
class FuelMetering(Component):
    """Metering valve with an ideal flow servo: it delivers the commanded fuel flow.

    Ports: in (supply), out (manifold): liquid. Unknown: m_dot [kg/s], in -> out.
    Input: flow [kg/s] (the actuated input, e.g. the main fuel control's output).
    Equation: m_dot = flow. Energy: isenthalpic, H_dot = m_dot h_in (smoothed upwind).
    Parameters: w_nominal [kg/s] (scale). The supply must hold a pressure above the manifold's; the
    element does not model the metering pressure drop (use an actuated-valve for that).
    """

    ports = {"in": Port("liquid"), "out": Port("liquid")}
    params = {"w_nominal": Param("kg/s", 0.2, (0.0, None), "nominal fuel flow", strictly_positive=True)}
    inputs = {"flow": Input("kg/s", 0.0, doc="commanded fuel flow")}
    actuated = "flow"
    flow_sources = {"m_dot": ("m_dot",), "H_dot": ("m_dot", "in.h", "out.h")}
    unknowns = {"m_dot": Unknown("kg/s", "w_nominal", init="w_nominal")}
    equations = {"metering": Equation("kg/s", "w_nominal")}

    def evaluate(self, v) -> None:
        m = v["m_dot"]
        v.residual("metering", m - v["flow"])
        # a conductance at zero flow (a stage manifold with its valve shut keeps a defined enthalpy); its
        # error at flow m is (m_eps^2/4m) dh, 5e-10 dh at the nominal flow
        H = upwind(m, v.port("in").h, v.port("out").h, 1e-4 * v["w_nominal"])
        v.flow("in", m_dot=m, H_dot=H)
        v.flow("out", m_dot=-m, H_dot=-H)

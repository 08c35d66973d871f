"""Duct with a total-pressure loss (an inter-component duct, a bypass duct, an unlit afterburner)."""

from __future__ import annotations

from hitecc.library.engine.transport import FLOW_EPS, pass_through, pressure_loss
from hitecc.model.component import Component
from hitecc.model.declarations import Equation, Output, Param, Port, Unknown
from hitecc.model.registry import register


@register("duct")
class Duct(Component):
    """Adiabatic duct with a fixed fractional total-pressure loss.

    Ports: a (inlet), b (outlet), gas path. Unknown: m_dot [kg/s], a -> b.
    Equation (s = m/sqrt(m^2 + m_eps^2), the C1 flow direction; Pt_up the upstream total pressure):
        Pt_a - Pt_b = dPqP s Pt_up,    Pt_up = (1 + s)/2 Pt_a + (1 - s)/2 Pt_b
    so Pt_b = (1 - dPqP) Pt_a in forward flow (Mattingly's pi = 1 - dPqP) and the loss reverses with
    the flow. With dPqP = 0 the two stations have one pressure and the flow is set by the network.
    Energy and composition: H_dot = m h_up, m_fuel = m x_up (smoothed upwind; nothing stored).
    Parameters: dPqP [-] (0 to 1), m_nominal [kg/s] (scale; zero-flow width m_eps = 1e-6 m_nominal).
    Outputs: pressure_ratio Pt_b/Pt_a.
    """

    ports = {"a": Port("gaspath"), "b": Port("gaspath")}
    params = {"dPqP": Param("1", 0.0, (0.0, 0.9), "total-pressure loss as a fraction of the inlet's"),
              "m_nominal": Param("kg/s", 10.0, (0.0, None), "nominal mass flow", strictly_positive=True)}
    flow_sources = {"m_dot": ("m_dot",), "H_dot": ("m_dot", "a.Tt", "b.Tt", "a.far", "b.far"),
                    "m_fuel": ("m_dot", "a.far", "b.far")}
    unknowns = {"m_dot": Unknown("kg/s", "m_nominal")}
    equations = {"loss": Equation("Pa", 1e5)}
    outputs = {"pressure_ratio": Output("1", 1.0)}

    def evaluate(self, v) -> None:
        pa, pb = v.port("a"), v.port("b")
        m = v["m_dot"]
        m_eps = FLOW_EPS * v["m_nominal"]
        v.residual("loss", pressure_loss(v, m, m_eps, v["dPqP"]))
        pass_through(v, m, m_eps)
        v.output("pressure_ratio", pb.Pt / pa.Pt)

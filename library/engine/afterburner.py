"""Afterburner fuel stage: its own fuel port, light-off and blow-out events, efficiency vs loading."""

from __future__ import annotations

import numpy as np

from hitecc.library.engine.burner import combustor
from hitecc.library.engine.gas import network_gas
from hitecc.library.engine.transport import FLOW_EPS
from hitecc.model.component import Component
from hitecc.model.declarations import Equation, Event, Output, Param, Port, Unknown
from hitecc.model.registry import register

UNLIT, LIT = 0, 1
LOADING_T = 300.0  # K, Lefebvre's b for near-stoichiometric burning
MARGIN_OUTPUTS = frozenset({"light_off_margin", "blowout_margin"})


def stoichiometric_far(v) -> float:
    model = network_gas(v.ctx.layout)
    return float(getattr(model, "far_stoich", 0.0676))  # perfect models: a Jet-A value (C12H23 in air)


def local_far(v, m, w) -> np.ndarray:
    """The stage fuel per kg of the oxygen-bearing air still unburnt in the incoming gas:
    w / (m (1 - x_a) (1 - far_a/far_st)), the vitiated-air fuel-air ratio that decides flammability."""
    pa = v.port("a")
    far_st = stoichiometric_far(v)
    far = pa.far
    x = far / (1.0 + far)  # the node's fuel fraction, as gaspath_properties has it: no property read
    fresh = np.maximum(m * (1.0 - x) * (1.0 - np.clip(far, 0.0, None) / far_st), 1e-9 * v["m_nominal"])
    return w / fresh


@register("afterburner-stage")
class AfterburnerStage(Component):
    """One afterburner fuel stage (a spray ring with its own valve upstream in the fuel network).

    Ports: a (inlet gas), b (outlet gas): gas path; fuel (liquid: the stage manifold). Unknowns: m_dot
    [kg/s] (gas entering at a), w_fuel [kg/s] (the stage fuel). Modes: unlit, lit.
    Equations:
      loss       Pt_a - Pt_b = dPqP s Pt_up, dPqP = dPqP_lit when lit, dPqP_unlit when not (as the duct)
      injection  p_fuel = Pt_a
    Energy: H_b = m_dot h_up + w_fuel (h_fuel - (1 - eta) LHV), as the burner, with eta = 0 while unlit (the
    fuel passes unburnt, carrying only its sensible enthalpy) and, lit, the efficiency against the loading
    parameter (Lefebvre and Ballal, Gas Turbine Combustion, 3rd ed., sec. 5.4: theta = Pt^1.75 exp(Tt/b)/m
    with the volume fixed, b = 300 K):
        theta_rel = (Pt_a/Pt_ref)^1.75 exp((Tt_a - Tt_ref)/b) m_ref/m_dot,
        eta = eta_max (1 - exp(-k theta_rel)),  k = -ln(1 - eta_ref/eta_max)   (eta = eta_ref at theta_rel = 1).
    Light-off (unlit -> lit) when every condition holds: w_fuel > w_min, Pt_a > Pt_min, Tt_a > Tt_min and the
    local fuel-air ratio far_local = w_fuel/(fresh air) within [far_lean, far_rich]; the event function is the
    smallest of the scaled margins. Blow-out (lit -> unlit) when far_local < far_blowout or Pt_a < Pt_blowout
    (the hysteresis far_blowout < far_lean keeps a lit stage lit at the light-off point).
    Parameters: dPqP_lit, dPqP_unlit, eta_max, eta_ref, Pt_ref [Pa], Tt_ref [K], m_ref [kg/s], w_min [kg/s],
    Pt_min [Pa], Tt_min [K], far_lean, far_rich, far_blowout, Pt_blowout [Pa], lhv [J/kg] (perfect/two-gas
    models), m_nominal [kg/s], w_nominal [kg/s].
    Outputs: lit (1/0), eta, far_local, heat_release [W], light_off_margin, blowout_margin.
    """

    ports = {"a": Port("gaspath"), "b": Port("gaspath"), "fuel": Port("liquid")}
    # the burner's (through names shared by the gas and liquid ports), and the inlet Pt in the energy
    # flow: the efficiency of a lit stage reads the loading parameter (Pt_a, Tt_a, m_dot)
    flow_sources = {"m_dot": ("m_dot", "w_fuel"), "m_fuel": ("m_dot", "w_fuel", "a.far", "b.far"),
                    "H_dot": ("m_dot", "w_fuel", "a.Pt", "a.Tt", "b.Tt", "a.far", "b.far", "fuel.p", "fuel.h")}
    params = {
        "dPqP_lit": Param("1", 0.0, (0.0, 0.9), "pressure loss while lit"),
        "dPqP_unlit": Param("1", 0.0, (0.0, 0.9), "pressure loss while unlit"),
        "eta_max": Param("1", 0.98, (0.0, 1.0), "combustion efficiency at high loading parameter",
                         strictly_positive=True),
        "eta_ref": Param("1", 0.9, (0.0, 1.0), "efficiency at the reference loading", strictly_positive=True),
        "Pt_ref": Param("Pa", 3e5, (0.0, None), "reference inlet total pressure", strictly_positive=True),
        "Tt_ref": Param("K", 1300.0, (0.0, None), "reference inlet total temperature", strictly_positive=True),
        "m_ref": Param("kg/s", 10.0, (0.0, None), "reference gas flow", strictly_positive=True),
        "w_min": Param("kg/s", 1e-3, (0.0, None), "least fuel flow that lights"),
        "Pt_min": Param("Pa", 3e4, (0.0, None), "least inlet total pressure that lights"),
        "Tt_min": Param("K", 700.0, (0.0, None), "least inlet total temperature that lights"),
        "far_lean": Param("1", 0.01, (0.0, None), "lean flammability limit of the local fuel-air ratio"),
        "far_rich": Param("1", 0.2, (0.0, None), "rich flammability limit"),
        "far_blowout": Param("1", 0.005, (0.0, None), "lean blow-out local fuel-air ratio"),
        "Pt_blowout": Param("Pa", 2e4, (0.0, None), "blow-out inlet total pressure"),
        "lhv": Param("J/kg", 42.8e6, (0.0, None), "lower heating value (perfect and two-gas models only)",
                     strictly_positive=True),
        "m_nominal": Param("kg/s", 10.0, (0.0, None), "nominal gas flow", strictly_positive=True),
        "w_nominal": Param("kg/s", 0.1, (0.0, None), "nominal stage fuel flow", strictly_positive=True),
    }
    unknowns = {"m_dot": Unknown("kg/s", "m_nominal", init="m_nominal"), "w_fuel": Unknown("kg/s", "w_nominal")}
    equations = {"loss": Equation("Pa", 1e5), "injection": Equation("Pa", 1e5)}
    modes = ("unlit", "lit")
    events = {"light_off": Event("the stage lights"), "blow_out": Event("the stage flame blows out")}
    outputs = {"lit": Output("1", 1.0), "eta": Output("1", 1.0), "far_local": Output("1", 0.02),
               "heat_release": Output("W", 1e7), "light_off_margin": Output("1", 0.1),
               "blowout_margin": Output("1", 0.1)}
    sizing = {"peak_fuel_flow": ("max", "w_fuel"), "peak_heat_release": ("max", "heat_release")}

    # light-off and blow-out read the inlet's unknowns only (Pt, Tt, far; no node property): an
    # evaluation for the events alone skips the combustor and every property call
    event_ports = ()

    def evaluate(self, v) -> None:
        pa = v.port("a")
        m, w = v["m_dot"], v["w_fuel"]
        lit = v.mode == LIT
        if v.ctx.events_only:
            self.margins(v, m, w, lit)
            return
        m_eps = FLOW_EPS * v["m_nominal"]
        theta = ((pa.Pt / v["Pt_ref"]) ** 1.75 * np.exp((pa.Tt - v["Tt_ref"]) / LOADING_T)
                 * v["m_ref"] / np.maximum(np.abs(m), m_eps))
        eta = np.where(lit, v["eta_max"] * (1.0 - np.exp(-self.efficiency_rate(v) * theta)), 0.0)
        lhv, _ = combustor(v, m, w, m_eps, np.where(lit, v["dPqP_lit"], v["dPqP_unlit"]), eta)
        # the light-off and blow-out margins feed only the events and the outputs: a Newton
        # evaluation that wants neither skips them (and the local fuel-air ratio they need)
        promoted = v.group.promoted_outputs
        margins = v.ctx.events is not None or v.ctx.want_outputs or bool(promoted & MARGIN_OUTPUTS)
        if margins:
            self.margins(v, m, w, lit)
        elif "far_local" in promoted:
            v.output("far_local", local_far(v, m, w))
        v.output("lit", lit.astype(float))
        v.output("eta", eta)
        v.output("heat_release", eta * w * lhv)

    @staticmethod
    def margins(v, m, w, lit) -> None:
        """The light-off and blow-out margins (events and outputs) and the local fuel-air ratio."""
        pa = v.port("a")
        far_local = local_far(v, m, w)
        v.output("far_local", far_local)
        light_margin = np.minimum.reduce([(w - v["w_min"]) / v["w_nominal"], pa.Pt / v["Pt_min"] - 1.0,
                                          pa.Tt / v["Tt_min"] - 1.0, far_local / v["far_lean"] - 1.0,
                                          1.0 - far_local / v["far_rich"]])
        blow_margin = np.maximum(v["far_blowout"] / np.maximum(far_local, 1e-12) - 1.0,
                                 v["Pt_blowout"] / pa.Pt - 1.0)
        v.event("light_off", np.where(lit, -1.0, light_margin))
        v.event("blow_out", np.where(lit, blow_margin, -1.0))
        v.output("light_off_margin", light_margin)
        v.output("blowout_margin", blow_margin)

    @staticmethod
    def efficiency_rate(v) -> np.ndarray:
        """k = -ln(1 - eta_ref/eta_max), kept per group while no design point varies the parameters."""
        k = v.group.cache.get("efficiency_rate")
        if k is None:
            k = -np.log(1.0 - v["eta_ref"] / v["eta_max"])
            if v.params_fixed:
                v.group.cache["efficiency_rate"] = k
        return k

    def event_action(self, name: str, index: int, state) -> None:
        state.mode[index] = LIT if name == "light_off" else UNLIT

"""Liquid valves beyond the plain control valve: an actuated valve (actuator lag and
position limits in front of the control-valve law) and a check valve (flow one way).
"""

from __future__ import annotations

import numpy as np

from hitecc.library.liquid.elements import FLOW_GUESS, NOMINAL, ControlValve, transport, valve_flow
from hitecc.model.component import Component
from hitecc.model.declarations import Equation, Input, Output, Param, Port, Unknown
from hitecc.model.registry import register
from hitecc.model.smooth import signed_sqrt, smooth_max, smooth_min


def _position_guess(params):
    """The actuator starts half way between its limits (trim solves its steady position)."""
    return 0.5 * (params["position_min"] + params["position_max"])


@register("actuated-valve")
class ActuatedValve(ControlValve):
    """Control valve behind a first-order actuator with position limits.

    Ports: in, out (liquid). Input: command x_c in [0, 1] (the actuated input).
    Unknowns: m_dot [kg/s] (algebraic), position x [-] (differential, trim steady).
    Equations:
        actuator: tau dx/dt = clip(x_c) - x, clip(x_c) = smooth_min(smooth_max(x_c, x_min, w), x_max, w)
                  (C1; within w/2 of a hard clip, w = limit_width);
        flow:     the control-valve law at position x (see control-valve: phi(x) linear or
                  equal-percentage with leakage, m = Kv phi / 3600 sqrt(1000 rho / 1e5) dp / (dp^2 + dp_lam^2)^(1/4)).
    Energy: isenthalpic. Parameters: the control-valve parameters (kv_max, characteristic,
    rangeability, leakage, dp_laminar, m_nominal) and tau [s], position_min, position_max,
    limit_width. Outputs: dp [Pa], opening [-], command_limited [-].
    Initial position: `init: {position: ...}` (default half way between the limits).
    """

    params = {
        **ControlValve.params,
        "tau": Param("s", 0.1, (0.0, None), "actuator time constant", strictly_positive=True),
        "position_min": Param("1", 0.0, (0.0, 1.0), "lower position limit"),
        "position_max": Param("1", 1.0, (0.0, 1.0), "upper position limit"),
        "limit_width": Param("1", 1e-3, (0.0, None), "smoothing width of the position limits",
                             strictly_positive=True),
    }
    inputs = {"command": Input("1", bounds=(0.0, 1.0), doc="commanded position, 0 closed to 1 open")}
    actuated = "command"
    flow_sources = {"m_dot": ("m_dot",), "H_dot": ("m_dot", "in.h", "out.h")}
    unknowns = {**ControlValve.unknowns,
                "position": Unknown("1", 1.0, differential=True, init=_position_guess, doc="valve position")}
    equations = {**ControlValve.equations, "actuator": Equation("1", 1.0)}
    outputs = {**ControlValve.outputs, "command_limited": Output("1", 1.0)}

    @classmethod
    def validate(cls, group) -> None:
        bad = np.flatnonzero(group.params["position_max"] <= group.params["position_min"])
        if len(bad):
            raise group.error(int(bad[0]), "position_max must be above position_min", "position_max",
                              allowed="0 <= position_min < position_max <= 1")

    def evaluate(self, v) -> None:
        w = v["limit_width"]
        target = smooth_min(smooth_max(v["command"], v["position_min"], w), v["position_max"], w)
        x = v["position"]
        v.residual("actuator", v["tau"] * v.der("position") - (target - x))
        valve_flow(v, x)
        v.output("command_limited", target)


def smooth_step(s: np.ndarray) -> np.ndarray:
    """0 below s = 0, 1 above s = 1, 3 s^2 - 2 s^3 between: C1 (zero slope at both ends)."""
    s = np.minimum(np.maximum(s, 0.0), 1.0)  # np.clip without its Python-level overhead
    return s * s * (3.0 - 2.0 * s)


@register("check-valve")
class CheckValve(Component):
    """Check (non-return) valve: opens with forward pressure difference above a cracking pressure.

    Ports: in, out (liquid); forward flow in -> out. Unknown: m_dot [kg/s].
    Opening: phi = leakage + (1 - leakage) S((dp - dp_crack) / dp_open), dp = p_in - p_out,
    S the C1 smooth step (0 below 0, 3 s^2 - 2 s^3, 1 above 1): closed below the cracking
    pressure, fully open dp_open above it; a closed valve keeps the tiny leakage conductance both
    ways, so it never isolates a node.
    Equation (flow): m = phi Cd A sqrt(2 rho) dp / (dp^2 + dp_lam^2)^(1/4), rho the mean port density
    (monotone in dp, C1 everywhere, linear through zero flow).
    Energy: isenthalpic. Parameters: area A [m^2], cd, cracking_pressure dp_crack [Pa],
    full_open_dp dp_open [Pa], leakage, dp_laminar [Pa], m_nominal.
    Outputs: dp [Pa], opening [-].
    """

    ports = {"in": Port("liquid"), "out": Port("liquid")}
    params = {
        "area": Param("m^2", bounds=(0.0, None), strictly_positive=True, doc="flow area when fully open"),
        "cd": Param("1", 0.7, (0.0, 1.0), "discharge coefficient", strictly_positive=True),
        "cracking_pressure": Param("Pa", 2e4, (0.0, None), "forward dp at which the valve starts to open"),
        "full_open_dp": Param("Pa", 2e4, (0.0, None), "dp above the cracking pressure at which it is fully open",
                              strictly_positive=True),
        "leakage": Param("1", 1e-6, (0.0, 1.0), "fraction of the full-open conductance when closed",
                         strictly_positive=True),
        "dp_laminar": Param("Pa", 100.0, (0.0, None), "laminar transition pressure difference",
                            strictly_positive=True),
        **NOMINAL,
    }
    flow_sources = {"m_dot": ("m_dot",), "H_dot": ("m_dot", "in.h", "out.h")}
    unknowns = {"m_dot": Unknown("kg/s", "m_nominal", init=FLOW_GUESS)}
    equations = {"flow": Equation("kg/s", "m_nominal")}
    outputs = {"dp": Output("Pa", 1e5), "opening": Output("1", 1.0)}

    def evaluate(self, v) -> None:
        pin, pout = v.port("in"), v.port("out")
        dp = pin.p - pout.p
        leak = v["leakage"]
        phi = leak + (1.0 - leak) * smooth_step((dp - v["cracking_pressure"]) / v["full_open_dp"])
        rho = 0.5 * (pin.rho + pout.rho)
        m = v["m_dot"]
        v.residual("flow", m - phi * v["cd"] * v["area"] * np.sqrt(2.0 * rho) * signed_sqrt(dp, v["dp_laminar"]))
        transport(v, "in", "out", m)
        v.output("dp", dp)
        v.output("opening", phi)

"""Double-acting single-rod hydraulic cylinder with its load mass, seal friction and end stops.

The chamber model (pressure states with bulk-modulus compliance, volumes varying with the
piston position, port orifices, internal leakage, seal friction) is shared with the flap
actuator of hitecc.library.kinematics, which moves the piston through a linkage instead.

End stops follow the slider of hitecc.library.mechanical: the stop is an event (x - stroke
rising through zero), its action puts x on the stop and v to zero and switches to a stuck mode
whose equations hold the piston, and a release event frees it when the net force pulls away.
"""

from __future__ import annotations

import numpy as np

from hitecc.errors import DomainError
from hitecc.library.hydraulic.elements import orifice_flow
from hitecc.library.mechanical.stops import FREE, stop_action, stop_events
from hitecc.model.component import Component
from hitecc.model.declarations import Equation, Event, Input, Output, Param, Port, Unknown
from hitecc.model.registry import register

CHAMBER_PARAMS = {
    "area_a": Param("m^2", bounds=(0.0, None), strictly_positive=True, doc="cap-side (A) piston area A1"),
    "area_b": Param("m^2", bounds=(0.0, None), strictly_positive=True, doc="rod-side (B) annulus area A2"),
    "stroke": Param("m", bounds=(0.0, None), strictly_positive=True, doc="piston stroke S"),
    "dead_volume_a": Param("m^3", 1e-6, (0.0, None), "A-chamber volume at x = 0", strictly_positive=True),
    "dead_volume_b": Param("m^3", 1e-6, (0.0, None), "B-chamber volume at x = S", strictly_positive=True),
    "port_area": Param("m^2", 5e-5, (0.0, None), "port orifice area (each chamber)", strictly_positive=True),
    "cd": Param("1", 0.7, (0.0, 1.0), "port discharge coefficient", strictly_positive=True),
    "dp_laminar": Param("Pa", 1e4, (0.0, None), "port laminar transition dp", strictly_positive=True),
    "leakage": Param("m^3/(s*Pa)", 0.0, (0.0, None), "internal (A to B) leakage conductance"),
    "coulomb_friction": Param("N", 0.0, (0.0, None), "seal Coulomb friction force"),
    "viscous_friction": Param("N*s/m", 0.0, (0.0, None), "seal viscous friction coefficient"),
    "friction_velocity": Param("m/s", 1e-3, (0.0, None), "Coulomb regularisation velocity (tanh)",
                               strictly_positive=True),
}


def chamber_residuals(v, x, xdot):
    """Chamber pressure residuals and port flows for piston position x and velocity xdot.

    (V1 / beta_A) dp1/dt = Q_A - A1 xdot - Q_i,  V1 = V1d + A1 x
    (V2 / beta_B) dp2/dt = Q_B + A2 xdot + Q_i,  V2 = V2d + A2 (S - x)
    Q_A, Q_B port orifice flows into the chambers, Q_i = C_i (p1 - p2) the internal leakage;
    beta_A, beta_B the effective bulk moduli published by the port nodes.
    Sets the outputs Q_a, Q_b (port flows into the chambers) and hydraulic_power
    p_A Q_a + p_B Q_b (power delivered at the ports, node pressures); returns the hydraulic force
    p1 A1 - p2 A2."""
    a1, a2 = v["area_a"], v["area_b"]
    v1 = v["dead_volume_a"] + a1 * x
    v2 = v["dead_volume_b"] + a2 * (v["stroke"] - x)
    if np.any(v1 <= 0.0) or np.any(v2 <= 0.0):
        raise DomainError("cylinder: a chamber volume is not positive (piston beyond its stroke)")
    port_a, port_b = v.port("A"), v.port("B")
    p1, p2 = v["p_a"], v["p_b"]
    cda = v["cd"] * v["port_area"]
    q_a = orifice_flow(cda, port_a.rho, port_a.p - p1, v["dp_laminar"])
    q_b = orifice_flow(cda, port_b.rho, port_b.p - p2, v["dp_laminar"])
    q_i = v["leakage"] * (p1 - p2)
    v.residual("chamber_a", v1 / port_a.beta * v.der("p_a") + a1 * xdot - q_a + q_i)
    v.residual("chamber_b", v2 / port_b.beta * v.der("p_b") - a2 * xdot - q_b - q_i)
    v.flow("A", Q=q_a)
    v.flow("B", Q=q_b)
    if v.outputs_wanted:  # outputs only: skipped inside the solve
        v.output("Q_a", q_a)
        v.output("Q_b", q_b)
        v.output("hydraulic_power", port_a.p * q_a + port_b.p * q_b)
        v.output("stroke_available", v["stroke"] + 0.0 * x)
    return p1 * a1 - p2 * a2


def seal_friction(v, xdot):
    """F_f = F_c tanh(xdot / v_s) + c xdot: Coulomb smoothly regularised, plus viscous."""
    return v["coulomb_friction"] * np.tanh(xdot / v["friction_velocity"]) + v["viscous_friction"] * xdot


CHAMBER_UNKNOWNS = {"p_a": Unknown("Pa", 1e6, differential=True, doc="A-chamber pressure"),
                    "p_b": Unknown("Pa", 1e6, differential=True, doc="B-chamber pressure")}
CHAMBER_EQUATIONS = {"chamber_a": Equation("m^3/s", 1e-5), "chamber_b": Equation("m^3/s", 1e-5)}
CHAMBER_OUTPUTS = {"Q_a": Output("m^3/s", 1e-4, "port flow into chamber A"),
                   "Q_b": Output("m^3/s", 1e-4, "port flow into chamber B"),
                   "hydraulic_power": Output("W", 1e3, "p_A Q_a + p_B Q_b: power delivered at the ports"),
                   "stroke_available": Output("m", 0.1, "the stroke S (for the sizing table)"),
                   "mechanical_power": Output("W", 1e3, "rod force times piston velocity")}
# sizing table rows (hitecc.record.sizing): what a cylinder is sized by
CHAMBER_SIZING = {"peak_rod_force": ("max_abs", "rod_force"), "rms_rod_force": ("rms", "rod_force"),
                  "peak_pressure_a": ("max", "p_a"), "peak_pressure_b": ("max", "p_b"),
                  "stroke_used": ("range", "position"), "stroke_available": ("max", "stroke_available"),
                  "peak_flow_a": ("max_abs", "Q_a"), "peak_flow_b": ("max_abs", "Q_b"),
                  "peak_hydraulic_power": ("max_abs", "hydraulic_power")}


@register("hydraulic-cylinder")
class HydraulicCylinder(Component):
    """Double-acting single-rod cylinder moving a mass, with seal friction and end stops.

    Ports: A (cap side), B (rod side) (hydraulic). Input: force F [N] (external load on the rod,
    positive in the extending direction).
    Unknowns (differential): x [m] piston position (0 retracted .. S), v [m/s], p_a, p_b [Pa].
    Equations: chambers (see chamber_residuals)
        (V1/beta_A) dp_a/dt = Q_A - A1 v - Q_i,   (V2/beta_B) dp_b/dt = Q_B + A2 v + Q_i
        free:   dx/dt = v;   m dv/dt = p_a A1 - p_b A2 - F_f(v) + F
        stuck:  dx/dt = 0;   m dv/dt = 0         (x held on the stop, v reset to 0)
    with Q_A = Cd A_p sqrt(2/rho) signed_sqrt(p_A - p_a, dp_lam) (likewise B) and
    F_f = F_c tanh(v / v_s) + c v.
    Modes: free, at_max, at_min. Events: hit_max (free: x - S): x := S, v := 0, at_max;
    hit_min (free: -x): x := 0, v := 0, at_min; release (at_max: -F_net; at_min: F_net), F_net =
    p_a A1 - p_b A2 + F.
    Parameters: mass m [kg] and those of CHAMBER_PARAMS (area_a, area_b, stroke, dead volumes,
    port_area, cd, dp_laminar, leakage, coulomb_friction, viscous_friction, friction_velocity).
    Outputs: rod_force [N] (p_a A1 - p_b A2 - F_f), hydraulic_force [N], position [m] (x),
    Q_a, Q_b [m^3/s] (port flows into the chambers), hydraulic_power [W] (p_A Q_a + p_B Q_b, node
    pressures), mechanical_power [W] (rod_force v), stroke_available [m] (S).
    Sizing rows: peak and RMS rod force, peak chamber pressures, stroke used (max - min of x) and
    available, peak port flows, peak hydraulic power.
    Trim: x and v freeze by default (a free piston has no steady position); chamber pressures steady.
    """

    ports = {"A": Port("hydraulic", "cap side"), "B": Port("hydraulic", "rod side")}
    params = {"mass": Param("kg", bounds=(0.0, None), strictly_positive=True, doc="piston, rod and load mass"),
              **CHAMBER_PARAMS}
    inputs = {"force": Input("N", 0.0, doc="external force on the rod (extending positive)")}
    actuated = "force"
    unknowns = {"x": Unknown("m", "stroke", differential=True, trim="freeze"),
                "v": Unknown("m/s", 0.1, differential=True, trim="freeze"),
                **CHAMBER_UNKNOWNS}
    equations = {"kinematics": Equation("m/s", 0.1), "dynamics": Equation("N", 1e3), **CHAMBER_EQUATIONS}
    outputs = {"rod_force": Output("N", 1e3), "hydraulic_force": Output("N", 1e3),
               "position": Output("m", 0.1, "piston position x"), **CHAMBER_OUTPUTS}
    sizing = CHAMBER_SIZING
    modes = ("free", "at_max", "at_min")
    events = {"hit_max": Event("reaches full extension"), "hit_min": Event("reaches full retraction"),
              "release": Event("net force pulls away from the stop")}

    def evaluate(self, v) -> None:
        free = v.mode == FREE
        x, vel = v["x"], v["v"]
        f_hyd = chamber_residuals(v, x, vel)
        f_rod = f_hyd - seal_friction(v, vel)
        force = v["force"]
        v.residual("kinematics", np.where(free, v.der("x") - vel, v.der("x")))
        v.residual("dynamics", np.where(free, v["mass"] * v.der("v") - f_rod - force, v["mass"] * v.der("v")))
        if v.outputs_wanted:  # outputs only: skipped inside the solve
            v.output("rod_force", f_rod)
            v.output("hydraulic_force", f_hyd)
            v.output("position", x)
            v.output("mechanical_power", f_rod * vel)
        f_net = f_hyd + force
        stop_events(v, x, 0.0, v["stroke"], f_net)

    def event_action(self, name: str, index: int, state) -> None:
        stop_action(name, index, state, "x", "v", 0.0, state.param("stroke", index))

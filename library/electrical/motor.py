"""Permanent-magnet DC motor behind an ideal duty-cycle converter.

Why the rotor inertia is not a parameter here: the shaft speed is the shaft node's unknown.
A J domega/dt term in the element would need that node to be differential, so the element
would be wrong on a junction (the derivative of an algebraic unknown) and duplicate the
node's inertia on a `rotational-inertia` node. Put the rotor's inertia (plus whatever is
rigidly on the same shaft) in the shaft node's `storage: {inertia: ...}`; join separate
inertias with a compliant `shaft-coupling`.
"""

from __future__ import annotations

import numpy as np

from hitecc.model.component import Component
from hitecc.model.declarations import Equation, Input, Output, Param, Port, Unknown
from hitecc.model.registry import register


def _power_scale(p):
    return p["v_nominal"] * p["i_nominal"]


@register("dc-motor")
class DCMotor(Component):
    """Permanent-magnet DC motor fed through an ideal (lossless) step-down converter.

    Ports: pos, neg (electrical supply), shaft (rotational; the shaft node carries the rotor inertia).
    Input: command d in [0, 1] (duty cycle; the actuated input a control block drives).
    Unknown: current i [A] (armature current, differential, steady in trim).
    Equations:
        armature:  L di/dt = d (V_pos - V_neg) - R i - k omega
        converter: I_supply = d i  (drawn from pos, returned at neg: power conserving)
        torque:    T_shaft = k i - b omega - T_c tanh(omega / omega_c)  (delivered to the shaft)
    Flows: I_pos = d i, I_neg = -d i, torque_shaft = -T_shaft (torque into the element).
    Energy: d (V_pos - V_neg) i = d/dt(L i^2 / 2) + R i^2 + (b omega + T_c tanh(.)) omega + T_shaft omega.
    Parameters: resistance R [ohm], inductance L [H] (> 0: with L = 0 the current would be algebraic,
    which one class with a differential current cannot express; a small L gives the quasi-static
    motor with a fast electrical time constant L/R), k [N*m/A] (torque constant = back-EMF constant
    in V*s/rad), viscous b [N*m*s/rad], coulomb T_c [N*m], coulomb_speed omega_c [rad/s]
    (tanh smoothing width), i_nominal [A] and v_nominal [V] (scales only).
    Outputs: speed [rad/s], torque [N*m] (T_shaft), em_torque [N*m] (k i), back_emf [V],
    supply_current [A], power_in [W] (electrical), power_out [W] (mechanical, T_shaft omega),
    copper_loss [W], friction_loss [W], losses [W], efficiency [-] (power_out / power_in, 0 when
    no power flows in).
    """

    ports = {"pos": Port("electrical", "supply +"), "neg": Port("electrical", "supply -"),
             "shaft": Port("rotational", "motor shaft")}
    params = {
        "resistance": Param("ohm", bounds=(0.0, None), doc="armature resistance"),
        "inductance": Param("H", bounds=(0.0, None), strictly_positive=True, doc="armature inductance"),
        "k": Param("N*m/A", bounds=(0.0, None), strictly_positive=True,
                   doc="torque constant = back-EMF constant (V*s/rad)"),
        "viscous": Param("N*m*s/rad", 0.0, (0.0, None), "viscous friction coefficient"),
        "coulomb": Param("N*m", 0.0, (0.0, None), "Coulomb friction torque"),
        "coulomb_speed": Param("rad/s", 1.0, (0.0, None), "smoothing speed of the Coulomb friction",
                               strictly_positive=True),
        "i_nominal": Param("A", 10.0, (0.0, None), "nominal current (scales only)", strictly_positive=True),
        "v_nominal": Param("V", 28.0, (0.0, None), "nominal supply voltage (scales only)", strictly_positive=True),
    }
    inputs = {"command": Input("1", bounds=(0.0, 1.0), doc="converter duty cycle")}
    actuated = "command"
    flow_sources = {"I": ("current",), "torque": ("current", "shaft.omega")}
    unknowns = {"current": Unknown("A", "i_nominal", differential=True, doc="armature current")}
    equations = {"armature": Equation("V", "v_nominal", "L di/dt = d (V_pos - V_neg) - R i - k omega")}
    sizing = {"peak_power_in": ("max_abs", "power_in"), "peak_current": ("max_abs", "current"),
              "peak_torque": ("max_abs", "torque"), "peak_speed": ("max_abs", "speed")}
    outputs = {"speed": Output("rad/s", 100.0), "torque": Output("N*m", 10.0), "em_torque": Output("N*m", 10.0),
               "back_emf": Output("V", "v_nominal"), "supply_current": Output("A", "i_nominal"),
               "power_in": Output("W", _power_scale), "power_out": Output("W", _power_scale),
               "copper_loss": Output("W", _power_scale), "friction_loss": Output("W", _power_scale),
               "losses": Output("W", _power_scale), "efficiency": Output("1", 1.0)}

    def evaluate(self, v) -> None:
        d = v["command"]
        i = v["current"]
        omega = v.port("shaft").omega
        k = v["k"]
        supply = v.port("pos").V - v.port("neg").V
        v.residual("armature", v["inductance"] * v.der("current") - (d * supply - v["resistance"] * i - k * omega))
        friction = v["viscous"] * omega + v["coulomb"] * np.tanh(omega / v["coulomb_speed"])
        t_shaft = k * i - friction
        v.flow("pos", I=d * i)
        v.flow("neg", I=-d * i)
        v.flow("shaft", torque=-t_shaft)
        if not v.outputs_wanted:
            return
        p_in = d * supply * i
        p_out = t_shaft * omega
        copper, fric = v["resistance"] * i * i, friction * omega
        v.output("speed", omega)
        v.output("torque", t_shaft)
        v.output("em_torque", k * i)
        v.output("back_emf", k * omega)
        v.output("supply_current", d * i)
        v.output("power_in", p_in)
        v.output("power_out", p_out)
        v.output("copper_loss", copper)
        v.output("friction_loss", fric)
        v.output("losses", copper + fric)
        v.output("efficiency", np.divide(p_out, p_in, out=np.zeros_like(p_in), where=p_in > 0))

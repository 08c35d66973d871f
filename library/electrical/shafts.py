"""Shaft elements for motor-driven loads: a compliant gear coupling and a speed-dependent load.

Two inertias joined rigidly (omega_b = omega_a / n as an algebraic equation) tie two
differential states together: differentiation index 2, rejected by the structural check.
The coupling is therefore compliant: a twist angle with stiffness and damping is its own
state, and the index stays 1. Stiff couplings are fine (BDF is implicit); they only make
the step size follow the torsional mode while it rings.
"""

from __future__ import annotations

import numpy as np

from hitecc.model.component import Component
from hitecc.model.declarations import Equation, Input, Output, Param, Port, Unknown
from hitecc.model.registry import register


def _twist_scale(p):
    return p["torque_nominal"] / p["stiffness"]


@register("shaft-coupling")
class ShaftCoupling(Component):
    """Gearbox with ratio n and mesh efficiency, and a torsionally compliant output shaft.

    Ports: a (input shaft), b (output shaft), both rotational. Ideal kinematics omega_b = omega_a / n.
    Unknown: twist theta [rad] (differential, steady in trim), the wind-up of the output shaft
    between the gear (speed omega_a / n) and b.
    Equations:
        twist:  dtheta/dt = omega_a / n - omega_b
        torque delivered to b:  T_b = k theta + c (omega_a / n - omega_b)
        torque taken from a:    T_a = f T_b / n,   f = (1/eta + eta)/2 + (1/eta - eta)/2 tanh(P / P_eps)
    with P = T_b omega_a / n the power through the mesh: f = 1/eta when a drives b, eta when b
    drives a (smoothed over P_eps, so the law stays C1 through zero power).
    Flows: torque_a = T_a, torque_b = -T_b (torques into the element).
    Linearised torsional mode between inertias J_a on a and J_b on b (eta = 1):
        omega_n^2 = k (J_a n^2 + J_b) / (J_a J_b n^2).
    Parameters: ratio n [-] (> 0), efficiency eta [-] (0 < eta <= 1), stiffness k [N*m/rad] (> 0),
    damping c [N*m*s/rad], power_smoothing P_eps [W], torque_nominal [N*m] (scales only).
    Outputs: torque_a, torque_b [N*m], mesh_loss [W] ((f - 1) P), damping_loss [W], power_b [W] (T_b omega_b).
    """

    ports = {"a": Port("rotational", "input shaft"), "b": Port("rotational", "output shaft")}
    params = {
        "ratio": Param("1", 1.0, (0.0, None), "gear ratio omega_a / omega_b", strictly_positive=True),
        "efficiency": Param("1", 1.0, (0.0, 1.0), "mesh efficiency", strictly_positive=True),
        "stiffness": Param("N*m/rad", bounds=(0.0, None), strictly_positive=True,
                           doc="torsional stiffness of the output shaft"),
        "damping": Param("N*m*s/rad", 0.0, (0.0, None), "torsional damping"),
        "power_smoothing": Param("W", 1.0, (0.0, None), "power width of the efficiency switch",
                                 strictly_positive=True),
        "torque_nominal": Param("N*m", 10.0, (0.0, None), "nominal output torque (scales only)",
                                strictly_positive=True),
    }
    flow_sources = {"torque": ("twist", "a.omega", "b.omega")}
    unknowns = {"twist": Unknown("rad", _twist_scale, differential=True, doc="output shaft wind-up")}
    equations = {"twist": Equation("rad/s", 100.0, "dtheta/dt = omega_a / n - omega_b")}
    outputs = {"torque_a": Output("N*m", "torque_nominal"), "torque_b": Output("N*m", "torque_nominal"),
               "mesh_loss": Output("W", 100.0), "damping_loss": Output("W", 100.0), "power_b": Output("W", 1e3)}

    def evaluate(self, v) -> None:
        n, eta = v["ratio"], v["efficiency"]
        omega_a, omega_b = v.port("a").omega, v.port("b").omega
        slip = omega_a / n - omega_b
        v.residual("twist", v.der("twist") - slip)
        t_b = v["stiffness"] * v["twist"] + v["damping"] * slip
        mesh_power = t_b * omega_a / n
        f = 0.5 * (1.0 / eta + eta) + 0.5 * (1.0 / eta - eta) * np.tanh(mesh_power / v["power_smoothing"])
        t_a = f * t_b / n
        v.flow("a", torque=t_a)
        v.flow("b", torque=-t_b)
        if not v.outputs_wanted:
            return
        v.output("torque_a", t_a)
        v.output("torque_b", t_b)
        v.output("mesh_loss", (f - 1.0) * mesh_power)
        v.output("damping_loss", v["damping"] * slip * slip)
        v.output("power_b", t_b * omega_b)


@register("shaft-load")
class ShaftLoad(Component):
    """Torque load on a shaft: viscous and quadratic drag plus a prescribed torque.

    Port: shaft (rotational). Input: torque T_ext [N*m] (the actuated input; e.g. a pump's
    torque `{from: ...}`). Parameters: viscous c1 [N*m*s/rad], quadratic c2 [N*m*s^2/rad^2].
    Equation (torque taken from the shaft): T = c1 omega + c2 omega |omega| + T_ext (C1 through zero speed).
    Outputs: load_torque [N*m], power [W] (T omega, absorbed).
    """

    ports = {"shaft": Port("rotational")}
    params = {"viscous": Param("N*m*s/rad", 0.0, (0.0, None), "viscous drag coefficient"),
              "quadratic": Param("N*m*s^2/rad^2", 0.0, (0.0, None), "quadratic drag coefficient (fan, pump)")}
    inputs = {"torque": Input("N*m", 0.0, doc="prescribed load torque")}
    actuated = "torque"
    flow_sources = {"torque": ("shaft.omega",)}
    outputs = {"load_torque": Output("N*m", 10.0), "power": Output("W", 1e3)}

    def evaluate(self, v) -> None:
        omega = v.port("shaft").omega
        t = v["viscous"] * omega + v["quadratic"] * omega * np.abs(omega) + v["torque"]
        v.flow("shaft", torque=t)
        v.output("load_torque", t)
        v.output("power", t * omega)

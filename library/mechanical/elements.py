"""Mechanical elements: a force-driven slider with end stops, and shaft nodes.

The slider shows how hard stops work in an index-1 DAE: the stop is an event
(the zero crossing x - x_max), its action resets the velocity to zero and
switches the instance into a `stuck` mode whose equations hold it still, and
a second event releases it when the driving force pulls away.
"""

from __future__ import annotations

import numpy as np

from hitecc.library.mechanical.stops import FREE, stop_action, stop_events
from hitecc.model.component import Component
from hitecc.model.declarations import Equation, Event, Input, Output, Param, Unknown
from hitecc.model.registry import register


@register("slider")
class Slider(Component):
    """A mass on a guide driven by a force input, with viscous damping and end stops.

    No ports (its position is read by other elements through `{from: elements.<name>.x}`).
    Unknowns: x [m], v [m/s] (differential).
    Modes: free, at_max, at_min.
      free:   dx/dt = v;  m dv/dt = F - c v
      stuck:  dx/dt = 0;  dv/dt = 0   (x held at the stop, v reset to 0 by the event)
    Events: hit_max (free: x - x_max rises through 0): x := x_max, v := 0, mode at_max;
            hit_min (free: x_min - x): x := x_min, v := 0, mode at_min;
            release (at_max: -F; at_min: F): mode free.
    Trim: both states are frozen at their initial values by default.
    Parameters: mass [kg] (> 0), damping c [N s/m], x_min, x_max [m].
    Input: force F [N]. Output: force [N] (the applied force, for recording).
    """

    params = {
        "mass": Param("kg", bounds=(0.0, None), strictly_positive=True, doc="moving mass"),
        "damping": Param("N*s/m", 0.0, (0.0, None), "viscous damping coefficient"),
        "x_min": Param("m", 0.0, doc="lower stop"),
        "x_max": Param("m", 1.0, doc="upper stop"),
    }
    inputs = {"force": Input("N", doc="driving force")}
    actuated = "force"
    # A slider has no steady position without a spring: both states freeze in trim by default.
    unknowns = {"x": Unknown("m", 1.0, differential=True, trim="freeze"),
                "v": Unknown("m/s", 1.0, differential=True, trim="freeze")}
    equations = {"kinematics": Equation("m/s", 1.0), "dynamics": Equation("N", 1.0)}
    outputs = {"applied_force": Output("N", 1.0)}
    modes = ("free", "at_max", "at_min")
    events = {"hit_max": Event("reaches the upper stop"), "hit_min": Event("reaches the lower stop"),
              "release": Event("force pulls away from the stop")}

    @classmethod
    def validate(cls, group) -> None:
        bad = np.flatnonzero(group.params["x_max"] <= group.params["x_min"])
        if len(bad):
            raise group.error(int(bad[0]), "x_max must be above x_min", "x_max")

    def evaluate(self, v) -> None:
        free = v.mode == FREE
        force = v["force"]
        vel = v["v"]
        v.residual("kinematics", np.where(free, v.der("x") - vel, v.der("x")))
        v.residual("dynamics", np.where(free, v["mass"] * v.der("v") - force + v["damping"] * vel,
                                        v["mass"] * v.der("v")))
        v.output("applied_force", force)
        stop_events(v, v["x"], v["x_min"], v["x_max"], force)

    def event_action(self, name: str, index: int, state) -> None:
        stop_action(name, index, state, "x", "v", state.param("x_min", index), state.param("x_max", index))


class _ShaftNode(Component):
    kind = "node"
    domain = "rotational"


@register("rotational-junction")
class ShaftJunction(_ShaftNode):
    """Massless shaft node. Unknown: omega [rad/s]. Equation: sum(torque into elements) = 0."""

    unknowns = {"omega": Unknown("rad/s", 100.0)}
    equations = {"torque": Equation("N*m", 10.0)}

    def evaluate(self, v) -> None:
        v.residual("torque", v.inflow("torque"))


@register("rotational-inertia")
class ShaftInertia(_ShaftNode):
    """Rotor inertia. Unknown: omega (differential). Equation: J domega/dt + sum(torque out) = 0.
    Parameters: inertia J [kg*m^2], torque_nominal [N*m] (the balance's scale)."""

    params = {"inertia": Param("kg*m^2", bounds=(0.0, None), strictly_positive=True, doc="polar inertia"),
              "torque_nominal": Param("N*m", 10.0, (0.0, None), "nominal torque (scale of the balance; an engine "
                                      "spool carries thousands of N*m)", strictly_positive=True)}
    unknowns = {"omega": Unknown("rad/s", 100.0, differential=True)}
    equations = {"torque": Equation("N*m", "torque_nominal")}

    def evaluate(self, v) -> None:
        v.residual("torque", v["inertia"] * v.der("omega") + v.inflow("torque"))


@register("rotational-boundary")
class ShaftSpeed(_ShaftNode):
    """Prescribed shaft speed.

    Unknown: omega [rad/s]. Equation: omega = omega_set (it absorbs any torque).
    Input: omega_set (YAML `boundary: {omega: ...}`).
    """

    inputs = {"omega_set": Input("rad/s")}
    boundary_keys = {"omega": "omega_set"}
    balance_equations = ()
    unknowns = {"omega": Unknown("rad/s", 100.0)}
    equations = {"omega_fixed": Equation("rad/s", 100.0)}

    def evaluate(self, v) -> None:
        v.residual("omega_fixed", v["omega"] - v["omega_set"])

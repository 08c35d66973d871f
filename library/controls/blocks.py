"""Continuous control blocks. They join the same Newton system as the
elements (residuals and states of their own) but never live in element
code: they read any variable by path through their inputs and an element
reads their output `u` or `y` through its actuated input.

Limiters are event-switched, not clipped inside Newton: a PI's output is
exactly its limit in the `high`/`low` modes and exactly kp e + I in `free`.
"""

from __future__ import annotations

import numpy as np

from hitecc.model.component import Component
from hitecc.model.declarations import Equation, Event, Input, Output, Param, Unknown
from hitecc.model.registry import register
from hitecc.model.smooth import smooth_max, smooth_min

FREE, HIGH, LOW = 0, 1, 2


def _limit_scale(params) -> np.ndarray:
    """Nominal size of a limited output: its largest finite limit (1 if unlimited)."""
    lo, hi = np.abs(params["out_min"]), np.abs(params["out_max"])
    big = np.maximum(np.where(np.isfinite(lo), lo, 0.0), np.where(np.isfinite(hi), hi, 0.0))
    return np.where(big > 0, big, 1.0)


def _limit_start(params) -> np.ndarray:
    """Starting guess of a limited output: zero moved inside the limits."""
    return np.clip(0.0, params["out_min"], params["out_max"])


class Block(Component):
    kind = "control"
    signal = "y"  # the unknown an actuated element input reads


@register("pi")
class PI(Block):
    """PI controller with output limits and back-calculation anti-windup.

    Inputs: measure, setpoint, kp, ki (any may be constants, schedules or variables).
    Error e = setpoint - measure (use negative gains for reverse action).
    Unknowns: integral I (differential, trimmed steady), u (algebraic; the output).
    Modes and output equation: free u = kp e + I; high u = out_max; low u = out_min.
    Integrator: dI/dt = ki e + (u - (kp e + I)) / tt   (tt: tracking time constant,
    default kp/ki), so a saturated loop has a well-defined steady integral.
    Events: to_high (free: kp e + I - out_max), to_low (free: out_min - kp e - I),
    release (high: out_max - kp e - I; low: kp e + I - out_min).
    Parameters: out_min, out_max, tt [s] (0 = kp/ki).
    """

    signal = "u"
    inputs = {"measure": Input("1"), "setpoint": Input("1"), "kp": Input("1"), "ki": Input("1/s", 0.0)}
    params = {"out_min": Param("1", -np.inf), "out_max": Param("1", np.inf),
              "tt": Param("s", 0.0, (0.0, None), "anti-windup tracking time constant (0: kp/ki)")}
    unknowns = {"I": Unknown("1", _limit_scale, differential=True, init=_limit_start),
                "u": Unknown("1", _limit_scale, init=_limit_start)}
    equations = {"output": Equation("1", _limit_scale), "integrator": Equation("1/s", _limit_scale)}
    outputs = {"error": Output("1", 1.0)}
    modes = ("free", "high", "low")
    events = {"to_high": Event(), "to_low": Event(), "release": Event()}

    def evaluate(self, v) -> None:
        e = v["setpoint"] - v["measure"]
        kp, ki = v["kp"], v["ki"]
        u_raw = kp * e + v["I"]
        lo, hi = v["out_min"], v["out_max"]
        mode = v.mode
        target = np.where(mode == HIGH, hi, np.where(mode == LOW, lo, u_raw))
        u = v["u"]
        v.residual("output", u - target)
        tt = np.where(v["tt"] > 0, v["tt"], np.abs(kp) / np.maximum(np.abs(ki), 1e-300))
        v.residual("integrator", v.der("I") - ki * e - (u - u_raw) / tt)
        v.event("to_high", np.where(mode == FREE, u_raw - hi, -1.0))
        v.event("to_low", np.where(mode == FREE, lo - u_raw, -1.0))
        v.event("release", np.where(mode == HIGH, hi - u_raw, np.where(mode == LOW, u_raw - lo, -1.0)))
        v.output("error", e)

    def event_action(self, name: str, index: int, state) -> None:
        state.mode[index] = {"to_high": HIGH, "to_low": LOW, "release": FREE}[name]



@register("lag")
class Lag(Block):
    """First-order lag (sensor or actuator): tau dy/dt = k u - y.

    Input: u. Unknown: y (differential). Parameters: tau [s] (> 0), gain k.
    """

    inputs = {"u": Input("1")}
    params = {"tau": Param("s", bounds=(0.0, None), strictly_positive=True), "gain": Param("1", 1.0)}
    unknowns = {"y": Unknown("1", 1.0, differential=True)}
    equations = {"lag": Equation("1", 1.0)}

    def evaluate(self, v) -> None:
        v.residual("lag", v["tau"] * v.der("y") - (v["gain"] * v["u"] - v["y"]))


@register("gain")
class Gain(Block):
    """y = k u + offset. Input u; unknown y (algebraic); parameters gain, offset."""

    inputs = {"u": Input("1")}
    params = {"gain": Param("1", 1.0), "offset": Param("1", 0.0)}
    unknowns = {"y": Unknown("1", 1.0)}
    equations = {"gain": Equation("1", 1.0)}

    def evaluate(self, v) -> None:
        v.residual("gain", v["y"] - v["gain"] * v["u"] - v["offset"])


@register("sum")
class Sum(Block):
    """y = w1 u1 + w2 u2 + w3 u3 + w4 u4 (unused inputs default to 0; weights to 1)."""

    inputs = {f"u{i}": Input("1", 0.0) for i in range(1, 5)}
    params = {f"w{i}": Param("1", 1.0) for i in range(1, 5)}
    unknowns = {"y": Unknown("1", 1.0)}
    equations = {"sum": Equation("1", 1.0)}

    def evaluate(self, v) -> None:
        total = sum(v[f"w{i}"] * v[f"u{i}"] for i in range(1, 5))
        v.residual("sum", v["y"] - total)


@register("min-select")
class MinSelect(Block):
    """Smoothed minimum selector: y = (a + b - sqrt((a - b)^2 + w^2)) / 2, w = `width`."""

    inputs = {"a": Input("1"), "b": Input("1")}
    params = {"width": Param("1", 1e-6, (0.0, None), "smoothing width (same unit as the inputs)")}
    unknowns = {"y": Unknown("1", 1.0)}
    equations = {"select": Equation("1", 1.0)}

    def evaluate(self, v) -> None:
        v.residual("select", v["y"] - smooth_min(v["a"], v["b"], v["width"]))


@register("max-select")
class MaxSelect(Block):
    """Smoothed maximum selector: y = (a + b + sqrt((a - b)^2 + w^2)) / 2."""

    inputs = {"a": Input("1"), "b": Input("1")}
    params = {"width": Param("1", 1e-6, (0.0, None), "smoothing width (same unit as the inputs)")}
    unknowns = {"y": Unknown("1", 1.0)}
    equations = {"select": Equation("1", 1.0)}

    def evaluate(self, v) -> None:
        v.residual("select", v["y"] - smooth_max(v["a"], v["b"], v["width"]))


@register("rate-limiter")
class RateLimiter(Block):
    """Smooth rate limiter: dy/dt = r tanh((u - y) / (tau r)).

    Follows u with time constant tau for small errors, at most rate r for large ones.
    Input u; unknown y (differential); parameters rate r [1/s] (> 0), tau [s] (> 0).
    """

    inputs = {"u": Input("1")}
    params = {"rate": Param("1/s", bounds=(0.0, None), strictly_positive=True),
              "tau": Param("s", 0.01, (0.0, None), strictly_positive=True)}
    unknowns = {"y": Unknown("1", 1.0, differential=True)}
    equations = {"rate": Equation("1/s", 1.0)}

    def evaluate(self, v) -> None:
        r = v["rate"]
        v.residual("rate", v.der("y") - r * np.tanh((v["u"] - v["y"]) / (v["tau"] * r)))

"""Continuous control blocks. They join the same Newton system as the
elements (residuals and states of their own) but never live in element
code: they read any variable by path through their inputs and an element
reads their output `u` or `y` through its actuated input.

Limiters are event-switched, not clipped inside Newton: a PI's output is
exactly its limit in the `high`/`low` modes and exactly kp e + I in `free`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from hitecc.assembly.schedules import Schedule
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


HYSTERESIS = 1e-4  # of the output range: a free PI saturates this far beyond a limit


@register("pi")
class PI(Block):
    """PI controller with output limits and back-calculation anti-windup.

    Inputs: measure, setpoint, kp, ki, track (any may be constants, schedules or variables).
    Error e = setpoint - measure (use negative gains for reverse action).
    Unknowns: integral I (differential, trimmed steady), u (algebraic; the output).
    Modes and output equation: free u = kp e + I; high u = out_max; low u = out_min.
    Integrator: dI/dt = ki e + (u_a - (kp e + I)) / tt   (tt: tracking time constant,
    default kp/ki, 1 s if kp = 0), so a saturated loop has a well-defined steady integral;
    u_a is the output actually applied: u itself, or the input `track` (external-feedback
    anti-windup: behind a min/max selector, give each loop the selector's output, and a loop
    that is not selected follows it, u -> u_a + tt ki e, taking over without a bump).
    Events: to_high (free: kp e + I - out_max - b), to_low (free: out_min - kp e - I - b),
    release (high: out_max - kp e - I; low: kp e + I - out_min), with the hysteresis
    b = 1e-4 (out_max - out_min) (0 for an unbounded output) so a loop held at a limit does not chatter.
    Parameters: out_min, out_max, tt [s] (0 = kp/ki).
    """

    signal = "u"
    inputs = {"measure": Input("1"), "setpoint": Input("1"), "kp": Input("1"), "ki": Input("1/s", 0.0),
              "track": Input("1", np.nan, doc="the output actually applied, for external-feedback anti-windup "
                                              "behind a selector (default: the block's own output)")}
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
        free = not mode.any()  # every loop free (FREE = 0), the usual case: no mode selection to do
        target = u_raw if free else np.where(mode == HIGH, hi, np.where(mode == LOW, lo, u_raw))
        u = v["u"]
        v.residual("output", u - target)
        tt = self._tracking_time(v, kp, ki)
        track = v["track"]
        applied = np.where(np.isnan(track), u, track)
        v.residual("integrator", v.der("I") - ki * e - (applied - u_raw) / tt)
        v.output("error", e)
        if v.ctx.events is None:  # an evaluation that keeps no event values (a Jacobian column, recording)
            return
        band = self._band(v, lo, hi)
        if free:  # the same numbers as the general expressions below with every mode FREE
            v.event("to_high", u_raw - hi - band)
            v.event("to_low", lo - u_raw - band)
            v.event("release", np.full(v.n, -1.0))
            return
        v.event("to_high", np.where(mode == FREE, u_raw - hi - band, -1.0))
        v.event("to_low", np.where(mode == FREE, lo - u_raw - band, -1.0))
        v.event("release", np.where(mode == HIGH, hi - u_raw, np.where(mode == LOW, u_raw - lo, -1.0)))

    @staticmethod
    def _tracking_time(v, kp, ki) -> np.ndarray:
        """tt: the parameter, else kp/ki (1 s if kp = 0). Gains are mostly constants: with the
        parameters fixed the last value is kept per group, keyed on the exact bytes of kp and ki."""
        key = (kp.tobytes(), ki.tobytes())
        memo = v.group.cache.get("tracking_time")
        if memo is not None and memo[0] == key:
            return memo[1]
        ratio = np.abs(kp) / np.maximum(np.abs(ki), 1e-300)
        tt = np.where(v["tt"] > 0, v["tt"], np.where(ratio > 0, ratio, 1.0))  # 1 s if kp = 0
        if v.params_fixed:
            v.group.cache["tracking_time"] = (key, tt)
        return tt

    @staticmethod
    def _band(v, lo, hi) -> np.ndarray:
        """The events' hysteresis. A small one (HYSTERESIS of the output range) between saturating and
        releasing: with the error hovering at zero next to a limit (a valve asked for zero flow) the
        two events would otherwise fire back and forth at one instant. From the parameters alone."""
        band = v.group.cache.get("hysteresis_band")
        if band is None:
            band = np.where(np.isfinite(hi - lo), HYSTERESIS * (hi - lo), 0.0)
            if v.params_fixed:
                v.group.cache["hysteresis_band"] = band
        return band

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


def _padded_axis(rows: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Stack per-instance axes of different lengths; pad each by continuing its last spacing."""
    width = max(len(r) for r in rows)
    out = np.empty((len(rows), width))
    lengths = np.array([len(r) for r in rows])
    for i, r in enumerate(rows):
        out[i, :len(r)] = r
        step = (r[-1] - r[-2]) if len(r) > 1 else 1.0
        out[i, len(r):] = r[-1] + step * np.arange(1, width - len(r) + 1)
    return out, lengths


def _interval(axis: np.ndarray, lengths: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Index k of the interval [axis[k], axis[k+1]] holding q (clamped to the table)."""
    k = (axis <= q[:, None]).sum(axis=1) - 1
    return np.clip(k, 0, np.maximum(lengths - 2, 0))


MAX_BREAKPOINTS = 64  # of a linear table-1d, whose interval is its mode
TABLE_HYSTERESIS = 1e-9  # of the table's x span: a linear table changes interval this far past a breakpoint


class _ModeConstants(NamedTuple):
    """A linear table's constants at its modes (Table1D._mode_constants): the segment x0, y0,
    dy = y1 - y0, dx = x1 - x0 of each interval; clamped (below, values[0], above, values[-1]) where
    an instance is outside x, None if none is; the breakpoints x[m] and x[m-1] the events watch, the
    hysteresis band, and which instances have an up and a down event."""

    x0: np.ndarray
    y0: np.ndarray
    dy: np.ndarray
    dx: np.ndarray
    clamped: tuple | None
    x_up: np.ndarray
    x_down: np.ndarray
    band: np.ndarray
    has_up: np.ndarray
    has_down: np.ndarray


def _breakpoints_at_or_below(x: np.ndarray, u: float) -> int:
    return int(np.searchsorted(x, u, side="right"))


@register("table-1d")
class Table1D(Block):
    """One-dimensional lookup table y = f(u) (a schedule: set point vs Mach, gain vs speed).

    Input: u. Unknown: y (algebraic). Parameters: x (breakpoints, strictly increasing),
    values (same length), interpolation "pchip" (monotone cubic Hermite, C1: the default,
    so Newton sees a smooth law) or "linear"; clamped to the end values outside x.
    Equation: y - f(u) = 0.
    A linear table is piecewise linear: its kinks at the breakpoints are switched by events (the
    core's rule for non-smooth laws), so neither Newton nor the integrator's error test ever sees
    one. Its mode is the interval m, the number of breakpoints at or below u (0: below x[0], clamped
    to values[0]; len(x): above x[-1], clamped to values[-1]; else the segment x[m-1]..x[m], extended
    linearly beyond its ends within the mode). Events: up (u - x[m] - b, m < len(x)) and down
    (x[m-1] - u - b, m > 0), b = 1e-9 of the x span (a hysteresis: u resting on a breakpoint does not
    chatter); at an event the table moves to the interval that holds u. At most 64 breakpoints
    (linear); a pchip table has one mode and no events.
    """

    inputs = {"u": Input("1")}
    params = {"x": Param("1", vector=True, doc="breakpoints (strictly increasing)"),
              "values": Param("1", vector=True, doc="table values at the breakpoints"),
              "interpolation": Param(choices=("pchip", "linear"), default="pchip")}
    unknowns = {"y": Unknown("1", 1.0)}
    equations = {"table": Equation("1", 1.0)}
    modes = tuple(f"interval {m}" for m in range(MAX_BREAKPOINTS + 1))
    events = {"up": Event(), "down": Event()}
    events_read_inputs = True  # u and the interval alone

    @classmethod
    def validate(cls, group) -> None:
        for i in range(group.n):
            x, values = group.params["x"][i], group.params["values"][i]
            if len(x) != len(values) or len(x) < 2:
                raise group.error(i, f"x has {len(x)} entries and values {len(values)}", "values",
                                  allowed="equally long lists of at least 2 entries")
            if np.any(np.diff(x) <= 0):
                raise group.error(i, "x must increase strictly", "x")
            if group.params["interpolation"][i] == "linear" and len(x) > MAX_BREAKPOINTS:
                raise group.error(i, f"a linear table has at most {MAX_BREAKPOINTS} breakpoints, got {len(x)}",
                                  "x", allowed="pchip interpolation, or a coarser table")

    def _tables(self, group):
        tables = group.cache.get("table")
        if tables is None:
            from scipy.interpolate import PchipInterpolator

            xs, lengths = _padded_axis(list(group.params["x"]))
            ys = np.empty_like(xs)
            slopes = np.zeros_like(xs)
            for i, (x, values) in enumerate(zip(group.params["x"], group.params["values"], strict=True)):
                ys[i, :len(x)] = values
                ys[i, len(x):] = values[-1]
                if group.params["interpolation"][i] == "pchip":  # a linear table uses no slopes
                    if len(x) > 2:
                        slopes[i, :len(x)] = PchipInterpolator(x, values).derivative()(x)
                    else:  # two points: the straight line (pchip of two points)
                        slopes[i, :len(x)] = (values[1] - values[0]) / (x[1] - x[0])
            linear = group.params["interpolation"] == "linear"
            tables = group.cache["table"] = (xs, ys, slopes, lengths, linear)
        return tables

    def evaluate(self, v) -> None:
        xs, ys, slopes, lengths, linear = self._tables(v.group)
        u = v["u"]
        if linear.all():
            law = self._linear_in_mode(v, xs, ys, lengths, linear, u)
        elif not linear.any():
            law = self._pchip(v, xs, ys, slopes, lengths, u)
        else:
            law = np.where(linear, self._linear_in_mode(v, xs, ys, lengths, linear, u),
                           self._pchip(v, xs, ys, slopes, lengths, u))
        v.residual("table", v["y"] - law)
        if v.ctx.events is None or not linear.any():
            return
        c = self._mode_constants(v, xs, ys, lengths, linear)
        v.event("up", np.where(c.has_up, u - c.x_up - c.band, -1.0))
        v.event("down", np.where(c.has_down, c.x_down - u - c.band, -1.0))
        v.group.cache["table_u"] = np.array(u, dtype=float)  # where the next event action finds u

    @staticmethod
    def _mode_constants(v, xs, ys, lengths, linear) -> _ModeConstants:
        """What the linear law and the events take from the tables at the current modes (intervals), a
        function of the modes and the parameters only: with the parameters fixed, kept per group for
        the last modes (their exact bytes), which change only at events."""
        m = v.mode
        key = m.tobytes()
        memo = v.group.cache.get("mode_constants")
        if memo is not None and memo[0] == key:
            return memo[1]
        rows = np.arange(v.n)
        k = np.clip(m - 1, 0, lengths - 2)  # the segment x[k]..x[k+1] of an inner interval
        x0, x1 = xs[rows, k], xs[rows, k + 1]
        y0, y1 = ys[rows, k], ys[rows, k + 1]
        below, above = m <= 0, m >= lengths
        clamped = (below, ys[rows, 0], above, ys[rows, lengths - 1]) if (below | above).any() else None
        found = _ModeConstants(x0, y0, y1 - y0, x1 - x0, clamped, xs[rows, np.minimum(m, lengths - 1)],
                               xs[rows, np.maximum(m - 1, 0)], TABLE_HYSTERESIS * (xs[rows, lengths - 1] - xs[rows, 0]),
                               linear & (m < lengths), linear & (m > 0))
        if v.params_fixed:
            v.group.cache["mode_constants"] = (key, found)
        return found

    @staticmethod
    def _pchip(v, xs, ys, slopes, lengths, u) -> np.ndarray:
        """The cubic Hermite law at u, clamped to the end values outside x (C1 inside)."""
        rows = np.arange(v.n)
        u = np.clip(u, xs[rows, 0], xs[rows, lengths - 1])
        k = _interval(xs, lengths, u)
        x0, x1 = xs[rows, k], xs[rows, k + 1]
        y0, y1 = ys[rows, k], ys[rows, k + 1]
        h = x1 - x0
        s = (u - x0) / h
        d0, d1 = slopes[rows, k] * h, slopes[rows, k + 1] * h
        return (y0 * (2 * s**3 - 3 * s**2 + 1) + d0 * (s**3 - 2 * s**2 + s)
                + y1 * (-2 * s**3 + 3 * s**2) + d1 * (s**3 - s**2))

    @staticmethod
    def _linear_in_mode(v, xs, ys, lengths, linear, u) -> np.ndarray:
        """The linear law of each instance's interval (its mode), extended linearly beyond the interval."""
        c = Table1D._mode_constants(v, xs, ys, lengths, linear)
        inner = c.y0 + c.dy * (u - c.x0) / c.dx
        if c.clamped is None:  # every instance inside the table
            return inner
        below, y_first, above, y_last = c.clamped
        return np.where(below, y_first, np.where(above, y_last, inner))

    def event_action(self, name: str, index: int, state) -> None:
        """Move to the interval holding u (as the last event evaluation saw it), at least one interval
        in the event's direction."""
        x = np.asarray(state.param("x", index), dtype=float)
        step = 1 if name == "up" else -1
        m = int(state.mode[index]) + step
        last = state.group.cache.get("table_u")
        if last is not None:
            found = _breakpoints_at_or_below(x, float(last[index]))
            if (found - m) * step >= 0:  # the cached u lies at or beyond the neighbouring interval
                m = found
        state.mode[index] = min(max(m, 0), len(x))

    def initial_values(self, v, init: dict) -> None:
        """The interval of a constant u (a variable u starts in the first and the trim settles it)."""
        spec = v.group.specs[v.instance]
        x = np.asarray(v.param("x"), dtype=float)
        ref = spec.inputs.get("u")
        start = 1
        if ref is not None and ref.kind == "const":
            start = _breakpoints_at_or_below(x, float(ref.value))
        elif ref is not None and ref.kind == "schedule":
            start = _breakpoints_at_or_below(x, Schedule(v.layout.network.schedules[ref.name])(0.0))
        v.group.mode[v.instance] = start
        for key, value in init.items():
            v.set_initial(key, value)


@register("table-2d")
class Table2D(Block):
    """Two-dimensional lookup table y = f(u1, u2), bilinear on a rectangular grid.

    Inputs: u1 (rows), u2 (columns). Unknown: y. Parameters: x1 (n1 increasing
    breakpoints), x2 (n2 increasing breakpoints), values (n1*n2 entries, row-major:
    values[i*n2 + j] = f(x1[i], x2[j])). Clamped outside the grid.
    Equation: y - f(u1, u2) = 0. (Bilinear is continuous but not C1 across grid
    lines; keep schedules smooth or use a fine grid.)
    """

    inputs = {"u1": Input("1"), "u2": Input("1")}
    params = {"x1": Param("1", vector=True), "x2": Param("1", vector=True),
              "values": Param("1", vector=True, doc="row-major grid values")}
    unknowns = {"y": Unknown("1", 1.0)}
    equations = {"table": Equation("1", 1.0)}

    @classmethod
    def validate(cls, group) -> None:
        for i in range(group.n):
            x1, x2, values = (group.params[k][i] for k in ("x1", "x2", "values"))
            if len(values) != len(x1) * len(x2) or len(x1) < 2 or len(x2) < 2:
                raise group.error(i, f"values needs len(x1)*len(x2) = {len(x1) * len(x2)} entries, "
                                     f"got {len(values)}", "values")
            for name, x in (("x1", x1), ("x2", x2)):
                if np.any(np.diff(x) <= 0):
                    raise group.error(i, f"{name} must increase strictly", name)

    def _grid(self, group):
        grid = group.cache.get("grid")
        if grid is None:
            a1, n1 = _padded_axis(list(group.params["x1"]))
            a2, n2 = _padded_axis(list(group.params["x2"]))
            z = np.zeros((group.n, a1.shape[1], a2.shape[1]))
            for i in range(group.n):
                z[i, :n1[i], :n2[i]] = np.asarray(group.params["values"][i]).reshape(n1[i], n2[i])
            grid = group.cache["grid"] = (a1, n1, a2, n2, z)
        return grid

    def evaluate(self, v) -> None:
        a1, n1, a2, n2, z = self._grid(v.group)
        rows = np.arange(v.n)
        u1 = np.clip(v["u1"], a1[rows, 0], a1[rows, n1 - 1])
        u2 = np.clip(v["u2"], a2[rows, 0], a2[rows, n2 - 1])
        i = _interval(a1, n1, u1)
        j = _interval(a2, n2, u2)
        s = (u1 - a1[rows, i]) / (a1[rows, i + 1] - a1[rows, i])
        r = (u2 - a2[rows, j]) / (a2[rows, j + 1] - a2[rows, j])
        f = ((1 - s) * (1 - r) * z[rows, i, j] + s * (1 - r) * z[rows, i + 1, j]
             + (1 - s) * r * z[rows, i, j + 1] + s * r * z[rows, i + 1, j + 1])
        v.residual("table", v["y"] - f)


@register("product")
class Product(Block):
    """y = u1 * u2 (gating a signal by a mode index, scaling by a scheduled gain).

    Inputs: u1, u2. Unknown: y (algebraic). Equation: y - u1 u2 = 0.
    """

    inputs = {"u1": Input("1"), "u2": Input("1")}
    unknowns = {"y": Unknown("1", 1.0)}
    equations = {"product": Equation("1", 1.0)}

    def evaluate(self, v) -> None:
        v.residual("product", v["y"] - v["u1"] * v["u2"])

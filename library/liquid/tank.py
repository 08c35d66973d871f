"""Fuel tank node: a vertical-walled tank with a free surface under a pressurant.

The node's unknowns stay the liquid domain's (p, h), p being the pressure at the outlet
in the tank bottom. The hydrostatic relation p = p_u + rho g L ties the liquid mass to p
without density: m = rho A L = A (p - p_u) / g. So the mass balance is a balance on p,
and the liquid's density only decides how a given mass stands (its level and volume).
"""

from __future__ import annotations

import numpy as np

from hitecc.errors import InputError
from hitecc.library.liquid.elements import G0
from hitecc.library.liquid.fluids import fluid
from hitecc.library.liquid.nodes import _liquid_outputs, _LiquidNode, enthalpy_scale
from hitecc.model.declarations import Equation, Input, Output, Param, Unknown
from hitecc.model.registry import register
from hitecc.model.smooth import smooth_max

# The energy balance multiplies dh/dt by the mass; a floor of this fraction of a full tank's
# water-equivalent mass keeps it solvable as the tank runs dry (no effect above that mass).
MASS_FLOOR = 1e-9
RATE_STEP = 1e-7  # finite-difference step for the ullage schedule's rate, s per s of time (>= 1 s)


def _breakpoints(group, layout) -> np.ndarray:
    """Each schedule instance's breakpoints (kinks, jumps), padded with +inf: computed once."""
    table = group.cache.get("ullage_breakpoints")
    if table is None:
        slot = group.inputs["p_ullage"]
        rows = [layout.schedules[k].breakpoints() for k in slot.sched_id]
        width = max([len(b) for b in rows] + [1])
        table = np.full((len(rows), width), np.inf)
        for i, b in enumerate(rows):
            table[i, :len(b)] = b
        group.cache["ullage_breakpoints"] = table
    return table


def ullage_rate(v) -> np.ndarray:
    """d p_u / dt of every instance: zero for constants and modes, a one-sided difference of schedules.

    Backward by default, because the integrator lands on a schedule's breakpoints from the left: a
    step that ends at a ramp's end sees the ramp's slope, one that ends at its start sees zero. Just
    after a breakpoint (the integrator's first steps after its restart there) the difference is
    forward, so it never spans a kink.
    """
    rate = np.zeros(v.n)
    slot = v.group.inputs["p_ullage"]
    if len(slot.sched_inst):
        layout, t = v.ctx.layout, v.t
        dt = RATE_STEP * max(1.0, abs(t))
        now = v.ctx.schedule_values[slot.sched_id]
        bps = _breakpoints(v.group, layout)
        forward = np.any((bps > t - dt) & (bps < t), axis=1)
        back = (now - layout.evaluate_schedules(t - dt)[slot.sched_id]) / dt
        if np.any(forward):
            ahead = (layout.evaluate_schedules(t + dt)[slot.sched_id] - now) / dt
            back = np.where(forward, ahead, back)
        rate[slot.sched_inst] = back
    return rate


def _mass_scale(params):
    return G0 / params["area"]


def _energy_scale(params):
    return 1e5 / (1000.0 * params["area"] * params["height"])


@register("liquid-tank")
class LiquidTank(_LiquidNode):
    """Vented or pressurised tank with a free surface; outlet (the node) at the bottom.

    YAML: `model: liquid-tank`, `storage: {area, height, initial_level}`, and the ullage
    (gas space) pressure as `boundary: {p: ...}` (a constant or a schedule; default 1 atm,
    a vented tank). All element ports connect at the bottom outlet.
    Unknowns: p [Pa] (outlet pressure), h [J/kg] (well-mixed liquid), both differential;
    `trim: freeze` by default (a draining tank has no steady state).
    Relations: m = A (p - p_u) / g (hydrostatics, p = p_u + rho g L), L = m / (rho A), V = m / rho.
    Equations:
      mass    dp/dt - dp_u/dt + (g / A) sum(m_dot out) = 0;
      energy  dh/dt + (sum(H_dot out) - h sum(m_dot out) - V dp_u/dt) / m = 0,
              i.e. d(m h)/dt = sum(H_dot in) + V dp_u/dt: the stored energy m h - p_u V counts
              the liquid's internal and potential energy, referred to the outlet, and the
              pressurant's work p_u dV/dt; with a constant ullage pressure m h changes only by
              the enthalpy flows. (The m dividing has a floor of 1e-9 of the full tank's
              water-equivalent mass, so an empty tank stays solvable.)
    Both balances are written per unit of storage (rates of p and h) so the BDF iteration matrix
    keeps coefficients of order 1/step on the tank's columns rather than m/step.
    dp_u/dt: zero for a constant, a one-sided difference for a schedule (never across a breakpoint);
    a step in p_u is a jump the mass balance does not see (use a ramp), and a `{from: ...}` variable
    is not allowed.
    Parameters: area A [m^2], height [m] (scales), initial_level L0 [m] (sets the initial
    p = p_u(0) + rho g L0; `init:` takes T or h, not p), fluid.
    Outputs: T [K], rho [kg/m^3], level [m], mass [kg], volume [m^3] (liquid volume), ullage_pressure [Pa].
    """

    params = {
        **_LiquidNode.params,
        "area": Param("m^2", bounds=(0.0, None), strictly_positive=True, doc="tank cross-section"),
        "height": Param("m", bounds=(0.0, None), strictly_positive=True, doc="tank height (scales the level)"),
        "initial_level": Param("m", bounds=(0.0, None), doc="liquid level at the start"),
    }
    inputs = {"p_ullage": Input("Pa", 101325.0, (0.0, None), "ullage (pressurant) pressure above the liquid")}
    boundary_keys = {"p": "p_ullage"}
    reads_time = True  # ullage_rate differences the schedules about v.t
    carried = {"h": "energy"}
    balance_sources = {"mass": ("m_dot",), "energy": ("H_dot", "m_dot")}
    unknowns = {"p": Unknown("Pa", 1e5, differential=True, trim="freeze"),
                "h": Unknown("J/kg", enthalpy_scale, differential=True, trim="freeze")}
    # nominal magnitudes: 1 kg/s and 1e5 W (the liquid-volume's) in the per-storage forms
    equations = {"mass": Equation("Pa/s", _mass_scale), "energy": Equation("W/kg", _energy_scale)}
    outputs = {**_liquid_outputs(), "level": Output("m", 1.0), "mass": Output("kg", 1e3),
               "volume": Output("m^3", 1.0), "ullage_pressure": Output("Pa", 1e5)}

    @classmethod
    def validate(cls, group) -> None:
        super().validate(group)
        for i, spec in enumerate(group.specs):
            ref = spec.inputs.get("p_ullage")
            if ref is not None and ref.kind == "variable":
                raise group.error(i, "the ullage pressure of a tank must be a constant or a schedule "
                                  "(its rate enters the mass balance)")
        bad = np.flatnonzero(group.params["initial_level"] > group.params["height"])
        if len(bad):
            raise group.error(int(bad[0]), "initial_level is above the tank height", "initial_level",
                              allowed="0 <= initial_level <= height")

    def evaluate(self, v) -> None:
        area, p_u, rate = v["area"], v["p_ullage"], ullage_rate(v)
        mass = area * (v["p"] - p_u) / G0
        rho = v.prop("rho")
        m_out = v.inflow("m_dot")
        floor = MASS_FLOOR * 1000.0 * area * v["height"]
        # smooth floor, never below f (an iterate with negative mass stays finite): m + O(f^2 / m) for m >> f
        m_eff = smooth_max(mass, floor, floor)
        volume = mass / rho
        v.residual("mass", v.der("p") - rate + G0 / area * m_out)
        v.residual("energy", v.der("h") + (v.inflow("H_dot") - v["h"] * m_out - volume * rate) / m_eff)
        v.output("level", volume / area)
        v.output("mass", mass)
        v.output("volume", volume)
        v.output("ullage_pressure", p_u)

    def initial_values(self, v, init: dict) -> None:
        spec = v.group.specs[v.instance]
        if "p" in spec.init:
            raise InputError(f"{spec.path} (liquid-tank): the tank pressure follows from initial_level and "
                             "the ullage pressure; do not give init p", spec.location,
                             allowed="init: {T: ...} or {h: ...}; storage: {initial_level: ...}")
        model = fluid(v.group.params["fluid"][v.instance])
        p_u = self._ullage_at_start(v, spec)
        if "h" in init:
            h = float(init["h"])
        elif "T" in init:
            h = float(model.h_from_T(p_u, init["T"]))
        else:
            h = v.get("h")
        level = v.param("initial_level")
        p = p_u
        for _ in range(4):  # rho depends weakly on p: a few fixed-point passes converge to round-off
            rho = float(model.properties(np.array([p]), np.array([h]))["rho"][0])
            p = p_u + rho * G0 * level
        v.set_initial("p", p)
        v.set_initial("h", h)

    @staticmethod
    def _ullage_at_start(v, spec) -> float:
        ref = spec.inputs.get("p_ullage")
        if ref is None:
            return float(LiquidTank.inputs["p_ullage"].default)
        if ref.kind == "const":
            return float(ref.value)
        if ref.kind == "schedule":
            return float(v.layout.schedules[v.layout.schedule_ids[ref.name]](0.0))
        return float(LiquidTank.inputs["p_ullage"].default)

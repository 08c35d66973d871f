"""Map-based compressor (and fan) and turbine on a shaft.

Corrected quantities use the sea-level standard day (P_STD = 101325 Pa, T_STD = 288.15 K) at the
element inlet: theta = Tt_a/T_STD, delta = Pt_a/P_STD, corrected flow W sqrt(theta)/delta; the
relative corrected speed is (omega/sqrt(theta)) / (design_speed/sqrt(design_Tt/T_STD)), 1 at the
design point. Maps are scaled to the design values in closed form (docs/maps.md, pyCycle's
MapScalars), so the scaled map passes exactly through (1, design_flow, design_PR, design_eff).
Shaft torque is power omega/(omega^2 + omega_eps^2) (omega_eps = 1e-3 design_speed): power/omega
away from rest, zero and C1 at zero speed. A compressor with `sub_idle: true` runs below its map's lowest
speed line on the map's sub-idle extension (library/maps/subidle.py), in enthalpy-rise and torque form:
there the torque is finite at zero speed (docs/engine.md, "Sub-idle compressor"). A turbine with
`sub_idle: true` likewise runs below its lowest speed line on library/maps/subidle_turbine.py: an
equivalent nozzle for the flow and the blade-speed-ratio work law in enthalpy-drop / torque form
(docs/engine.md, "Sub-idle turbine").
"""

from __future__ import annotations

import numpy as np

from hitecc.library.engine.gas import P_STD, T_STD, by_section
from hitecc.library.engine.mapped import (
    evaluate_maps,
    evaluate_sub_idle,
    scaled_maps,
    sub_idle_extensions,
    sub_idle_extensions_of,
)
from hitecc.library.engine.transport import FLOW_EPS, carried_fuel, work_transfer
from hitecc.library.gas.thermo.memo import Memo
from hitecc.library.maps.subidle_turbine import TurbineSubIdleExtension
from hitecc.model.component import Component
from hitecc.model.declarations import Equation, Output, Param, Port, Unknown
from hitecc.model.registry import register
from hitecc.model.smooth import upwind_weights

SPEED_EPS = 1e-3  # fraction of the design speed below which torque fades to zero

MAP_PARAMS = {
    "map": Param(file=True, doc="performance map: a library name (docs/maps.md) or a map file"),
    "design_flow": Param("kg/s", bounds=(0.0, None), strictly_positive=True,
                         doc="corrected flow at the design point"),
    "design_PR": Param("1", bounds=(1.0, None), strictly_positive=True, doc="pressure ratio at the design point"),
    "design_eff": Param("1", bounds=(0.0, 1.0), strictly_positive=True, doc="isentropic efficiency at design"),
    "design_speed": Param("rad/s", bounds=(0.0, None), strictly_positive=True,
                          doc="mechanical shaft speed at the design point"),
    "design_Tt": Param("K", 288.15, (0.0, None), "inlet total temperature at the design point",
                       strictly_positive=True),
    "map_speed": Param("1", 0.0, (0.0, None), "map speed the design point sits at (0: the file's design point)"),
    "map_line": Param("1", 0.0, (0.0, None), "map line (R-line / PR) of the design point (0: the file's)"),
}

SUB_IDLE_PARAMS = {
    "sub_idle": Param(choices=("false", "true"), default="false",
                      doc="below the map's lowest speed line run on its sub-idle extension (docs/maps.md)"),
    "zero_speed_loss": Param("1", 0.05, (0.0, None), "sub-idle: ln(1/PR) at zero speed at the lowest speed "
                             "line's largest corrected flow (an assumption unless known)", strictly_positive=True),
    "sub_idle_blend": Param("1", 0.1, (0.0, 0.5), "sub-idle: width of the C1 blend band below the lowest speed "
                            "line, as a fraction of its speed", strictly_positive=True),
}


TURBINE_SUB_IDLE_PARAMS = {
    "sub_idle": SUB_IDLE_PARAMS["sub_idle"],
    "sub_idle_blend": SUB_IDLE_PARAMS["sub_idle_blend"],
    "choke_PR": Param("1", 0.0, (0.0, None), "sub-idle: expansion ratio at which the equivalent nozzle of the "
                      "locked turbine chokes (0: where the map's lowest speed line reaches its largest flow)"),
}


def corrected(v, pa) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(relative corrected speed, theta, sqrt(theta), delta) at the inlet."""
    theta = pa.Tt / T_STD
    root_theta = np.sqrt(theta)
    n_design = v["design_speed"] / np.sqrt(v["design_Tt"] / T_STD)
    return v.port("shaft").omega / root_theta / n_design, theta, root_theta, pa.Pt / P_STD


def shaft_torque(v, power: np.ndarray) -> np.ndarray:
    omega = v.port("shaft").omega
    eps = SPEED_EPS * v["design_speed"]
    return power * omega / (omega * omega + eps * eps)


_isentropic_memo = Memo(64)


def _isentropic_h(gas, T1, p1, pr, far):
    """h(T2, far), s(T2, pr p1) = s(T1, p1). A frozen gas's T2 depends on (T1, pr, far) only, so it is
    evaluated at p1 = 1 (same T2 to round-off, a function of those three alone) and memoised on their
    exact bytes (as library/gas/thermo/memo.py): a finite-difference column that moves a pressure or the
    flow, but not the map's pressure ratio, reuses it (identical numbers). The equilibrium gas needs
    the pressures themselves."""
    if gas.needs_pressure:
        p2 = pr * p1
        return gas.h(gas.isentropic_T(T1, p1, p2, far), far, p2)
    key = (gas, T1.tobytes() + pr.tobytes() + far.tobytes())  # exact: 1-d arrays of one length
    h = _isentropic_memo.get(key)
    if h is None:
        h = np.asarray(gas.h(gas.isentropic_T(T1, 1.0, pr, far), far), dtype=float)
        h.flags.writeable = False
        _isentropic_memo.put(key, h)
    return h


def isentropic_h(v, port: str, T1, p1, pr, far) -> np.ndarray:
    """h at the end of the isentropic change from (T1, p1) to pr p1 in the gas of `port`'s node."""
    return by_section(v, port, _isentropic_h, v.n, T1, p1, pr, far)


def flow_through(v, m: np.ndarray, dh: np.ndarray) -> None:
    """Port flows of a turbomachine: m_dot through, enthalpy gaining dh per kg, composition carried."""
    m_eps = FLOW_EPS * v["design_flow"]
    weights = upwind_weights(m, m_eps)
    H_a, H_b = work_transfer(v, m, dh, m_eps, weights=weights)
    m_fuel = carried_fuel(v, m, m_eps, weights=weights)
    v.flow("a", m_dot=m, H_dot=H_a, m_fuel=m_fuel)
    v.flow("b", m_dot=-m, H_dot=-H_b, m_fuel=-m_fuel)


def _far(port) -> np.ndarray:
    return np.maximum(port.far, 0.0)


class _MappedMachine(Component):
    """What a compressor and a turbine share: a map of `map_kind` read at the inlet's corrected speed
    and the line unknown `line_name`, the flow equation m_dot = flow delta/sqrt(theta), and the outputs
    common to both."""

    map_kind = ""
    line_name = ""

    @classmethod
    def validate(cls, group) -> None:
        scaled_maps(group, cls.map_kind)

    def sub_idle_point(self, v, extension):
        """(port a, corrected speed, theta, sqrt(theta), delta, map values, extension values, m_dot) of an
        evaluation with the sub-idle extension: `extension` is evaluate_sub_idle or evaluate_turbine_sub_idle."""
        pa = v.port("a")
        speed, theta, root_theta, delta = corrected(v, pa)
        line = v[self.line_name]
        at = evaluate_maps(v.group, self.map_kind, speed, line, params_fixed=v.params_fixed)
        sub = extension(v.group, speed, line, at, params_fixed=v.params_fixed)
        return pa, speed, theta, root_theta, delta, at, sub, v["m_dot"]

    def operating_point(self, v):
        """(inlet port, relative corrected speed, sqrt(theta), delta, map values, m_dot); writes the flow
        residual."""
        pa = v.port("a")
        speed, _, root_theta, delta = corrected(v, pa)
        at = evaluate_maps(v.group, self.map_kind, speed, v[self.line_name], params_fixed=v.params_fixed)
        m = v["m_dot"]
        v.residual("flow", m - at["flow"] * delta / root_theta)
        return pa, speed, root_theta, delta, at, m

    @staticmethod
    def common_outputs(v, at, power, torque) -> None:
        v.output("PR", at["PR"])
        v.output("eff", at["eff"])
        v.output("power", power)
        v.output("torque", torque)
        v.output("off_map_speed", at["outside_speed"])
        v.output("off_map_line", at["outside_line"])


@register("compressor")
class Compressor(_MappedMachine):
    """Map-based compressor or fan: corrected speed and R-line give corrected flow, PR and efficiency.

    Ports: a (inlet), b (outlet): gas path; shaft (rotational). Unknowns: m_dot [kg/s] (a -> b) and
    rline, the map's auxiliary coordinate (1 at surge, growing towards choke).
    Equations, with the scaled map Wc(Nc, rline), PR(Nc, rline), eff(Nc, rline):
      flow      m_dot = Wc delta / sqrt(theta)
      pressure  Pt_b = PR Pt_a
    Energy: h_b = h_a + (h_is - h_a)/eff with h_is = h(T_is, far_a), T_is the isentropic end
    temperature at PR Pt_a (variable cp: s(T_is, PR Pt_a) = s(Tt_a, Pt_a)); composition passes unchanged.
    Port flows: a: m_dot, m_dot h_a, m_dot x_a; b: the negatives with h_b. Shaft: torque = power/omega
    into the compressor, power = m_dot (h_b - h_a).
    Parameters: map, design_flow, design_PR, design_eff, design_speed, design_Tt, map_speed,
    map_line (see the module docstring and docs/engine.md); sub_idle (false | true), zero_speed_loss,
    sub_idle_blend: with sub_idle true, below the map's lowest speed line the map's sub-idle extension
    (library/maps/subidle.py) gives Wc and PR, the energy is h_b = h_a + theta H(Nc, Wc) (corrected
    enthalpy rise, no efficiency) and torque = m sqrt(theta) (H/Nc)/n_ref (finite at zero speed), blended
    C1 with the map energy and torque across the band below the lowest line; at and above it nothing
    changes (docs/engine.md, "Sub-idle compressor").
    Outputs: Nc (relative corrected speed), Wc [kg/s], PR, eff, surge_margin (pyCycle SMN as a fraction,
    at constant corrected speed), power [W], torque [N*m], off_map_speed, off_map_line (distance beyond the
    map table, 0 on it; extrapolated linearly, or on the sub-idle extension below the lowest speed line).
    """

    map_kind = "compressor"
    line_name = "rline"
    ports = {"a": Port("gaspath"), "b": Port("gaspath"), "shaft": Port("rotational")}
    flow_sources = {"m_dot": ("m_dot",), "m_fuel": ("m_dot", "a.far", "b.far"),
                    "H_dot": ("m_dot", "rline", "a.Pt", "a.Tt", "a.far", "b.Tt", "b.far", "shaft.omega"),
                    "torque": ("m_dot", "rline", "a.Pt", "a.Tt", "a.far", "shaft.omega")}
    params = {**MAP_PARAMS, **SUB_IDLE_PARAMS}
    unknowns = {"m_dot": Unknown("kg/s", "design_flow", init="design_flow"), "rline": Unknown("1", 1.0, init=2.0)}
    equations = {"flow": Equation("kg/s", "design_flow"), "pressure": Equation("Pa", 1e5)}
    outputs = {"Nc": Output("1", 1.0), "Wc": Output("kg/s", "design_flow"), "PR": Output("1", 1.0),
               "eff": Output("1", 1.0), "surge_margin": Output("1", 0.1), "power": Output("W", 1e6),
               "torque": Output("N*m", 1e3), "off_map_speed": Output("1", 0.1), "off_map_line": Output("1", 0.1)}
    sizing = {"min_surge_margin": ("min", "surge_margin"), "peak_power": ("max_abs", "power")}

    @classmethod
    def validate(cls, group) -> None:
        super().validate(group)
        sub_idle_extensions(group)

    def evaluate(self, v) -> None:
        sub_idle = v.group.cache.get("sub_idle_on")
        if sub_idle is None:
            sub_idle = v.group.cache["sub_idle_on"] = bool(np.any(np.asarray(v["sub_idle"]) == "true"))
        if sub_idle:
            self.evaluate_sub_idle(v)
            return
        pa, Nc, root_theta, delta, at, m = self.operating_point(v)
        PR, Pt, h = at["PR"], pa.Pt, pa.h
        v.residual("pressure", v.port("b").Pt - PR * Pt)
        h_is = isentropic_h(v, "a", pa.Tt, Pt, PR, _far(pa))
        dh = (h + (h_is - h) / at["eff"]) - h
        power = m * dh
        torque = shaft_torque(v, power)
        flow_through(v, m, dh)
        v.flow("shaft", torque=torque)
        if v.ctx.want_outputs or v.group.promoted_outputs:
            wc = m * (root_theta / delta)
            if v.ctx.want_outputs or "surge_margin" in v.group.promoted_outputs:
                # a second map evaluation (on the surge line): only when it is read, not for a promoted Nc
                sm = np.empty(v.n)
                for smap, idx in scaled_maps(v.group, self.map_kind):
                    sm[idx] = smap.surge_margin(Nc[idx], wc[idx], PR[idx])
                v.output("surge_margin", sm)
            v.output("Nc", Nc)
            v.output("Wc", wc)
            self.common_outputs(v, at, power, torque)

    def evaluate_sub_idle(self, v) -> None:
        """The evaluation with the sub-idle extension (for a group with any `sub_idle: true` instance; the
        others, and every instance at or above its lowest speed line, get the numbers of `evaluate`)."""
        pa, Nc, theta, root_theta, delta, at, sub, m = self.sub_idle_point(v, evaluate_sub_idle)
        v.residual("flow", m - sub["Wc"] * delta / root_theta)
        PR = sub["PR"]
        v.residual("pressure", v.port("b").Pt - PR * pa.Pt)
        h_is = isentropic_h(v, "a", pa.Tt, pa.Pt, PR, _far(pa))
        s = sub["map_weight"]
        on_map, share, q = s >= 1.0, s > 0.0, 1.0 - s
        dh_map = (pa.h + (h_is - pa.h) / sub["eff_map"]) - pa.h  # as `evaluate` computes it, to the bit
        torque_map = shaft_torque(v, m * dh_map)
        # the similarity model: h_b - h_a = theta H, torque = m theta H/omega = m sqrt(theta) (H/Nc)/n_ref
        n_ref = v["design_speed"] / np.sqrt(v["design_Tt"] / T_STD)
        dh = np.where(on_map, dh_map, np.where(share, s * dh_map, 0.0) + q * theta * sub["dh_model"])
        torque = np.where(on_map, torque_map, np.where(share, s * torque_map, 0.0)
                          + q * m * root_theta * sub["torque_model"] / n_ref)
        power = m * dh
        flow_through(v, m, dh)
        v.flow("shaft", torque=torque)
        if v.ctx.want_outputs or v.group.promoted_outputs:
            wc = m * (root_theta / delta)  # as `evaluate`: m sqrt(theta)/delta to the bit
            if v.ctx.want_outputs or "surge_margin" in v.group.promoted_outputs:
                sm = np.empty(v.n)
                for smap, idx in scaled_maps(v.group, self.map_kind):
                    sm[idx] = smap.surge_margin(Nc[idx], wc[idx], PR[idx])
                for ext, idx in sub_idle_extensions(v.group):  # below the map: the similarity surge point
                    sm[idx] = ext.surge_margin(Nc[idx], wc[idx], PR[idx])
                v.output("surge_margin", sm)
            v.output("Nc", Nc)
            v.output("Wc", wc)
            # eff as (h_is - h_a)/(h_b - h_a) below the map: undefined on the torque-free line (zero work),
            # regularised within 1e-3 J/kg of it
            eff = np.where(on_map, at["eff"], (h_is - pa.h) * dh / (dh * dh + 1e-6))
            self.common_outputs(v, {**at, "PR": PR, "eff": eff}, power, torque)


# -- sub-idle extension of turbine maps (`sub_idle: true`; library/maps/subidle_turbine.py) -----------------
TURBINE_SUB_IDLE_FIELDS = ("Wp", "map_weight", "dh_model", "torque_model")


def turbine_sub_idle_extensions(group, params_fixed: bool = False) -> list[tuple[TurbineSubIdleExtension, np.ndarray]]:
    """(TurbineSubIdleExtension, instance indices) per scaled map and extension parameters, for the turbines
    with `sub_idle: true` (rebuilt with the scaled maps when a design solve moves the design values)."""
    return sub_idle_extensions_of(
        group, "turbine", "turbine_sub_idle", ("sub_idle_blend", "choke_PR"),
        lambda smap, sub_idle_blend, choke_PR: TurbineSubIdleExtension(smap, blend=sub_idle_blend, choke_PR=choke_PR),
        params_fixed, error_params=("choke_PR",))


def evaluate_turbine_sub_idle(group, speed: np.ndarray, line: np.ndarray, at: dict[str, np.ndarray],
                              params_fixed: bool = False) -> dict[str, np.ndarray]:
    """Per instance: Wp, map_weight s (1: the map alone), dh_model and torque_model (the similarity model's
    corrected enthalpy drop H and its torque form H/N). Instances without the extension keep their map
    flow `at["flow"]` (evaluate_maps) with weight 1."""
    n = group.n
    out = {"Wp": at["flow"].copy(), "map_weight": np.ones(n), "dh_model": np.zeros(n), "torque_model": np.zeros(n)}
    for ext, idx in turbine_sub_idle_extensions(group, params_fixed):
        values = ext.evaluate(speed[idx], line[idx])
        for k in TURBINE_SUB_IDLE_FIELDS:
            out[k][idx] = values[k]
    return out


@register("turbine")
class Turbine(_MappedMachine):
    """Map-based turbine: corrected speed and expansion ratio give the flow parameter and efficiency.

    Ports: a (inlet), b (outlet): gas path; shaft (rotational). Unknowns: m_dot [kg/s] (a -> b) and
    pr_map, the map's expansion-ratio coordinate (unscaled), PR = 1 + s_PR (pr_map - 1).
    Equations, with the scaled map Wp(Np, pr_map), eff(Np, pr_map):
      flow      m_dot = Wp delta / sqrt(theta)
      pressure  Pt_a = PR Pt_b
    Energy: h_b = h_a - eff (h_a - h_is), h_is = h(T_is, far_a) at Pt_a/PR. Shaft: the turbine gives
    torque = mech_eff power/omega to the shaft (negative torque into the element), power = m_dot (h_a - h_b);
    mech_eff is Mattingly's mechanical efficiency (the fraction of the turbine work reaching the shaft).
    Parameters: map, design_flow, design_PR, design_eff, design_speed, design_Tt, map_speed, map_line
    (docs/engine.md), mech_eff; sub_idle (false | true), sub_idle_blend, choke_PR: with sub_idle true,
    below the map's lowest speed line N0 the map's sub-idle extension (library/maps/subidle_turbine.py)
    gives the flow of an equivalent nozzle, Wp = W_ref F(PR) (finite at zero speed, choked above
    choke_PR), the energy h_b = h_a - theta H with the corrected enthalpy drop H = B c0 Np - A Np^2,
    c0 = sqrt(2 Y(PR)) the spouting velocity (no efficiency), and torque = mech_eff m sqrt(theta)
    (B c0 - A Np)/n_ref (finite at zero speed: the flow drives a locked rotor); at on-map speeds the same
    model (each speed line's A, B, W_ref) replaces the map below its lowest expansion ratio PR_min; blended
    C1 with the map flow, energy and torque across bands below N0 and PR_min; on the table nothing changes
    (docs/engine.md, "Sub-idle turbine").
    Outputs: Np (relative corrected speed), Wp [kg/s], PR, eff, power [W] (to the gas, before mech_eff),
    torque [N*m] (to the shaft), off_map_speed, off_map_line.
    """

    map_kind = "turbine"
    line_name = "pr_map"
    ports = {"a": Port("gaspath"), "b": Port("gaspath"), "shaft": Port("rotational")}
    flow_sources = {"m_dot": ("m_dot",), "m_fuel": ("m_dot", "a.far", "b.far"),
                    "H_dot": ("m_dot", "pr_map", "a.Pt", "a.Tt", "a.far", "b.Tt", "b.far", "shaft.omega"),
                    "torque": ("m_dot", "pr_map", "a.Pt", "a.Tt", "a.far", "shaft.omega")}
    params = {**MAP_PARAMS, "mech_eff": Param("1", 1.0, (0.0, 1.0), "mechanical efficiency of the spool",
                                              strictly_positive=True), **TURBINE_SUB_IDLE_PARAMS}
    unknowns = {"m_dot": Unknown("kg/s", "design_flow", init="design_flow"), "pr_map": Unknown("1", 1.0, init=4.0)}
    equations = {"flow": Equation("kg/s", "design_flow"), "pressure": Equation("Pa", 1e5)}
    outputs = {"Np": Output("1", 1.0), "Wp": Output("kg/s", "design_flow"), "PR": Output("1", 1.0),
               "eff": Output("1", 1.0), "power": Output("W", 1e6), "torque": Output("N*m", 1e3),
               "off_map_speed": Output("1", 0.1), "off_map_line": Output("1", 0.1)}
    sizing = {"peak_power": ("max_abs", "power")}

    @classmethod
    def validate(cls, group) -> None:
        super().validate(group)
        turbine_sub_idle_extensions(group)

    def evaluate(self, v) -> None:
        sub_idle = v.group.cache.get("sub_idle_on")
        if sub_idle is None:
            sub_idle = v.group.cache["sub_idle_on"] = bool(np.any(np.asarray(v["sub_idle"]) == "true"))
        if sub_idle:
            self.evaluate_sub_idle(v)
            return
        pa, Np, root_theta, delta, at, m = self.operating_point(v)
        PR, Pt, h = at["PR"], pa.Pt, pa.h
        v.residual("pressure", Pt - PR * v.port("b").Pt)
        h_is = isentropic_h(v, "a", pa.Tt, Pt, 1.0 / PR, _far(pa))
        h_out = h - at["eff"] * (h - h_is)
        power = m * (h - h_out)
        torque = v["mech_eff"] * shaft_torque(v, power)
        flow_through(v, m, h_out - h)
        v.flow("shaft", torque=-torque)
        if v.ctx.want_outputs or v.group.promoted_outputs:
            v.output("Np", Np)
            v.output("Wp", m * (root_theta / delta))
            self.common_outputs(v, at, power, torque)

    def evaluate_sub_idle(self, v) -> None:
        """The evaluation with the sub-idle extension (for a group with any `sub_idle: true` instance; the
        others, and every instance at or above its lowest speed line, get the numbers of `evaluate`)."""
        pa, Np, theta, root_theta, delta, at, sub, m = self.sub_idle_point(v, evaluate_turbine_sub_idle)
        v.residual("flow", m - sub["Wp"] * delta / root_theta)
        PR = at["PR"]
        v.residual("pressure", pa.Pt - PR * v.port("b").Pt)
        h_is = isentropic_h(v, "a", pa.Tt, pa.Pt, 1.0 / PR, _far(pa))
        s = sub["map_weight"]
        on_map, share, q = s >= 1.0, s > 0.0, 1.0 - s
        drop_map = pa.h - (pa.h - at["eff"] * (pa.h - h_is))  # as `evaluate` computes it, to the bit
        torque_map = v["mech_eff"] * shaft_torque(v, m * drop_map)
        # the similarity model: h_a - h_b = theta H, torque = m theta H/omega = m sqrt(theta) (H/Np)/n_ref
        n_ref = v["design_speed"] / np.sqrt(v["design_Tt"] / T_STD)
        drop = np.where(on_map, drop_map, np.where(share, s * drop_map, 0.0) + q * theta * sub["dh_model"])
        torque = np.where(on_map, torque_map, np.where(share, s * torque_map, 0.0)
                          + q * v["mech_eff"] * m * root_theta * sub["torque_model"] / n_ref)
        power = m * drop
        flow_through(v, m, -drop)
        v.flow("shaft", torque=-torque)
        if v.ctx.want_outputs or v.group.promoted_outputs:
            v.output("Np", Np)
            v.output("Wp", m * (root_theta / delta))  # as `evaluate`: m sqrt(theta)/delta to the bit
            # eff as (h_a - h_b)/(h_a - h_is) below the map: undefined at PR = 1 (no isentropic drop),
            # regularised within 1e-3 J/kg of it
            dh_is = pa.h - h_is
            eff = np.where(on_map, at["eff"], drop * dh_is / (dh_is * dh_is + 1e-6))
            self.common_outputs(v, {**at, "eff": eff}, power, torque)

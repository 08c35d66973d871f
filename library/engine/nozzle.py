"""Convergent-divergent exhaust nozzle with variable throat and exit areas (library/engine/nozzle_flow.py)."""

from __future__ import annotations

import numpy as np

from hitecc.library.engine.area_mach import SUPERSONIC, Isentrope
from hitecc.library.engine.flap_loads import convergent_flap_loads, divergent_flap_loads
from hitecc.library.engine.gas import port_gas
from hitecc.library.engine.nozzle_flow import REGIME_NAMES, UNDER_EXPANDED, _check_inputs, nozzle_operation
from hitecc.library.engine.transport import FLOW_EPS, pass_through
from hitecc.model.component import Component
from hitecc.model.declarations import Equation, Input, Output, Param, Port, Unknown
from hitecc.model.registry import register

CHOKE_BAND = 1e-3  # half-width of the C1 blend at choking, in m_unchoked/m_choked


def choke_blend(r: np.ndarray, band) -> np.ndarray:
    """g(r) = r below 1 - band, 1 above 1 + band, and r - (r - 1 + band)^2/(4 band) between: C1, and
    exact outside the band (so a choked or an unchoked nozzle away from choking is not approximated).
    band = 0 gives min(r, 1): a convergent nozzle, whose flow is already C1 through choking."""
    band = np.asarray(band, dtype=float)
    blend = band > 0.0
    if blend.all():  # the usual case (A9 > A8): the same numbers without the band = 0 branch
        x = r - 1.0 + band
        return np.where(r <= 1.0 - band, r, np.where(r >= 1.0 + band, 1.0, r - x * x / (4.0 * band)))
    safe = np.where(blend, band, 1.0)
    mid = r - (r - 1.0 + band) ** 2 / (4.0 * safe)
    blended = np.where(r <= 1.0 - band, r, np.where(r >= 1.0 + band, 1.0, mid))
    return np.where(blend, blended, np.minimum(r, 1.0))


def choke_band(A8, A9) -> np.ndarray:
    """Half-width of the blend: CHOKE_BAND, narrowed to half the area excess (A9/A8 - 1)/2 so that the
    unchoked flow ratio, which saturates at A9/A8 >= 1 + 2 band, always reaches the choked branch."""
    return np.minimum(np.maximum(0.5 * (A9 / A8 - 1.0), 0.0), CHOKE_BAND)


def ideal_exit(gas, Pt, Tt, far, m, p0) -> dict:
    """Exit state of the ideally expanded nozzle (p9 = p0): V9 from the isentrope to p0, A9 = m/(rho9 V9)."""
    flow = Isentrope(gas, Tt, Pt, far)
    flowing = p0 < Pt
    state = flow.at_pressure(np.minimum(p0, Pt))
    with np.errstate(divide="ignore", invalid="ignore"):
        area = np.where(flowing, m / np.exp(state.ln_flux), np.nan)
    return {"V_exit": np.where(flowing, state.V, 0.0), "p_exit": np.minimum(p0, Pt), "mach_exit": state.mach,
            "exit_area_ideal": area, "thrust_gross": m * np.where(flowing, state.V, 0.0),
            "mach_throat": np.minimum(state.mach, 1.0), "npr": Pt / p0}


def nozzle_flows(gas, Pt, Tt, far, A8, A9, p0, flow=None) -> tuple[np.ndarray, np.ndarray]:
    """(m_unchoked, m_choked): A9 (rho V) of the subsonic isentropic exit at p0 (the sonic flux once
    p0 falls below the sonic pressure: non-decreasing in Pt/p0), and A8 (rho V)*.

    Where p0 <= p* the unchoked flux is the sonic flux itself (no inversion at p* = the sonic state);
    the sonic state depends on (Tt, far) only and is memoised (area_mach.Isentrope), so a choked
    nozzle whose Tt and far have not moved costs no inversion at all. flow: Isentrope(gas, Tt, Pt, far)
    if the caller has it (the element shares it with under_expanded).
    """
    flow = Isentrope(gas, Tt, Pt, far) if flow is None else flow
    ln_flux_sonic = flow.ln_flux_sonic
    flux_sonic = np.exp(ln_flux_sonic)
    choked = p0 <= flow.p_sonic
    if choked.all():  # p0 <= p* < Pt: every point flows, at the sonic flux
        return A9 * flux_sonic, A8 * flux_sonic
    p_exit = np.minimum(np.maximum(p0, flow.p_sonic), Pt)
    ln_flux = np.where(choked, ln_flux_sonic, flow.at_pressure(p_exit).ln_flux)
    with np.errstate(divide="ignore"):
        flux = np.where(p0 < Pt, np.exp(ln_flux), 0.0)
    return A9 * flux, A8 * flux_sonic


UNDER_EXPANDED_OUTPUTS = frozenset({"regime", "thrust_gross", "V_exit", "p_exit", "mach_exit", "mach_throat", "npr",
                                    "shock_area_ratio", "exit_area_ideal", "design_margin"})


def under_expanded(gas, Pt, Tt, far, A8, A9, p0, flow=None) -> dict | None:
    """The outputs UNDER_EXPANDED_OUTPUTS of nozzle_operation when every point is under-expanded
    (regime 3: NPR = Pt/p0 above npr_design = Pt/p9 of the supersonic exit), the same numbers
    without the subsonic exit state and the exit-plane shock that only the other regimes need; None
    if some point is not under-expanded. (npr_design >= npr_shock_at_exit >= npr_choke, so
    NPR > npr_design is regime 3.) For a block that reads, say, the gross thrust in every evaluation.
    flow: Isentrope(gas, Tt, Pt, far) if the caller has it."""
    _check_inputs(Pt, Tt, A8, A9, p0)
    flow = Isentrope(gas, Tt, Pt, far) if flow is None else flow
    sup = flow.at_area_ratio(np.maximum(A9 / A8, 1.0), SUPERSONIC)
    npr, npr_design = Pt / p0, Pt / sup.p
    if not (npr > npr_design).all():
        return None
    m = A8 * flow.flux_sonic
    nan = np.full_like(Pt, np.nan)
    return {"regime": np.full_like(Pt, float(UNDER_EXPANDED)), "thrust_gross": m * sup.V + (sup.p - p0) * A9,
            "V_exit": sup.V, "p_exit": sup.p, "mach_exit": sup.mach, "mach_throat": np.ones_like(Pt), "npr": npr,
            "shock_area_ratio": nan, "exit_area_ideal": nan, "design_margin": np.log(npr / npr_design)}


FLAPS = ("div_flap", "conv_flap")
FLAP_OUTPUTS = {"force": ("N", 1e4, "net gas force on the flap (outward)"),
                "moment": ("N*m", 1e3, "gas moment about the flap's hinge"),
                "cp": ("1", 1.0, "centre of pressure, chord fraction from the hinge"),
                "dp_hinge": ("Pa", 1e5, "equivalent linear net pressure at the hinge"),
                "dp_tip": ("Pa", 1e5, "equivalent linear net pressure at the tip")}
FLAP_OUTPUT_NAMES = frozenset(f"{flap}_{name}" for flap in FLAPS for name in FLAP_OUTPUTS)


@register("cd-nozzle")
class CDNozzle(Component):
    """Convergent-divergent nozzle exhausting to the ambient.

    Ports: a (nozzle entry, gas path), b (the ambient: a gas-path boundary whose Pt is the ambient static
    pressure p0). Inputs: throat_area A8 [m^2] (the actuated input: the convergent flap), exit_area A9 [m^2]
    (the divergent flap; A9 >= A8). Unknown: m_dot [kg/s], a -> b.
    Equation (no reverse flow; p0 >= Pt gives no flow):
        m_dot = m_ch g(m_un / m_ch)
    with m_ch = A8 (rho V)*(Pt, Tt, far) the choked flow, m_un = A9 (rho V)(p9 = p0) the flow of the
    subsonic isentropic nozzle whose exit is at the ambient pressure, and g the C1 choking blend
    (g(r) = r unchoked, 1 choked; a quadratic within 1e-3 of r = 1, or within (A9/A8 - 1)/2 when that is
    smaller; exact elsewhere; a convergent nozzle, A9 = A8, needs no blend). Variable cp throughout.
    Outputs from the regime model (nozzle_flow.nozzle_operation: unchoked, normal shock in the divergent part,
    over-expanded, under-expanded): regime (0-3), thrust_gross Fg = m V9 + (p9 - p0) A9 [N], V_exit [m/s],
    p_exit [Pa], mach_exit, mach_throat, npr (Pt/p0), shock_area_ratio (As/A8, NaN without a shock); regime -1
    for an ideally expanded nozzle.
    Regime margins (outputs, > 0 past the boundary as NPR rises): choke_margin, shock_exit_margin, design_margin,
    ln(NPR / boundary NPR). They are outputs, not events: a crossing needs no mode switch (the flow law is C1).
    Energy and composition pass to the ambient (adiabatic). Parameters: m_nominal [kg/s], expansion:
    `actual` (the geometry above) or `ideal` (the divergent part always expands the jet to p9 = p0, the
    textbook cycle assumption: the throat law is that of a convergent nozzle, m_un = A8 (rho V)(p0), the
    exit_area input is ignored, Fg = m V9 with V9 from the isentrope to p0, and the output exit_area_ideal is
    the exit area that would take).
    Flap loads (library/engine/flap_loads.py; for the hydraulics: an aero-load's p_hinge/p_tip, or its
    moment), for a 2-D nozzle with parallel sidewalls of width flap_width and straight flaps: the
    divergent flap (chord div_flap_chord, hinged at the throat) and the convergent flap (chord
    conv_flap_chord, hinged at the entry of area entry_area); a chord of 0 (the default) computes nothing.
    Per flap: <flap>_force [N] (net of the ambient on the outer face, > 0 outward), <flap>_moment [N m]
    about its hinge, <flap>_cp (centre of pressure, chord fraction), <flap>_dp_hinge and <flap>_dp_tip [Pa]
    (the linear distribution with the same force and moment), <flap> = div_flap, conv_flap.
    """

    ports = {"a": Port("gaspath"), "b": Port("gaspath")}
    flow_sources = {"m_dot": ("m_dot",), "H_dot": ("m_dot", "a.Tt", "b.Tt", "a.far", "b.far"),
                    "m_fuel": ("m_dot", "a.far", "b.far")}
    params = {"m_nominal": Param("kg/s", 10.0, (0.0, None), "nominal mass flow", strictly_positive=True),
              "expansion": Param(choices=("actual", "ideal"), default="actual",
                                 doc="exit geometry, or ideal expansion to the ambient pressure"),
              "flap_width": Param("m", 0.0, (0.0, None), "flap span (2-D nozzle width), for the flap loads"),
              "div_flap_chord": Param("m", 0.0, (0.0, None), "divergent flap chord (0: no divergent flap loads)"),
              "conv_flap_chord": Param("m", 0.0, (0.0, None), "convergent flap chord (0: no convergent flap loads)"),
              "entry_area": Param("m^2", 0.0, (0.0, None), "nozzle entry area A7 (the convergent flap's hinge)")}
    inputs = {"throat_area": Input("m^2", bounds=(0.0, None), doc="throat area A8"),
              "exit_area": Input("m^2", 0.0, (0.0, None), "exit area A9 (>= A8; expansion: actual)")}
    actuated = "throat_area"
    unknowns = {"m_dot": Unknown("kg/s", "m_nominal", init="m_nominal")}
    equations = {"flow": Equation("kg/s", "m_nominal")}
    outputs = {"regime": Output("1", 1.0), "thrust_gross": Output("N", 1e4), "V_exit": Output("m/s", 500.0),
               "p_exit": Output("Pa", 1e5), "mach_exit": Output("1", 1.0), "mach_throat": Output("1", 1.0),
               "npr": Output("1", 1.0), "shock_area_ratio": Output("1", 1.0), "choke_margin": Output("1", 1.0),
               "shock_exit_margin": Output("1", 1.0), "design_margin": Output("1", 1.0),
               "exit_area_ideal": Output("m^2", 0.1),
               **{f"{flap}_{name}": Output(unit, scale, doc) for flap in FLAPS
                  for name, (unit, scale, doc) in FLAP_OUTPUTS.items()}}
    sizing = {"peak_thrust": ("max", "thrust_gross")}

    def evaluate(self, v) -> None:
        pa, pb = v.port("a"), v.port("b")
        A8 = v["throat_area"]
        ideal = v.group.cache.get("ideal")
        if ideal is None:
            ideal = v["expansion"] == "ideal"
            if v.params_fixed:  # a string comparison per call otherwise
                v.group.cache["ideal"] = ideal
        A9 = np.where(ideal, A8, np.maximum(v["exit_area"], A8))
        Pt, Tt, far, p0 = pa.Pt, pa.Tt, np.maximum(pa.far, 0.0), pb.Pt
        m_un, m_ch = np.empty(v.n), np.empty(v.n)
        groups = port_gas(v, "a")
        flows = []  # the isentrope of each gas group, for the outputs' under-expanded shortcut too
        for gas, sel in groups:
            flows.append(Isentrope(gas, Tt[sel], Pt[sel], far[sel]))
            m_un[sel], m_ch[sel] = nozzle_flows(gas, Pt[sel], Tt[sel], far[sel], A8[sel], A9[sel], p0[sel],
                                                flow=flows[-1])
        m = v["m_dot"]
        v.residual("flow", m - m_ch * choke_blend(m_un / m_ch, choke_band(A8, A9)))
        pass_through(v, m, FLOW_EPS * v["m_nominal"])
        self.flap_loads(v, Pt, Tt, far, A8, A9, p0)
        promoted = v.group.promoted_outputs - FLAP_OUTPUT_NAMES  # the regime model's outputs others read
        if not (v.ctx.want_outputs or promoted):
            return
        if not v.ctx.want_outputs and not ideal.any() and promoted <= UNDER_EXPANDED_OUTPUTS:
            # another block reads some outputs: an under-expanded jet needs less
            light = None if len(groups) > 1 else under_expanded(groups[0][0], Pt, Tt, far, A8, A9, np.minimum(p0, Pt),
                                                                flow=flows[0])
            if light is not None:
                for k, values in light.items():
                    v.output(k, values)
                return
        fields = ("regime", "thrust_gross", "V_exit", "p_exit", "mach_exit", "mach_throat", "npr",
                  "shock_area_ratio")
        fields += ("exit_area_ideal",)
        out = {k: np.full(v.n, np.nan) for k in fields}
        margins = {"choke": "choke_margin", "shock_at_exit": "shock_exit_margin", "design": "design_margin"}
        events = {k: np.full(v.n, np.nan) for k in margins}
        for gas, sel in port_gas(v, "a"):
            if ideal.any():
                ex = ideal_exit(gas, Pt[sel], Tt[sel], far[sel], m[sel], p0[sel])
                for k, values in ex.items():
                    out[k][sel] = np.where(ideal[sel], values, out[k][sel])
                out["regime"][sel] = np.where(ideal[sel], -1.0, out["regime"][sel])
            if ideal[sel].all():
                continue
            op = nozzle_operation(gas, Pt[sel], Tt[sel], far[sel], A8[sel], A9[sel], np.minimum(p0[sel], Pt[sel]))
            actual = ~ideal[sel]
            for k in fields[:-1]:
                out[k][sel] = np.where(actual, getattr(op, k), out[k][sel])
            for k, values in op.events().items():
                events[k][sel] = np.where(actual, values, events[k][sel])
        for k in fields:
            v.output(k, out[k])
        for k, values in events.items():
            v.output(margins[k], values)

    @staticmethod
    def flap_loads(v, Pt, Tt, far, A8, A9, p0) -> None:
        """The flap-load outputs, only where a flap has a chord and someone reads them (the convergent
        flap's from the solved flow m_dot, so it costs one isentrope solve at its stations)."""
        m = v["m_dot"]
        for flap, loads in (("div_flap", divergent_flap_loads), ("conv_flap", convergent_flap_loads)):
            chord = v[f"{flap}_chord"]
            names = [f"{flap}_{k}" for k in FLAP_OUTPUTS]
            if not chord.any() or not (v.ctx.want_outputs or v.group.promoted_outputs.intersection(names)):
                continue
            out = {k: np.zeros(v.n) for k in FLAP_OUTPUTS}
            for gas, sel in port_gas(v, "a"):
                idx = np.arange(v.n)[sel]
                idx = idx[chord[idx] > 0.0]
                if not len(idx):
                    continue
                p_amb = np.minimum(p0[idx], Pt[idx])
                if flap == "div_flap":
                    found = loads(gas, Pt[idx], Tt[idx], far[idx], A8[idx], A9[idx], p_amb, chord[idx],
                                  v["flap_width"][idx])
                else:
                    found = loads(gas, Pt[idx], Tt[idx], far[idx], np.maximum(v["entry_area"][idx], A8[idx]),
                                  A8[idx], m[idx], p_amb, chord[idx], v["flap_width"][idx])
                found["cp"] = found.pop("center_of_pressure")
                for k in FLAP_OUTPUTS:
                    out[k][idx] = found[k]
            for k in FLAP_OUTPUTS:
                v.output(f"{flap}_{k}", out[k])

    @staticmethod
    def regime_name(code: float) -> str:
        return REGIME_NAMES[int(code)]

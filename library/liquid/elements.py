"""Liquid flow elements: pipe, centrifugal pump, control valve, orifice.

All are two-port elements a -> b (or in -> out) with one unknown, the mass
flow m_dot (positive from the first port to the second). Enthalpy is carried
by smoothed upwinding (`hitecc.model.smooth.upwind`) with a small flow
`m_eps` (1e-9 of the element's nominal flow) so junctions stay solvable at
zero flow; every flow law is C1 through zero flow.
"""

from __future__ import annotations

import numpy as np

from hitecc.library.liquid.friction import churchill_f_re
from hitecc.model.component import Component
from hitecc.model.declarations import Equation, Input, Output, Param, Port, Unknown
from hitecc.model.registry import register
from hitecc.model.smooth import signed_sqrt, upwind

G0 = 9.80665  # standard gravity, m/s^2
EPS_FLOW = 1e-9  # upwind smoothing flow, as a fraction of the nominal flow


def transport(v, a: str, b: str, m: np.ndarray, dh: np.ndarray | float = 0.0) -> None:
    """Port flows of a two-port element adding specific enthalpy dh from a to b.

    H_a = upwind(m, h_a, h_b - dh); H_b = -(H_a + m dh), so the element adds m dh
    (shaft work or heat) and conserves energy exactly in both flow directions.
    """
    pa, pb = v.port(a), v.port(b)
    m_eps = EPS_FLOW * v["m_nominal"]
    h_up = upwind(m, pa.h, pb.h - dh, m_eps)
    v.flow(a, m_dot=m, H_dot=h_up)
    v.flow(b, m_dot=-m, H_dot=-(h_up + m * dh))


def FLOW_GUESS(params):  # noqa: N802 - a declaration constant, called by the layout
    """Trim starts from a forward flow of 10% nominal: from zero flow, the laminar slope of the
    friction laws makes the first Newton step orders of magnitude too large."""
    return 0.1 * params["m_nominal"]


NOMINAL = {"m_nominal": Param("kg/s", 1.0, (0.0, None), "nominal mass flow (scales, smoothing)",
                              strictly_positive=True)}


@register("pipe")
class Pipe(Component):
    """Circular pipe, quasi-steady Darcy-Weisbach flow with minor losses and elevation.

    Ports: a, b (liquid). Unknown: m_dot [kg/s], a -> b.
    Equation (momentum):
        p_a - p_b - rho g dz = (f Re) mu L m / (2 rho A D^2) + K m |m| / (2 rho A^2)
    with f Re from Churchill (1977) at Re = |m| D / (A mu) (f Re = 64 laminar, so the
    friction term is linear through zero flow), A = pi D^2 / 4, properties at the
    mean of the port states (density and viscosity arithmetic means).
    Energy: adiabatic, h conserved along the pipe (friction heat stays in the fluid).
    Parameters: length L [m], diameter D [m], roughness [m], k_minor K [-], dz [m]
    (elevation rise a -> b), m_nominal [kg/s].
    Outputs: dp [Pa] (p_a - p_b), Re [-], velocity [m/s].
    """

    ports = {"a": Port("liquid"), "b": Port("liquid")}
    params = {
        "length": Param("m", bounds=(0.0, None), strictly_positive=True, doc="pipe length"),
        "diameter": Param("m", bounds=(0.0, None), strictly_positive=True, doc="inner diameter"),
        "roughness": Param("m", 0.0, (0.0, None), "absolute wall roughness"),
        "k_minor": Param("1", 0.0, (0.0, None), "sum of minor loss coefficients"),
        "dz": Param("m", 0.0, doc="elevation rise from a to b"),
        **NOMINAL,
    }
    flow_sources = {"m_dot": ("m_dot",), "H_dot": ("m_dot", "a.h", "b.h")}
    unknowns = {"m_dot": Unknown("kg/s", "m_nominal", init=FLOW_GUESS)}
    equations = {"momentum": Equation("Pa", 1e5)}
    outputs = {"dp": Output("Pa", 1e5), "Re": Output("1", 1e4), "velocity": Output("m/s", 1.0)}

    def evaluate(self, v) -> None:
        pa, pb = v.port("a"), v.port("b")
        m = v["m_dot"]
        d, length = v["diameter"], v["length"]
        fixed = v.params_fixed  # parameter-only terms, once per group (the same numbers every call)
        constants = v.group.cache.get("constants") if fixed else None
        if constants is None:
            constants = (0.25 * np.pi * d * d, v["roughness"] / d)
            if fixed:
                v.group.cache["constants"] = constants
        area, rel_roughness = constants
        rho = 0.5 * (pa.rho + pb.rho)
        mu = 0.5 * (pa.mu + pb.mu)
        re = np.abs(m) * d / (area * mu)
        f_re = churchill_f_re(re, rel_roughness)
        dp_friction = f_re * mu * length * m / (2.0 * rho * area * d * d)
        dp_minor = v["k_minor"] * m * np.abs(m) / (2.0 * rho * area * area)
        dp = pa.p - pb.p
        v.residual("momentum", dp - rho * G0 * v["dz"] - dp_friction - dp_minor)
        transport(v, "a", "b", m)
        v.output("dp", dp)
        v.output("Re", re)
        v.output("velocity", m / (rho * area))


@register("centrifugal-pump")
class CentrifugalPump(Component):
    """Centrifugal pump with a quadratic head curve and affinity-law speed scaling.

    Ports: in, out (liquid). Input: speed [rad/s]. Unknown: m_dot [kg/s], in -> out.
    Head curve at reference speed N_ref: H(Q) = H0 - (H0 - H_r) Q|Q| / Q_r^2; at speed N
    (s = N / N_ref) the affinity laws give H = H0 s^2 - (H0 - H_r) Q|Q| / Q_r^2
    (monotone in Q, so invertible, and C1 through zero flow).
    Equations: p_out - p_in = rho_in g H(Q, N), Q = m / rho_in.
    Energy: specific enthalpy rise dh = (p_out - p_in) / (rho_in eta).
    Parameters: shutoff_head H0 [m], rated_head H_r [m], rated_flow Q_r [m^3/s],
    reference_speed N_ref [rad/s], efficiency eta, m_nominal.
    Outputs: head [m], volume_flow [m^3/s], shaft_power [W] (m dh), dp [Pa].
    """

    ports = {"in": Port("liquid"), "out": Port("liquid")}
    params = {
        "shutoff_head": Param("m", bounds=(0.0, None), strictly_positive=True, doc="head at zero flow"),
        "rated_head": Param("m", bounds=(0.0, None), doc="head at the rated flow"),
        "rated_flow": Param("m^3/s", bounds=(0.0, None), strictly_positive=True, doc="rated volume flow"),
        "reference_speed": Param("rad/s", bounds=(0.0, None), strictly_positive=True,
                                 doc="speed of the head curve"),
        "efficiency": Param("1", 0.7, (0.0, 1.0), "hydraulic efficiency", strictly_positive=True),
        **NOMINAL,
    }
    inputs = {"speed": Input("rad/s", doc="shaft speed")}
    actuated = "speed"
    unknowns = {"m_dot": Unknown("kg/s", "m_nominal", init=FLOW_GUESS)}
    equations = {"head": Equation("Pa", 1e5)}
    outputs = {"head": Output("m", 10.0), "volume_flow": Output("m^3/s", 1e-3), "shaft_power": Output("W", 1e3),
               "dp": Output("Pa", 1e5)}

    @classmethod
    def validate(cls, group) -> None:
        bad = np.flatnonzero(group.params["rated_head"] >= group.params["shutoff_head"])
        if len(bad):
            raise group.error(int(bad[0]), "rated_head must be below shutoff_head", "rated_head",
                              allowed="0 <= rated_head < shutoff_head")

    def evaluate(self, v) -> None:
        pin, pout = v.port("in"), v.port("out")
        m = v["m_dot"]
        rho = pin.rho
        q = m / rho
        s = v["speed"] / v["reference_speed"]
        h0 = v["shutoff_head"]
        head = h0 * s * s - (h0 - v["rated_head"]) * q * np.abs(q) / v["rated_flow"] ** 2
        dp = pout.p - pin.p
        v.residual("head", dp - rho * G0 * head)
        dh = dp / (rho * v["efficiency"])
        transport(v, "in", "out", m, dh)
        v.output("head", head)
        v.output("volume_flow", q)
        v.output("shaft_power", m * dh)
        v.output("dp", dp)


@register("control-valve")
class ControlValve(Component):
    """Control valve: flow coefficient vs position, linear or equal-percentage.

    Ports: in, out (liquid). Input: position x in [0, 1] (the actuated input).
    Unknown: m_dot [kg/s].
    Opening phi(x): linear phi = x; equal-percentage phi = R^(x - 1) (R = rangeability);
    then phi_eff = leakage + (1 - leakage) phi, so a closed valve keeps a small
    conductance (default 1e-6 of full open) and never isolates a volume.
    Flow (Kv in m^3/h at 1 bar and 1000 kg/m^3):
        m = (Kv phi_eff / 3600) sqrt(rho * 1000 / 1e5) * dp / (dp^2 + dp_lam^2)^(1/4)
    i.e. the standard sqrt law for |dp| >> dp_lam and laminar (linear) below it.
    Energy: isenthalpic. Parameters: kv_max [m^3/h], characteristic, rangeability,
    leakage, dp_laminar [Pa], m_nominal. Outputs: dp [Pa], opening [-].
    """

    ports = {"in": Port("liquid"), "out": Port("liquid")}
    params = {
        "kv_max": Param("1", bounds=(0.0, None), strictly_positive=True,
                        doc="flow coefficient at full opening, m^3/h at 1 bar"),
        "characteristic": Param(choices=("linear", "equal-percentage"), default="linear"),
        "rangeability": Param("1", 50.0, (1.0, None), "equal-percentage rangeability R"),
        "leakage": Param("1", 1e-6, (0.0, 1.0), "fraction of full-open coefficient when closed"),
        "dp_laminar": Param("Pa", 100.0, (0.0, None), "pressure difference below which flow is laminar",
                            strictly_positive=True),
        **NOMINAL,
    }
    inputs = {"position": Input("1", bounds=(0.0, 1.0), doc="valve position, 0 closed to 1 open")}
    actuated = "position"
    flow_sources = {"m_dot": ("m_dot",), "H_dot": ("m_dot", "in.h", "out.h")}
    unknowns = {"m_dot": Unknown("kg/s", "m_nominal", init=FLOW_GUESS)}
    equations = {"flow": Equation("kg/s", "m_nominal")}
    outputs = {"dp": Output("Pa", 1e5), "opening": Output("1", 1.0)}

    def evaluate(self, v) -> None:
        valve_flow(v, v["position"])


def valve_flow(v, position: np.ndarray) -> None:
    """The control-valve law at `position` (residual "flow", port flows, outputs dp and opening).

    Shared by every valve type with the control-valve parameters (actuated-valve)."""
    pin, pout = v.port("in"), v.port("out")
    x = np.minimum(np.maximum(position, 0.0), 1.0)  # np.clip without its Python-level overhead
    eqp = v.group.cache.get("equal_percentage")
    if eqp is None:  # a parameter-only mask, once per group
        eqp = v.group.cache["equal_percentage"] = v["characteristic"] == "equal-percentage"
    phi = np.where(eqp, v["rangeability"] ** (x - 1.0), x) if eqp.any() else x
    leak = v["leakage"]
    phi = leak + (1.0 - leak) * phi
    rho = 0.5 * (pin.rho + pout.rho)
    dp = pin.p - pout.p
    coeff = v["kv_max"] * phi / 3600.0 * np.sqrt(rho * 1000.0 / 1e5)
    m = v["m_dot"]
    v.residual("flow", m - coeff * signed_sqrt(dp, v["dp_laminar"]))
    transport(v, "in", "out", m)
    v.output("dp", dp)
    v.output("opening", phi)


@register("orifice")
class Orifice(Component):
    """Sharp-edged orifice for liquids: m = Cd A sqrt(2 rho) dp / (dp^2 + dp_lam^2)^(1/4).

    Ports: a, b (liquid). Unknown: m_dot [kg/s]. Isenthalpic.
    Parameters: area [m^2], cd [-], dp_laminar [Pa], m_nominal. Output: dp [Pa].
    """

    ports = {"a": Port("liquid"), "b": Port("liquid")}
    params = {
        "area": Param("m^2", bounds=(0.0, None), strictly_positive=True, doc="orifice area"),
        "cd": Param("1", 0.61, (0.0, 1.0), "discharge coefficient", strictly_positive=True),
        "dp_laminar": Param("Pa", 100.0, (0.0, None), "laminar transition pressure difference",
                            strictly_positive=True),
        **NOMINAL,
    }
    flow_sources = {"m_dot": ("m_dot",), "H_dot": ("m_dot", "a.h", "b.h")}
    unknowns = {"m_dot": Unknown("kg/s", "m_nominal", init=FLOW_GUESS)}
    equations = {"flow": Equation("kg/s", "m_nominal")}
    outputs = {"dp": Output("Pa", 1e5)}

    def evaluate(self, v) -> None:
        pa, pb = v.port("a"), v.port("b")
        rho = 0.5 * (pa.rho + pb.rho)
        dp = pa.p - pb.p
        m = v["m_dot"]
        v.residual("flow", m - v["cd"] * v["area"] * np.sqrt(2.0 * rho) * signed_sqrt(dp, v["dp_laminar"]))
        transport(v, "a", "b", m)
        v.output("dp", dp)

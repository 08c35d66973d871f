"""Flight condition (the free stream as a gas-path node) and the engine-face inlet with ram recovery."""

from __future__ import annotations

import numpy as np

from hitecc.library.engine.atmosphere import constant_q_altitude, freestream
from hitecc.library.engine.gas import network_gas
from hitecc.library.engine.nodes import FixedStateNode, _GasPathNode
from hitecc.library.engine.recovery import ram_recovery
from hitecc.library.engine.transport import FLOW_EPS, pass_through, pressure_loss
from hitecc.model.component import Component
from hitecc.model.declarations import Equation, Input, Output, Param, Port, Unknown
from hitecc.model.registry import register


def flight_state(v) -> dict:
    """Ambient and free-stream state of every instance (memoised on the input values: they move with
    time only, not with the Newton iterates)."""
    mach = np.asarray(v["mach"], dtype=float)
    q_traj = v["trajectory"] == "constant-q"
    altitude = np.where(q_traj, 0.0, v["altitude"])
    key = (mach.tobytes(), np.asarray(v["altitude"]).tobytes(), np.asarray(v["q"]).tobytes())
    memo = v.group.cache.get("flight")
    if memo is not None and memo[0] == key:
        return memo[1]
    if q_traj.any():
        altitude = np.where(q_traj, constant_q_altitude(np.where(q_traj, v["q"], 1e4),
                                                        np.where(q_traj, mach, 1.0)), altitude)
    gas = network_gas(v.ctx.layout).section("cold")
    fs = freestream(gas, altitude, mach)
    state = {"p_amb": fs.p0 * np.ones(v.n), "T_amb": fs.T0 * np.ones(v.n), "V0": fs.V0 * np.ones(v.n),
             "Pt0": fs.Pt0 * np.ones(v.n), "Tt0": fs.Tt0 * np.ones(v.n), "altitude": altitude * np.ones(v.n),
             "mach": mach * np.ones(v.n), "q": 0.5 * gas.gamma(fs.T0, 0.0) * fs.p0 * mach * mach * np.ones(v.n)}
    v.group.cache["flight"] = (key, state)
    return state


@register("gaspath-flight")
class FlightCondition(FixedStateNode):
    """The free stream ahead of the inlet: U.S. Standard Atmosphere 1976 and the flight Mach number.

    Unknowns Pt, Tt, far; equations Pt = Pt0, Tt = Tt0, far = 0 with (Tt0, Pt0) the free-stream totals of the
    ambient (p0, T0) at Mach M in the network's gas model (library/engine/atmosphere.py: freestream).
    Parameter trajectory: `altitude` (input altitude [m]) or `constant-q` (altitude from q = 0.7 p0 M^2 at the
    input dynamic pressure q [Pa], the vehicle's trajectory). Inputs: mach, altitude, q (YAML
    `model: gaspath-flight, boundary: {mach: ..., q: ...}`).
    Outputs: p_amb [Pa], T_amb [K], V0 [m/s] (flight speed), flight_altitude [m], flight_mach,
    dynamic_pressure [Pa] (0.5 gamma p0 M^2).
    It absorbs any flow, like a boundary (the inlet's capture flow is set by the engine).
    """

    params = {"trajectory": Param(choices=("altitude", "constant-q"), default="altitude",
                                  doc="how the altitude is given"),
              "section": _GasPathNode.params["section"]}
    inputs = {"mach": Input("1", bounds=(0.0, None), doc="flight Mach number"),
              "altitude": Input("m", 0.0, (0.0, 86000.0), "geometric altitude (trajectory: altitude)"),
              "q": Input("Pa", 47.9e3, (0.0, None), "dynamic pressure (trajectory: constant-q)")}
    boundary_keys = {"mach": "mach", "altitude": "altitude", "q": "q"}
    actuated = "mach"
    outputs = {**_GasPathNode.outputs, "p_amb": Output("Pa", 1e4), "T_amb": Output("K", 250.0),
               "V0": Output("m/s", 500.0), "flight_altitude": Output("m", 1e4), "flight_mach": Output("1", 1.0),
               "dynamic_pressure": Output("Pa", 1e4)}

    def initial_values(self, v, init: dict) -> None:
        """The free-stream totals of the constant flight inputs (a scheduled input starts from the guesses)."""
        spec = v.group.specs[v.instance]
        consts = {k: r.value for k, r in spec.inputs.items() if r.kind == "const"}
        if "mach" in consts:
            mach = consts["mach"]
            if v.param("trajectory") == "constant-q":
                altitude = constant_q_altitude(consts.get("q", self.inputs["q"].default), mach)
            else:
                altitude = consts.get("altitude", 0.0)
            fs = freestream(network_gas(v.layout).section("cold"), altitude, mach)
            v.set_initial("Pt", float(fs.Pt0))
            v.set_initial("Tt", float(fs.Tt0))
        for key, value in init.items():
            v.set_initial(key, value)

    def evaluate(self, v) -> None:
        fs = flight_state(v)
        self.fix_state(v, fs["Pt0"], fs["Tt0"], 0.0)
        for name in ("p_amb", "T_amb", "V0"):
            v.output(name, fs[name])
        v.output("flight_altitude", fs["altitude"])
        v.output("flight_mach", fs["mach"])
        v.output("dynamic_pressure", fs["q"])
        self.station_flow(v)


@register("ram-inlet")
class RamInlet(Component):
    """Engine-face inlet with the MIL-E-5008B ram recovery (a stand-in for the supersonic inlet).

    Ports: a (the free stream: a gaspath-flight node), b (the engine face, station 2). Unknown: m_dot [kg/s].
    Inputs: mach (flight Mach number), V0 [m/s] (flight speed; usually `{from: nodes.<flight>.flight_mach}` and
    `{from: nodes.<flight>.V0}`).
    Equation (C1 flow direction s, as the duct):
        Pt_b = eta_r(M0) pi_d Pt_a   in forward flow,   Pt_a - Pt_b = (1 - eta_r pi_d) s Pt_up,
    eta_r the MIL-E-5008B recovery (library/engine/recovery.py), pi_d the subsonic diffuser's own recovery
    (parameter); `ram_law: none` sets eta_r = 1 (Mattingly's ideal inlet). Adiabatic: Tt and far pass unchanged.
    Outputs: recovery (eta_r pi_d), ram_drag = m_dot V0 [N] (the momentum of the captured air).
    Parameters: pi_d, ram_law, m_nominal [kg/s].
    """

    ports = {"a": Port("gaspath"), "b": Port("gaspath")}
    flow_sources = {"m_dot": ("m_dot",), "H_dot": ("m_dot", "a.Tt", "b.Tt", "a.far", "b.far"),
                    "m_fuel": ("m_dot", "a.far", "b.far")}
    params = {"pi_d": Param("1", 1.0, (0.0, 1.0), "subsonic diffuser recovery", strictly_positive=True),
              "ram_law": Param(choices=("mil-e-5008b", "none"), default="mil-e-5008b",
                               doc="ram recovery law (none: eta_r = 1, the ideal inlet)"),
              "m_nominal": Param("kg/s", 10.0, (0.0, None), "nominal mass flow", strictly_positive=True)}
    inputs = {"mach": Input("1", 0.0, (0.0, None), "flight Mach number"),
              "V0": Input("m/s", 0.0, doc="flight speed")}
    unknowns = {"m_dot": Unknown("kg/s", "m_nominal", init="m_nominal")}
    equations = {"recovery": Equation("Pa", 1e5)}
    outputs = {"recovery": Output("1", 1.0), "ram_drag": Output("N", 1e4)}

    def evaluate(self, v) -> None:
        m = v["m_dot"]
        m_eps = FLOW_EPS * v["m_nominal"]
        eta = self.recovery(v)
        v.residual("recovery", pressure_loss(v, m, m_eps, 1.0 - eta))
        pass_through(v, m, m_eps)
        v.output("recovery", eta)
        v.output("ram_drag", m * v["V0"])

    @staticmethod
    def recovery(v) -> np.ndarray:
        """eta_r pi_d per instance. The flight Mach number moves with time only (not with the Newton
        iterates), and the law costs some twenty numpy calls: with the parameters fixed, the last
        value is kept per group, keyed on the exact bytes of mach."""
        mach = v["mach"]
        key = mach.tobytes()
        memo = v.group.cache.get("recovery")
        if memo is not None and memo[0] == key:
            return memo[1]
        eta_r = np.where(v["ram_law"] == "none", 1.0, ram_recovery(np.maximum(mach, 0.0)))
        eta = eta_r * v["pi_d"]
        if v.params_fixed:
            eta.flags.writeable = False
            v.group.cache["recovery"] = (key, eta)
        return eta

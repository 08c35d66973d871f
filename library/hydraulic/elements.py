"""Hydraulic flow elements: pumps, relief valve, accumulator, line, four-way servo valve.

Port flows Q [m^3/s] are volume flows into the element from the node. Every flow law is
C1 and invertible through zero flow (orifices use `signed_sqrt`, laminar below dp_laminar),
and every closing passage keeps a small leakage so no node is ever isolated inside Newton.
The oil's density rho and viscosity mu come from the port nodes (hitecc.library.hydraulic.nodes).
The cylinder is in `cylinder.py`; the flap actuator with its linkage in hitecc.library.kinematics.
"""

from __future__ import annotations

import numpy as np

from hitecc.errors import DomainError
from hitecc.model.component import Component
from hitecc.model.declarations import Equation, Event, Input, Output, Param, Port, Unknown
from hitecc.model.registry import register
from hitecc.model.smooth import signed_sqrt

OPENING_SMOOTHING = 0.002  # width of the smooth corner where a metering land opens (normalised opening)


def smooth_ramp(z, width):
    """max(z, 0) with its corner rounded over |z| < width/2 by a parabola: exactly 0 below, exactly z
    above, C1 everywhere (unlike a hyperbolic blend, a closed passage stays closed but for its leakage)."""
    half = 0.5 * width
    return np.where(z <= -half, 0.0, np.where(z >= half, z, (z + half) ** 2 / (2.0 * width)))


def orifice_flow(cd_area, rho, dp, dp_laminar):
    """Q = Cd A sqrt(2 / rho) sqrt|dp| sign(dp), linear below dp_laminar (C1 through zero)."""
    return cd_area * np.sqrt(2.0 / rho) * signed_sqrt(dp, dp_laminar)


PUMP_PARAMS = {
    "displacement": Param("m^3/rad", bounds=(0.0, None), strictly_positive=True,
                          doc="geometric displacement per radian (cm^3/rev accepted)"),
    "volumetric_efficiency": Param("1", 0.95, (0.0, 1.0), "delivered / geometric flow at the rated point",
                                   strictly_positive=True),
    "mechanical_efficiency": Param("1", 0.9, (0.0, 1.0), "hydraulic / shaft power (torque efficiency)",
                                   strictly_positive=True),
    "rated_pressure": Param("Pa", bounds=(0.0, None), strictly_positive=True, doc="rated pressure rise"),
    "rated_speed": Param("rad/s", bounds=(0.0, None), strictly_positive=True, doc="rated shaft speed"),
}


class _Pump(Component):
    ports = {"in": Port("hydraulic", "suction"), "out": Port("hydraulic", "delivery"),
             "shaft": Port("rotational", "drive shaft")}
    outputs = {"Q": Output("m^3/s", 1e-4, "delivered flow"), "dp": Output("Pa", 1e7, "pressure rise"),
               "shaft_torque": Output("N*m", 10.0), "shaft_power": Output("W", 1e4),
               "hydraulic_power": Output("W", 1e4, "Q dp"), "displacement_fraction": Output("1", 1.0)}
    sizing = {"peak_flow": ("max_abs", "Q"), "mean_flow": ("mean_abs", "Q"),
              "peak_shaft_power": ("max_abs", "shaft_power"), "peak_hydraulic_power": ("max_abs", "hydraulic_power"),
              "peak_torque": ("max_abs", "shaft_torque")}

    def fraction(self, v, dp) -> np.ndarray:  # pragma: no cover - overridden
        raise NotImplementedError

    def evaluate(self, v) -> None:
        pin, pout = v.port("in"), v.port("out")
        omega = v.port("shaft").omega
        dp = pout.p - pin.p
        frac = self.fraction(v, dp)
        disp = v["displacement"]
        # laminar leakage through the clearances, sized so that eta_v holds at the rated point
        leak = (1.0 - v["volumetric_efficiency"]) * disp * v["rated_speed"] / v["rated_pressure"]
        q = frac * disp * omega - leak * dp
        torque = frac * disp * dp / v["mechanical_efficiency"]
        v.flow("in", Q=q)
        v.flow("out", Q=-q)
        v.flow("shaft", torque=torque)
        if v.outputs_wanted:  # outputs only: skipped inside the solve
            v.output("Q", q)
            v.output("dp", dp)
            v.output("shaft_torque", torque)
            v.output("shaft_power", torque * omega)
            v.output("hydraulic_power", q * dp)
            v.output("displacement_fraction", frac)


@register("hydraulic-pump")
class FixedPump(_Pump):
    """Fixed-displacement pump driven on speed by a rotational port.

    Ports: in, out (hydraulic), shaft (rotational: speed omega from the shaft node, torque into the pump).
    Equations (explicit flows, no unknowns), dp = p_out - p_in:
        Q = D omega - C_l dp,   C_l = (1 - eta_v) D omega_r / dp_r   (laminar clearance leakage)
        torque = D dp / eta_m
    so that at the rated point (omega_r, dp_r) the delivery is D omega eta_v.
    Parameters: displacement D [m^3/rad], volumetric_efficiency eta_v, mechanical_efficiency eta_m,
    rated_pressure dp_r [Pa], rated_speed omega_r [rad/s].
    Outputs: Q [m^3/s], dp [Pa], shaft_torque [N m], shaft_power [W], hydraulic_power [W] (Q dp),
    displacement_fraction (1).
    Sizing rows: peak and mean flow, peak shaft and hydraulic power, peak torque.
    """

    params = PUMP_PARAMS

    def fraction(self, v, dp):
        return np.ones(v.n)


@register("hydraulic-pump-compensated")
class CompensatedPump(_Pump):
    """Pressure-compensated variable-displacement pump (quasi-static compensator).

    Ports: in, out (hydraulic), shaft (rotational).
    Displacement fraction eps(dp): 1 below the cut-off pressure rise dp_c, falling linearly to 0 at
    dp_c + band (dead-head), with parabolic corners of width 0.02 (C1, exact outside them):
        eps = ramp(z) - ramp(z - 1),  z = (dp_c + band - dp) / band
    Equations: Q = eps D omega - C_l dp;  torque = eps D dp / eta_m  (C_l as for hydraulic-pump).
    Parameters: those of hydraulic-pump, cutoff_pressure dp_c [Pa], band [Pa].
    """

    params = {**PUMP_PARAMS,
              "cutoff_pressure": Param("Pa", bounds=(0.0, None), strictly_positive=True,
                                       doc="pressure rise where the compensator starts to destroke"),
              "band": Param("Pa", bounds=(0.0, None), strictly_positive=True,
                            doc="pressure rise from cut-off to zero displacement")}

    def fraction(self, v, dp):
        z = (v["cutoff_pressure"] + v["band"] - dp) / v["band"]
        return smooth_ramp(z, 0.02) - smooth_ramp(z - 1.0, 0.02)


@register("relief-valve")
class ReliefValve(Component):
    """Direct-acting pressure relief valve, smooth cracking.

    Ports: in (protected line), out (tank).
    Equation (explicit flow): Q = k [ramp(dp - p_crack, w) + leakage dp],  dp = p_in - p_out,
    ramp(z, w) = max(z, 0) with a parabolic corner over |z| < w/2, w = 0.01 p_crack: above cracking
    the flow rises with the pressure-flow gradient k; below it only the leakage flows (C1 and
    strictly increasing in dp, so the valve never isolates a node).
    Parameters: cracking_pressure p_crack [Pa] (a pressure difference), gradient k [m^3/(s Pa)],
    leakage (fraction of k, default 1e-6). Outputs: Q [m^3/s], dp [Pa], Q_open [m^3/s] (the flow
    above the leakage, k ramp(dp - p_crack, w): exactly 0 while the valve is closed, so a monitor
    `max: 0` on it warns when the valve opens).
    Sizing rows: peak flow, peak opened flow.
    """

    ports = {"in": Port("hydraulic"), "out": Port("hydraulic")}
    params = {
        "cracking_pressure": Param("Pa", bounds=(0.0, None), strictly_positive=True, doc="cracking dp"),
        "gradient": Param("m^3/(s*Pa)", bounds=(0.0, None), strictly_positive=True,
                          doc="flow rise per pressure above cracking"),
        "leakage": Param("1", 1e-6, (0.0, 1.0), "closed-valve conductance as a fraction of the gradient"),
    }
    outputs = {"Q": Output("m^3/s", 1e-4), "dp": Output("Pa", 1e7),
               "Q_open": Output("m^3/s", 1e-4, "flow above the leakage (0 while closed)")}
    sizing = {"peak_flow": ("max_abs", "Q"), "peak_open_flow": ("max", "Q_open")}

    def evaluate(self, v) -> None:
        dp = v.port("in").p - v.port("out").p
        pc = v["cracking_pressure"]
        q_open = v["gradient"] * smooth_ramp(dp - pc, 0.01 * pc)
        q = q_open + v["gradient"] * v["leakage"] * dp
        v.flow("in", Q=q)
        v.flow("out", Q=-q)
        if v.outputs_wanted:  # outputs only: skipped inside the solve
            v.output("Q_open", q_open)
            v.output("Q", q)
            v.output("dp", dp)


CHARGED, EMPTY = 0, 1


@register("accumulator")
class Accumulator(Component):
    """Gas-charged (bladder or piston) accumulator with a polytropic gas and a precharge.

    Ports: a (hydraulic). Unknown: p_g [Pa], the gas pressure (differential; the gas volume
    V_g = V0 (p0 / p_g)^(1/n) follows from the polytropic law p_g V_g^n = p0 V0^n, the precharge
    p0 filling the whole shell V0). The pressure is the state rather than V_g: its Jacobian
    entries are of the size of the other pressures'.
    Neck (explicit flow into the oil side): Q = Cd A_n sqrt(2 / rho) signed_sqrt(p_a - p_g, dp_lam).
    Gas volume balance dV_g/dt = -Q, i.e. with dV_g/dt = -(V_g / (n p_g)) dp_g/dt:
        charged: (V_g / (n p_g)) dp_g/dt - Q = 0
        empty (oil side empty, bladder on its seat): dp_g/dt = 0, Q = 0.
    Events: empty (charged: p0 - p_g rises through 0): p_g := p0, mode empty;
            refill (empty: p_a - p0): mode charged.
    Parameters: volume V0 [m^3], precharge p0 [Pa], polytropic_index n (1 isothermal, 1.4 adiabatic),
    neck_area A_n [m^2], cd, dp_laminar [Pa].
    Outputs: gas_volume [m^3], oil_volume [m^3], Q [m^3/s].
    Trim: p_g steady (p_g = p_a); a trim below the precharge is outside the model.
    """

    ports = {"a": Port("hydraulic")}
    params = {
        "volume": Param("m^3", bounds=(0.0, None), strictly_positive=True, doc="shell (gas at precharge) volume"),
        "precharge": Param("Pa", bounds=(0.0, None), strictly_positive=True, doc="gas precharge pressure"),
        "polytropic_index": Param("1", 1.4, (1.0, 1.67), "gas polytropic exponent"),
        "neck_area": Param("m^2", 1e-4, (0.0, None), "oil port area", strictly_positive=True),
        "cd": Param("1", 0.7, (0.0, 1.0), "neck discharge coefficient", strictly_positive=True),
        "dp_laminar": Param("Pa", 1e4, (0.0, None), "laminar transition dp", strictly_positive=True),
    }
    unknowns = {"p_g": Unknown("Pa", 1e6, differential=True, init="precharge")}
    equations = {"gas": Equation("m^3/s", 1e-4)}
    outputs = {"gas_volume": Output("m^3", 1e-3), "oil_volume": Output("m^3", 1e-3), "Q": Output("m^3/s", 1e-4)}
    modes = ("charged", "empty")
    events = {"empty": Event("oil side empties"), "refill": Event("port pressure rises above the precharge")}

    def evaluate(self, v) -> None:
        pg = v["p_g"]
        if np.any(pg <= 0.0):
            raise DomainError("accumulator: non-positive gas pressure")
        p0, v0, n = v["precharge"], v["volume"], v["polytropic_index"]
        vg = v0 * (p0 / pg) ** (1.0 / n)
        port = v.port("a")
        charged = v.mode == CHARGED
        q = np.where(charged, orifice_flow(v["cd"] * v["neck_area"], port.rho, port.p - pg, v["dp_laminar"]), 0.0)
        rate = v.der("p_g")
        v.residual("gas", np.where(charged, vg / (n * pg) * rate - q, v0 / (n * p0) * rate))
        v.flow("a", Q=q)
        if v.outputs_wanted:  # outputs only: skipped inside the solve
            v.output("gas_volume", vg)
            v.output("oil_volume", v0 - vg)
            v.output("Q", q)
        v.event("empty", np.where(charged, p0 - pg, -1.0))
        v.event("refill", np.where(charged, -1.0, port.p - p0))

    def event_action(self, name: str, index: int, state) -> None:
        if name == "empty":
            state.mode[index] = EMPTY
            state.set("p_g", index, state.param("precharge", index))
        elif name == "refill":
            state.mode[index] = CHARGED


@register("hydraulic-line")
class HydraulicLine(Component):
    """Rigid hydraulic line or hose: laminar plus turbulent resistance, explicit and C1 through zero flow.

    Ports: a, b (hydraulic). No unknowns: the flow a -> b is the exact inverse of
        dp = R Q + K Q |Q|,  R = 128 mu L / (pi D^4) (Hagen-Poiseuille),
        K = (f L / D + k_minor) rho / (2 A^2),  A = pi D^2 / 4
    i.e.  Q = 2 dp / (R + sqrt(R^2 + 4 K |dp|)),  dp = p_a - p_b
    (linear, dQ/ddp = 1/R, at zero flow; the sum of the laminar and turbulent losses over-predicts
    the loss in transition). rho and mu are the means of the port nodes. The line's volume
    compliance is lumped into its end nodes (hydraulic-volume nodes).
    Parameters: length L [m], diameter D [m], friction_factor f (turbulent Darcy factor; default
    0.0316 is Blasius 0.316 Re^-1/4 at Re = 1e4, a smooth tube), k_minor.
    Outputs: Q [m^3/s], dp [Pa], Re [-].
    """

    ports = {"a": Port("hydraulic"), "b": Port("hydraulic")}
    params = {
        "length": Param("m", bounds=(0.0, None), strictly_positive=True, doc="line length"),
        "diameter": Param("m", bounds=(0.0, None), strictly_positive=True, doc="inner diameter"),
        "friction_factor": Param("1", 0.0316, (0.0, None), "turbulent Darcy friction factor"),
        "k_minor": Param("1", 0.0, (0.0, None), "sum of minor loss coefficients"),
    }
    outputs = {"Q": Output("m^3/s", 1e-4), "dp": Output("Pa", 1e5), "Re": Output("1", 1e3)}

    def evaluate(self, v) -> None:
        pa, pb = v.port("a"), v.port("b")
        d, length = v["diameter"], v["length"]
        area = 0.25 * np.pi * d * d
        rho = 0.5 * (pa.rho + pb.rho)
        mu = 0.5 * (pa.mu + pb.mu)
        r_lam = 128.0 * mu * length / (np.pi * d ** 4)
        k_turb = (v["friction_factor"] * length / d + v["k_minor"]) * rho / (2.0 * area * area)
        dp = pa.p - pb.p
        q = 2.0 * dp / (r_lam + np.sqrt(r_lam * r_lam + 4.0 * k_turb * np.abs(dp)))
        v.flow("a", Q=q)
        v.flow("b", Q=-q)
        if v.outputs_wanted:  # outputs only: skipped inside the solve
            v.output("Q", q)
            v.output("dp", dp)
            v.output("Re", np.abs(q) * d * rho / (area * mu))


@register("servo-valve")
class ServoValve(Component):
    """Four-way, critically lapped or underlapped servo valve with second-order spool dynamics.

    Ports: P (supply), T (return), A, B (to the actuator).
    Input: command u in [-1, 1] (the actuated input; +1 opens P->A and B->T fully).
    Unknowns: x (spool position, normalised to full opening), x_dot [1/s] (differential).
    Spool: dx/dt = x_dot;  dx_dot/dt = wn^2 (u - x) - 2 zeta wn x_dot.
    Metering openings (fraction of full land area), u0 the underlap:
        o_PA = o_BT = g(x + u0),  o_PB = o_AT = g(u0 - x),
        g(z) = leakage + (1 - leakage) ramp(z, 0.002)   (ramp: max(z, 0) with a parabolic corner)
    Each land is an orifice (C1 through zero, laminar below dp_laminar):
        Q_ij = Cd A o_ij sqrt(2 / rho) signed_sqrt(p_i - p_j, dp_laminar)
    Port flows into the valve: P: Q_PA + Q_PB;  T: -(Q_AT + Q_BT);  A: Q_AT - Q_PA;  B: Q_BT - Q_PB.
    At x = 0 the underlapped lands all pass the null (leakage) flow from P to T.
    Parameters: area A [m^2] (full-open land area), cd, underlap u0, leakage, dp_laminar [Pa],
    natural_frequency wn [rad/s], damping_ratio zeta.
    Outputs: Q_A, Q_B [m^3/s] (out of A and B to the load), Q_supply [m^3/s].
    """

    ports = {"P": Port("hydraulic"), "T": Port("hydraulic"), "A": Port("hydraulic"), "B": Port("hydraulic")}
    params = {
        "area": Param("m^2", bounds=(0.0, None), strictly_positive=True, doc="full-open metering area per land"),
        "cd": Param("1", 0.61, (0.0, 1.0), "discharge coefficient", strictly_positive=True),
        "underlap": Param("1", 0.0, (0.0, 0.5), "underlap, as a fraction of full spool travel"),
        "leakage": Param("1", 1e-4, (0.0, 1.0), "closed-land conductance as a fraction of full open"),
        "dp_laminar": Param("Pa", 1e4, (0.0, None), "laminar transition dp", strictly_positive=True),
        "natural_frequency": Param("rad/s", 600.0, (0.0, None), "spool natural frequency",
                                   strictly_positive=True),
        "damping_ratio": Param("1", 0.7, (0.0, None), "spool damping ratio"),
    }
    inputs = {"command": Input("1", 0.0, (-1.0, 1.0), "spool command, -1 to 1")}
    actuated = "command"
    unknowns = {"x": Unknown("1", 1.0, differential=True),
                "x_dot": Unknown("1/s", "natural_frequency", differential=True)}
    # divided by wn and wn^2: residuals of order one
    equations = {"spool_kinematics": Equation("1", 1.0), "spool_dynamics": Equation("1", 1.0)}
    outputs = {"Q_A": Output("m^3/s", 1e-4), "Q_B": Output("m^3/s", 1e-4), "Q_supply": Output("m^3/s", 1e-4)}

    def evaluate(self, v) -> None:
        x, xd = v["x"], v["x_dot"]
        wn = v["natural_frequency"]
        v.residual("spool_kinematics", (v.der("x") - xd) / wn)
        v.residual("spool_dynamics", v.der("x_dot") / (wn * wn) - (v["command"] - x)
                   + 2.0 * v["damping_ratio"] * xd / wn)
        leak, u0 = v["leakage"], v["underlap"]

        def opening(z):
            return leak + (1.0 - leak) * smooth_ramp(z, OPENING_SMOOTHING)

        p_p, p_t, p_a, p_b = (v.port(n).p for n in ("P", "T", "A", "B"))
        rho = v.port("P").rho
        cda, dpl = v["cd"] * v["area"], v["dp_laminar"]
        fwd, rev = opening(x + u0), opening(u0 - x)
        q_pa = orifice_flow(cda * fwd, rho, p_p - p_a, dpl)
        q_bt = orifice_flow(cda * fwd, rho, p_b - p_t, dpl)
        q_pb = orifice_flow(cda * rev, rho, p_p - p_b, dpl)
        q_at = orifice_flow(cda * rev, rho, p_a - p_t, dpl)
        v.flow("P", Q=q_pa + q_pb)
        v.flow("T", Q=-(q_at + q_bt))
        v.flow("A", Q=q_at - q_pa)
        v.flow("B", Q=q_bt - q_pb)
        if v.outputs_wanted:  # outputs only: skipped inside the solve
            v.output("Q_A", q_pa - q_at)
            v.output("Q_B", q_pb - q_bt)
            v.output("Q_supply", q_pa + q_pb)

"""networks/turbojet.yaml against Mattingly's turbojet cycle analysis (Elements of Gas Turbine Propulsion,
1996, ch. 7: the ideal turbojet, sec. 7.3, and the parametric cycle with component losses, sec. 7.4), in
closed form, written out here independently of the element code.

The network is run with `--set` overrides only (no special code path): the design-point solve puts the
compressor and turbine on their map design points, so their efficiencies are exactly the design values;
the nozzle expands ideally (p9 = p0). The closed forms take the network's own flight condition (T0, M0),
compressor pressure ratio pi_c and turbine inlet temperature Tt4, and give specific thrust F/m0 and
TSFC S = m_f/F, compared with (Fg - ram drag)/m0 and w_fuel/(Fg - ram drag) of the trimmed network
(measured agreement: 5e-14 ideal, 5e-13 parametric; the issue asks for 1e-8 and 1e-6).
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from hitecc.simulate import Simulation

NETWORK = Path(__file__).resolve().parents[2] / "networks" / "turbojet.yaml"
LHV = 42.8e6  # J/kg, Mattingly's h_PR for hydrocarbon fuel (18 400 Btu/lbm)
# the design point at Mach 2.5 as the steady run: PLA 100 and the flight Mach number held
# the unlit afterburner's 2 % loss is not part of Mattingly's dry turbojet
COMMON = ["inputs.pla={constant: 100}", "inputs.mach={constant: 2.5}", "elements.nozzle.expansion=ideal",
          "elements.ab1.dPqP_unlit=0",
          f"elements.burner.lhv={LHV}"]


def trimmed(overrides):
    result = Simulation.from_file(NETWORK, COMMON + overrides).run(steady=True)
    assert result.status == "ok", result.error
    return result.final


def network_cycle(f: dict) -> tuple[float, float]:
    thrust = f["elements.nozzle.thrust_gross"] - f["elements.inlet.ram_drag"]
    return thrust / f["elements.inlet.m_dot"], f["elements.burner.w_fuel"] / thrust


def test_ideal_turbojet_specific_thrust_and_tsfc():
    cp, gamma = 1004.5, 1.4
    f = trimmed([f"gas_model={{model: perfect, cp: {cp}, gamma: {gamma}}}", "elements.inlet.ram_law=none",
                 "elements.comp.design_eff=1", "elements.turb.design_eff=1", "elements.burner.dPqP=0",
                 "elements.burner.eta=1", "elements.burner.fuel_mass=neglected"])
    R = cp * (gamma - 1.0) / gamma
    T0, M0 = f["nodes.fs.T_amb"], f["nodes.fs.flight_mach"]
    pi_c, Tt4 = f["elements.comp.PR"], f["nodes.st4.Tt"]
    # Mattingly sec. 7.3, eqs. (7.9)-(7.12)
    a0 = math.sqrt(gamma * R * T0)
    tau_r = 1.0 + 0.5 * (gamma - 1.0) * M0 ** 2
    tau_lambda = Tt4 / T0
    tau_c = pi_c ** ((gamma - 1.0) / gamma)
    tau_t = 1.0 - tau_r / tau_lambda * (tau_c - 1.0)
    V9_a0 = math.sqrt(2.0 / (gamma - 1.0) * tau_lambda / (tau_r * tau_c) * (tau_r * tau_c * tau_t - 1.0))
    specific_thrust = a0 * (V9_a0 - M0)
    fuel_air = cp * T0 / LHV * (tau_lambda - tau_r * tau_c)
    tsfc = fuel_air / specific_thrust
    got_thrust, got_tsfc = network_cycle(f)
    assert got_thrust == pytest.approx(specific_thrust, rel=1e-8)
    assert got_tsfc == pytest.approx(tsfc, rel=1e-8)
    assert pi_c == pytest.approx(5.0, rel=1e-9)  # the design point: the map scaled to PR 5, R-line 2
    assert Tt4 == pytest.approx(1600.0, rel=1e-9)


def test_parametric_turbojet_with_two_gases_and_component_losses():
    cp_c, gamma_c, cp_t, gamma_t = 1004.0, 1.4, 1239.0, 1.3  # Mattingly's example values (sec. 7.4)
    eta_b, pi_b, eta_m, pi_d_max = 0.99, 0.96, 0.99, 0.98
    f = trimmed([f"gas_model={{model: two-gas, cp_cold: {cp_c}, gamma_cold: {gamma_c}, cp_hot: {cp_t}, "
                 f"gamma_hot: {gamma_t}}}", f"elements.inlet.pi_d={pi_d_max}", f"elements.burner.eta={eta_b}",
                 f"elements.burner.dPqP={1 - pi_b}", f"elements.turb.mech_eff={eta_m}"])
    R_c = cp_c * (gamma_c - 1.0) / gamma_c
    T0, M0 = f["nodes.fs.T_amb"], f["nodes.fs.flight_mach"]
    pi_c, Tt4 = f["elements.comp.PR"], f["nodes.st4.Tt"]
    eta_c, eta_t = f["elements.comp.eff"], f["elements.turb.eff"]
    pi_d = f["elements.inlet.recovery"]
    assert pi_d == pytest.approx(pi_d_max * (1.0 - 0.075 * (M0 - 1.0) ** 1.35), rel=1e-12)  # MIL-E-5008B
    # Mattingly sec. 7.4 (component efficiencies in place of polytropic ones; p9 = p0, pi_n = 1)
    a0 = math.sqrt(gamma_c * R_c * T0)
    V0 = a0 * M0
    tau_r = 1.0 + 0.5 * (gamma_c - 1.0) * M0 ** 2
    pi_r = tau_r ** (gamma_c / (gamma_c - 1.0))
    tau_lambda = cp_t * Tt4 / (cp_c * T0)
    tau_c = 1.0 + (pi_c ** ((gamma_c - 1.0) / gamma_c) - 1.0) / eta_c
    fuel_air = (tau_lambda - tau_r * tau_c) / (LHV * eta_b / (cp_c * T0) - tau_lambda)
    tau_t = 1.0 - 1.0 / (eta_m * (1.0 + fuel_air)) * tau_r / tau_lambda * (tau_c - 1.0)
    pi_t = (1.0 - (1.0 - tau_t) / eta_t) ** (gamma_t / (gamma_t - 1.0))
    pt9_p9 = pi_r * pi_d * pi_c * pi_b * pi_t
    Tt9 = Tt4 * tau_t
    V9 = math.sqrt(2.0 * cp_t * Tt9 * (1.0 - pt9_p9 ** (-(gamma_t - 1.0) / gamma_t)))
    specific_thrust = (1.0 + fuel_air) * V9 - V0
    tsfc = fuel_air / specific_thrust
    got_thrust, got_tsfc = network_cycle(f)
    assert got_thrust == pytest.approx(specific_thrust, rel=1e-6)
    assert got_tsfc == pytest.approx(tsfc, rel=1e-6)
    assert eta_c == pytest.approx(0.85, rel=1e-9) and eta_t == pytest.approx(0.89, rel=1e-9)

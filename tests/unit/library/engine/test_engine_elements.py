"""Gas-path elements trimmed in tiny networks against closed forms (and a burner against Cantera).

Each network is written to tmp_path and trimmed through the Python API (Simulation.run(steady=True)).
The calorically perfect gas (cp 1004.5 J/(kg K), gamma 1.4, R = cp (gamma - 1)/gamma) makes every
expectation a textbook formula written out here (Mattingly, Elements of Gas Turbine Propulsion;
Anderson, Modern Compressible Flow); the maps enter only through their table nodes (the interpolant
reproduces the nodes and the scaling passes exactly through the design point, docs/maps.md). The
nasa-frozen burner is checked against an energy balance solved with Cantera's own NASA data.
"""

from __future__ import annotations

import functools
import textwrap

import cantera as ct
import numpy as np
import pytest
from scipy.optimize import brentq

from hitecc.library.engine.fuel import lower_heating_value
from hitecc.simulate import Simulation

CP, GAMMA = 1004.5, 1.4
R = CP * (GAMMA - 1.0) / GAMMA
EXP = (GAMMA - 1.0) / GAMMA
P_STD, T_STD = 101325.0, 288.15
PERFECT = f"gas_model: {{model: perfect, cp: {CP}, gamma: {GAMMA}}}\n"
TIGHT = 1e-9


def trim(tmp_path, body: str, gas: str = PERFECT, overrides: list[str] | None = None) -> dict:
    """Trim the network (a YAML body of nodes/elements/...) and return the final values by path."""
    path = tmp_path / "net.yaml"
    # a Newton tolerance well below the checks' 1e-9 (the equation scales are sized for full engines)
    text = "format-version: 1\nname: t\n" + gas + textwrap.dedent(body) + "solver: {newton_tol: 1e-11}\n"
    path.write_text(text)
    result = Simulation.from_file(path, overrides).run(steady=True)
    assert result.status == "ok", result.error
    return result.final


def choked_flow(area, Pt, Tt, g=GAMMA, r=R):
    """A* Pt/sqrt(R Tt) sqrt(g) (2/(g+1))^((g+1)/(2(g-1))) (Anderson eq. 5.21)."""
    return area * Pt / np.sqrt(r * Tt) * np.sqrt(g) * (2.0 / (g + 1.0)) ** ((g + 1.0) / (2.0 * (g - 1.0)))


def area_ratio(M, g=GAMMA):
    """A/A* of the isentropic perfect gas at Mach M (Anderson eq. 5.20)."""
    return 1.0 / M * (2.0 / (g + 1.0) * (1.0 + 0.5 * (g - 1.0) * M * M)) ** ((g + 1.0) / (2.0 * (g - 1.0)))


def regularised_torque(power, omega, design_speed):
    """power/omega faded to zero at rest: power omega/(omega^2 + (1e-3 design_speed)^2) (turbomachines.py)."""
    eps = 1e-3 * design_speed
    return power * omega / (omega * omega + eps * eps)


# -- compressor ----------------------------------------------------------------------------------
# axi5 at its design point (Nc 1, R-line 2): Wc 30.0 lbm/s, PR 5.2, and on the surge line (R-line 1)
# Wc 28.6553 lbm/s, PR 5.9603 (library/maps/axi5.yaml, speed line Nc = 1).
AXI5_DESIGN = {"Wc": 30.0, "PR": 5.2}
AXI5_SURGE = {"Wc": 28.6553, "PR": 5.9603}


def compressor_net(Pt_in, Tt_in, PR, omega, design_Tt=300.0):
    return f"""
    nodes:
      st2: {{domain: gaspath, boundary: {{Pt: {Pt_in} Pa, Tt: {Tt_in} K}}}}
      st3: {{domain: gaspath, init: {{Pt: {PR * Pt_in} Pa, Tt: 500 K, far: 0}}}}
      out: {{domain: gaspath, boundary: {{Pt: {PR * Pt_in} Pa, Tt: 300 K}}}}
      shaft: {{domain: rotational, boundary: {{omega: {omega} rad/s}}}}
    elements:
      comp: {{type: compressor, ports: {{a: st2, b: st3, shaft: shaft}}, map: axi5, design_flow: 5 kg/s,
             design_PR: 5, design_eff: 0.85, design_speed: 2000 rad/s, design_Tt: {design_Tt} K}}
      exit: {{type: duct, ports: {{a: st3, b: out}}, dPqP: 0, m_nominal: 5 kg/s}}
    """


def test_compressor_at_its_design_point(tmp_path):
    Pt_in, Tt_in, omega = 120e3, 300.0, 2000.0
    f = trim(tmp_path, compressor_net(Pt_in, Tt_in, 5.0, omega))
    # corrected speed 1 and the design pressure ratio put the map on its design R-line
    assert f["elements.comp.Nc"] == pytest.approx(1.0, rel=TIGHT)
    assert f["elements.comp.rline"] == pytest.approx(2.0, rel=TIGHT)
    assert f["elements.comp.PR"] == pytest.approx(5.0, rel=TIGHT)
    assert f["elements.comp.eff"] == pytest.approx(0.85, rel=TIGHT)
    m = 5.0 * (Pt_in / P_STD) / np.sqrt(Tt_in / T_STD)  # design corrected flow at this inlet
    assert f["elements.comp.m_dot"] == pytest.approx(m, rel=TIGHT)
    Tt3 = Tt_in * (1.0 + (5.0 ** EXP - 1.0) / 0.85)
    assert f["nodes.st3.Tt"] == pytest.approx(Tt3, rel=TIGHT)
    assert f["nodes.st3.Pt"] == pytest.approx(5.0 * Pt_in, rel=TIGHT)
    power = m * CP * (Tt3 - Tt_in)
    assert f["elements.comp.power"] == pytest.approx(power, rel=TIGHT)
    # torque = m cp dTt / omega, within the documented 1e-6 zero-speed fade at the design speed
    assert f["elements.comp.torque"] == pytest.approx(power / omega, rel=2e-6)
    assert f["elements.comp.torque"] == pytest.approx(regularised_torque(power, omega, 2000.0), rel=TIGHT)
    # surge margin at constant speed from the map nodes: SM = (PR_s/PR_op)(Wc_op/Wc_s) - 1
    s_pr = (5.0 - 1.0) / (AXI5_DESIGN["PR"] - 1.0)
    pr_surge = 1.0 + s_pr * (AXI5_SURGE["PR"] - 1.0)
    sm = pr_surge / 5.0 * AXI5_DESIGN["Wc"] / AXI5_SURGE["Wc"] - 1.0
    assert f["elements.comp.surge_margin"] == pytest.approx(sm, rel=1e-9)
    assert f["elements.comp.off_map_speed"] == 0.0 and f["elements.comp.off_map_line"] == 0.0


def test_compressor_corrected_speed_follows_the_inlet_temperature(tmp_path):
    # off design: a hotter inlet at the design mechanical speed runs at Nc = sqrt(design_Tt / Tt_in);
    # the corrected flow and the exit temperature follow from the map's PR and efficiency there
    Pt_in, Tt_in, omega = 90e3, 330.0, 2000.0
    f = trim(tmp_path, compressor_net(Pt_in, Tt_in, 4.0, omega))
    assert f["elements.comp.Nc"] == pytest.approx(np.sqrt(300.0 / Tt_in), rel=TIGHT)
    wc = f["elements.comp.m_dot"] * np.sqrt(Tt_in / T_STD) / (Pt_in / P_STD)
    assert f["elements.comp.Wc"] == pytest.approx(wc, rel=TIGHT)
    eff = f["elements.comp.eff"]
    assert f["nodes.st3.Tt"] == pytest.approx(Tt_in * (1.0 + (4.0 ** EXP - 1.0) / eff), rel=TIGHT)


# -- turbine -------------------------------------------------------------------------------------
def turbine_net(Pt_in, Tt_in, PR, omega):
    return f"""
    nodes:
      st4: {{domain: gaspath, section: hot, boundary: {{Pt: {Pt_in} Pa, Tt: {Tt_in} K, far: 0.02}}}}
      st5: {{domain: gaspath, section: hot, init: {{Pt: {Pt_in / PR} Pa, Tt: 1200 K, far: 0.02}}}}
      out: {{domain: gaspath, section: hot, boundary: {{Pt: {Pt_in / PR} Pa, Tt: 900 K}}}}
      shaft: {{domain: rotational, boundary: {{omega: {omega} rad/s}}}}
    elements:
      turb: {{type: turbine, ports: {{a: st4, b: st5, shaft: shaft}}, map: hpt1269, design_flow: 2 kg/s,
             design_PR: 2.5, design_eff: 0.89, design_speed: 3000 rad/s, design_Tt: 1500 K, mech_eff: 0.98,
             init: {{pr_map: 5.5}}}}
      exit: {{type: duct, ports: {{a: st5, b: out}}, dPqP: 0, m_nominal: 10 kg/s}}
    """


def test_turbine_at_its_design_point(tmp_path):
    Pt_in, Tt_in, omega, PR = 1.0e6, 1500.0, 3000.0, 2.5
    f = trim(tmp_path, turbine_net(Pt_in, Tt_in, PR, omega))
    assert f["elements.turb.Np"] == pytest.approx(1.0, rel=TIGHT)
    assert f["elements.turb.pr_map"] == pytest.approx(6.0, rel=TIGHT)  # the map's design PR parameter
    assert f["elements.turb.PR"] == pytest.approx(PR, rel=TIGHT)
    assert f["elements.turb.eff"] == pytest.approx(0.89, rel=TIGHT)
    m = 2.0 * (Pt_in / P_STD) / np.sqrt(Tt_in / T_STD)
    assert f["elements.turb.m_dot"] == pytest.approx(m, rel=TIGHT)
    Tt5 = Tt_in * (1.0 - 0.89 * (1.0 - PR ** -EXP))
    assert f["nodes.st5.Tt"] == pytest.approx(Tt5, rel=TIGHT)
    assert f["nodes.st5.far"] == pytest.approx(0.02, rel=TIGHT)
    power = m * CP * (Tt_in - Tt5)
    assert f["elements.turb.power"] == pytest.approx(power, rel=TIGHT)
    shaft = 0.98 * power / omega  # Mattingly's mechanical efficiency on the shaft
    assert f["elements.turb.torque"] == pytest.approx(shaft, rel=2e-6)
    assert f["elements.turb.torque"] == pytest.approx(0.98 * regularised_torque(power, omega, 3000.0), rel=TIGHT)


# -- burner --------------------------------------------------------------------------------------
def burner_net(Pt3, Tt3, w, eta, lhv="lhv: 43 MJ/kg,", tank_T=300.0):
    return f"""
    nodes:
      st3: {{domain: gaspath, boundary: {{Pt: {Pt3} Pa, Tt: {Tt3} K}}}}
      st4: {{domain: gaspath, section: hot, init: {{Pt: {0.96 * Pt3} Pa, Tt: 1500 K, far: 0.02}}}}
      ambient: {{domain: gaspath, boundary: {{Pt: 100 kPa, Tt: 288 K}}}}
      tank: {{domain: liquid, fluid: n-dodecane, boundary: {{p: {Pt3} Pa, T: {tank_T} K}}}}
      manifold: {{domain: liquid, fluid: n-dodecane, init: {{p: {Pt3} Pa, T: {tank_T} K}}}}
    elements:
      burner: {{type: burner, ports: {{a: st3, b: st4, fuel: manifold}}, dPqP: 0.04, eta: {eta}, {lhv}
               m_nominal: 5 kg/s, w_nominal: 0.1 kg/s}}
      nozzle: {{type: cd-nozzle, ports: {{a: st4, b: ambient}}, throat_area: 0.01 m^2, exit_area: 0.015 m^2,
               m_nominal: 5 kg/s}}
      metering: {{type: fuel-metering, ports: {{in: tank, out: manifold}}, flow: {w} kg/s, w_nominal: 0.1 kg/s}}
    """


def test_burner_energy_balance_perfect_gas(tmp_path):
    Pt3, Tt3, w, eta, lhv = 1.0e6, 800.0, 0.1, 0.98, 43e6
    f = trim(tmp_path, burner_net(Pt3, Tt3, w, eta))
    m = f["elements.burner.m_dot"]
    assert f["elements.burner.w_fuel"] == pytest.approx(w, rel=TIGHT)
    assert f["nodes.st4.Pt"] == pytest.approx(0.96 * Pt3, rel=TIGHT)
    # m cp T3 + eta w LHV = (m + w) cp T4
    Tt4 = (m * CP * Tt3 + eta * w * lhv) / ((m + w) * CP)
    assert f["nodes.st4.Tt"] == pytest.approx(Tt4, rel=TIGHT)
    assert f["nodes.st4.far"] == pytest.approx(w / m, rel=TIGHT)
    assert f["elements.burner.heat_release"] == pytest.approx(eta * w * lhv, rel=TIGHT)
    # and the choked nozzle downstream passes the air plus the fuel
    assert f["elements.nozzle.m_dot"] == pytest.approx(m + w, rel=TIGHT)
    assert m + w == pytest.approx(choked_flow(0.01, 0.96 * Pt3, Tt4), rel=TIGHT)


# Cantera's NASA data, composition written here: USSA76 dry air (N2, O2, Ar, CO2 mole fractions,
# renormalised) and Jet-A as C12H23 burnt completely to CO2 and H2O.
AIR_X = {"N2": 0.78084, "O2": 0.209476, "Ar": 0.00934, "CO2": 0.000314}


M_FUEL = 12 * 12.011 + 23 * 1.008  # kg/kmol of C12H23 with Cantera's element weights


@functools.cache
def cantera_species():
    table = {s.name: s for s in ct.Species.list_from_file("nasa_gas.yaml")}
    gas = ct.Solution(thermo="ideal-gas", species=[table[n] for n in ("N2", "O2", "Ar", "CO2", "H2O")])
    liquid = {s.name: s for s in ct.Species.list_from_file("nasa_condensed.yaml")}["Jet-A(L)"]
    return gas, liquid


def cantera_mixtures(far: float) -> tuple[object, dict, dict, float]:
    """(Cantera gas, air mass fractions, products of far kg fuel per kg air burnt completely, h_fuel):
    C12H23 + 17.75 O2 -> 12 CO2 + 11.5 H2O; h_fuel the NASA liquid Jet-A at 298.15 K [J/kg]."""
    gas, liquid = cantera_species()
    assert liquid.composition == {"C": 12.0, "H": 23.0}
    total = sum(AIR_X.values())
    gas.TPX = 300.0, 1e5, {k: v / total for k, v in AIR_X.items()}
    y_air = dict(zip(gas.species_names, gas.Y, strict=True))
    mw = dict(zip(gas.species_names, gas.molecular_weights, strict=True))
    n_f = far / M_FUEL  # kmol fuel per kg air
    y = dict(y_air)
    y["O2"] -= n_f * (12 + 23 / 4) * mw["O2"]
    y["CO2"] += n_f * 12 * mw["CO2"]
    y["H2O"] += n_f * 11.5 * mw["H2O"]
    assert sum(y.values()) == pytest.approx(1.0 + far, rel=1e-12)  # mass per kg air
    y = {k: v / (1.0 + far) for k, v in y.items()}
    return gas, y_air, y, liquid.thermo.h(298.15) / M_FUEL


def cantera_h(gas, T, Y) -> float:
    gas.TPY = T, 1e5, Y
    return gas.enthalpy_mass


def cantera_flame_T(T3, far):
    """T4 with (1 + f) h_products(T4) = h_air(T3) + f h_JetA(L)(298.15 K), all from Cantera's data."""
    gas, y_air, y_prod, h_fuel = cantera_mixtures(far)
    target = (cantera_h(gas, T3, y_air) + far * h_fuel) / (1.0 + far)
    return brentq(lambda T: cantera_h(gas, T, y_prod) - target, 500.0, 3000.0, xtol=1e-12), h_fuel


def test_burner_energy_balance_nasa_frozen_against_cantera(tmp_path):
    from hitecc.library.gas.thermo import get_gas_model

    # fuel supplied at 298.15 K at the chamber pressure: it brings exactly h_f of Jet-A(L)
    Pt3, Tt3, w = 1.0e6, 800.0, 0.1
    f = trim(tmp_path, burner_net(Pt3, Tt3, w, 1.0, lhv="", tank_T=298.15),
             gas="gas_model: {model: nasa-frozen, fuel: jet-a}\n")
    far = f["elements.metering.m_dot"] / f["elements.burner.m_dot"]
    assert f["nodes.st4.far"] == pytest.approx(far, rel=TIGHT)
    T4_ct, h_fuel = cantera_flame_T(Tt3, far)
    Tt4 = f["nodes.st4.Tt"]
    assert Tt4 == pytest.approx(T4_ct, rel=1e-9)  # two implementations of the same NASA polynomials
    # the model's own adiabatic balance closes to the solver tolerance with Cantera's liquid enthalpy
    gas = get_gas_model("nasa-frozen", fuel="jet-a")
    lhs = (1.0 + far) * gas.h(Tt4, far)
    rhs = gas.h(Tt3, 0.0) + far * h_fuel
    assert lhs == pytest.approx(rhs, abs=1e-9 * far * 43e6)
    # the heating value the burner uses: the published Jet-A LHV (43.2 MJ/kg) within 1 %
    assert f["elements.burner.lhv_used"] == pytest.approx(43.2e6, rel=0.01)


def test_jet_a_lower_heating_value_from_cantera():
    """LHV = [h_air + f h_fuel(L) - (1 + f) h_products] / f at 298.15 K, water as vapour."""
    far = 0.01
    gas, y_air, y_prod, h_fuel = cantera_mixtures(far)
    T = 298.15
    lhv_ct = (cantera_h(gas, T, y_air) + far * h_fuel - (1.0 + far) * cantera_h(gas, T, y_prod)) / far
    assert lhv_ct == pytest.approx(43.2e6, rel=0.01)
    assert lower_heating_value("nasa-frozen", "jet-a") == pytest.approx(lhv_ct, rel=1e-6)


# -- nozzle --------------------------------------------------------------------------------------
def nozzle_net(Pt, Tt, p0, A8, A9):
    return f"""
    nodes:
      st7: {{domain: gaspath, section: hot, boundary: {{Pt: {Pt} Pa, Tt: {Tt} K}}}}
      ambient: {{domain: gaspath, boundary: {{Pt: {p0} Pa, Tt: 288 K}}}}
    elements:
      nozzle: {{type: cd-nozzle, ports: {{a: st7, b: ambient}}, throat_area: {A8} m^2, exit_area: {A9} m^2,
               m_nominal: 5 kg/s}}
    """


def test_choked_nozzle_flow_and_thrust(tmp_path):
    Pt, Tt, p0, A8, A9 = 500e3, 900.0, 60e3, 0.01, 0.02
    f = trim(tmp_path, nozzle_net(Pt, Tt, p0, A8, A9))
    m = choked_flow(A8, Pt, Tt)
    assert f["elements.nozzle.m_dot"] == pytest.approx(m, rel=TIGHT)
    assert f["elements.nozzle.mach_throat"] == pytest.approx(1.0, rel=1e-9)
    # supersonic exit at A9/A8 = 2 (isentropic, independent area-Mach inversion)
    M9 = brentq(lambda M: area_ratio(M) - A9 / A8, 1.0001, 5.0, xtol=1e-14)
    T9 = Tt / (1.0 + 0.5 * (GAMMA - 1.0) * M9 ** 2)
    p9 = Pt * (T9 / Tt) ** (1.0 / EXP)
    V9 = M9 * np.sqrt(GAMMA * R * T9)
    assert p9 < p0  # over-expanded
    assert f["elements.nozzle.regime"] == 2.0
    assert f["elements.nozzle.mach_exit"] == pytest.approx(M9, rel=1e-9)
    assert f["elements.nozzle.p_exit"] == pytest.approx(p9, rel=1e-9)
    assert f["elements.nozzle.thrust_gross"] == pytest.approx(m * V9 + (p9 - p0) * A9, rel=1e-9)
    assert f["elements.nozzle.npr"] == pytest.approx(Pt / p0, rel=1e-12)


def test_unchoked_nozzle_flow_is_the_isentropic_exit_at_ambient(tmp_path):
    Pt, Tt, p0, A8, A9 = 120e3, 600.0, 100e3, 0.01, 0.012
    f = trim(tmp_path, nozzle_net(Pt, Tt, p0, A8, A9))
    T9 = Tt * (p0 / Pt) ** EXP
    V9 = np.sqrt(2.0 * CP * (Tt - T9))
    m = A9 * p0 / (R * T9) * V9
    assert m < 0.99 * choked_flow(A8, Pt, Tt)  # well away from the choking blend
    assert f["elements.nozzle.m_dot"] == pytest.approx(m, rel=TIGHT)
    assert f["elements.nozzle.regime"] == 0.0
    assert f["elements.nozzle.p_exit"] == pytest.approx(p0, rel=1e-9)
    assert f["elements.nozzle.V_exit"] == pytest.approx(V9, rel=1e-9)
    assert f["elements.nozzle.mach_exit"] == pytest.approx(V9 / np.sqrt(GAMMA * R * T9), rel=1e-9)
    assert f["elements.nozzle.thrust_gross"] == pytest.approx(m * V9, rel=1e-9)


# -- flight condition, ram inlet, duct ---------------------------------------------------------------
def test_flight_inlet_duct_on_the_constant_q_trajectory(tmp_path):
    mach, q = 2.5, 47.9e3
    body = f"""
    nodes:
      fs: {{domain: gaspath, model: gaspath-flight, trajectory: constant-q, boundary: {{mach: {mach}, q: {q} Pa}}}}
      st2: {{domain: gaspath, init: {{Pt: 160 kPa, Tt: 490 K, far: 0}}}}
      st3: {{domain: gaspath, init: {{Pt: 150 kPa, Tt: 490 K, far: 0}}}}
      ambient: {{domain: gaspath, boundary: {{Pt: {{from: nodes.fs.p_amb}}, Tt: 216.65 K}}}}
    elements:
      inlet: {{type: ram-inlet, ports: {{a: fs, b: st2}}, mach: {{from: nodes.fs.flight_mach}},
              V0: {{from: nodes.fs.V0}}, m_nominal: 5 kg/s}}
      duct: {{type: duct, ports: {{a: st2, b: st3}}, dPqP: 0.05, m_nominal: 5 kg/s}}
      nozzle: {{type: cd-nozzle, ports: {{a: st3, b: ambient}}, throat_area: 0.01 m^2, exit_area: 0.03 m^2,
               m_nominal: 5 kg/s}}
    """
    f = trim(tmp_path, body)
    # constant q = 0.7 p0 M^2 gives p0; q = 47.9 kPa at Mach 2.5 lies in the isothermal US76 layer
    # (11-20 km geopotential), T0 = 216.65 K
    p0 = q / (0.7 * mach ** 2)
    T0 = 216.65
    assert f["nodes.fs.p_amb"] == pytest.approx(p0, rel=1e-12)
    assert f["nodes.fs.T_amb"] == pytest.approx(T0, rel=1e-12)
    # the altitude: inverse of the isothermal layer above the 11 km base (22632.06 Pa, US76 table)
    r_air, g0, r0 = 8314.32 / 28.9644, 9.80665, 6356766.0
    H = 11000.0 + r_air * T0 / g0 * np.log(22632.06 / p0)
    assert f["nodes.fs.flight_altitude"] == pytest.approx(r0 * H / (r0 - H), abs=1.0)
    Tt0 = T0 * (1.0 + 0.2 * mach ** 2)
    Pt0 = p0 * (1.0 + 0.2 * mach ** 2) ** 3.5
    assert f["nodes.fs.Tt"] == pytest.approx(Tt0, rel=TIGHT)
    assert f["nodes.fs.Pt"] == pytest.approx(Pt0, rel=TIGHT)
    V0 = mach * np.sqrt(GAMMA * R * T0)
    assert f["nodes.fs.V0"] == pytest.approx(V0, rel=1e-12)
    assert f["nodes.fs.dynamic_pressure"] == pytest.approx(q, rel=1e-12)
    # MIL-E-5008B recovery, Pt2 = eta_r Pt0; adiabatic
    eta = 1.0 - 0.075 * (mach - 1.0) ** 1.35
    assert f["elements.inlet.recovery"] == pytest.approx(eta, rel=1e-12)
    assert f["nodes.st2.Pt"] == pytest.approx(eta * Pt0, rel=TIGHT)
    assert f["nodes.st2.Tt"] == pytest.approx(Tt0, rel=TIGHT)
    # duct: Pt_b = (1 - dPqP) Pt_a
    assert f["nodes.st3.Pt"] == pytest.approx(0.95 * eta * Pt0, rel=TIGHT)
    assert f["elements.duct.pressure_ratio"] == pytest.approx(0.95, rel=TIGHT)
    # the choked nozzle sets the flow; ram drag = m V0
    m = choked_flow(0.01, 0.95 * eta * Pt0, Tt0)
    assert f["elements.inlet.m_dot"] == pytest.approx(m, rel=TIGHT)
    assert f["elements.duct.m_dot"] == pytest.approx(m, rel=TIGHT)
    assert f["elements.inlet.ram_drag"] == pytest.approx(m * V0, rel=TIGHT)


def test_volume_between_two_choked_nozzles(tmp_path):
    """A gaspath-volume fed by a choked nozzle and emptied by another trims to
    Pt_v = Pt_in A_in/A_out (both choked, adiabatic: Tt_v = Tt_in) and holds Pt_v V/(R Tt_v)."""
    Pt_in, Tt_in, A_in, A_out = 500e3, 900.0, 0.01, 0.02
    body = f"""
    nodes:
      supply: {{domain: gaspath, boundary: {{Pt: {Pt_in} Pa, Tt: {Tt_in} K, far: 0.01}}}}
      plenum: {{domain: gaspath, storage: {{volume: 0.2 m^3}}, init: {{Pt: 240 kPa, Tt: 880 K, far: 0.005}}}}
      ambient: {{domain: gaspath, boundary: {{Pt: 50 kPa, Tt: 288 K}}}}
    elements:
      feed: {{type: cd-nozzle, ports: {{a: supply, b: plenum}}, throat_area: {A_in} m^2,
             exit_area: {1.5 * A_in} m^2, m_nominal: 5 kg/s}}
      vent: {{type: cd-nozzle, ports: {{a: plenum, b: ambient}}, throat_area: {A_out} m^2,
             exit_area: {1.5 * A_out} m^2, m_nominal: 5 kg/s}}
    """
    f = trim(tmp_path, body)
    Pt_v = Pt_in * A_in / A_out
    assert f["nodes.plenum.Pt"] == pytest.approx(Pt_v, rel=TIGHT)
    assert f["nodes.plenum.Tt"] == pytest.approx(Tt_in, rel=TIGHT)
    assert f["nodes.plenum.far"] == pytest.approx(0.01, rel=TIGHT)
    assert f["elements.feed.m_dot"] == pytest.approx(choked_flow(A_in, Pt_in, Tt_in), rel=TIGHT)
    assert f["elements.vent.m_dot"] == pytest.approx(f["elements.feed.m_dot"], rel=TIGHT)
    assert f["nodes.plenum.mass"] == pytest.approx(Pt_v * 0.2 / (R * Tt_in), rel=TIGHT)


def test_choked_convergent_nozzle_passes_the_choked_flow(tmp_path):
    Pt, Tt, p0, A8 = 500e3, 900.0, 100e3, 0.01  # NPR 5, far above the critical 1.893
    f = trim(tmp_path, nozzle_net(Pt, Tt, p0, A8, A8))
    assert f["elements.nozzle.m_dot"] == pytest.approx(choked_flow(A8, Pt, Tt), rel=1e-6)

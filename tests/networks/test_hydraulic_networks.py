"""Network-level checks of the hydraulic networks, against balances written here from recorded variables.

- Flow balance (networks/nozzle_flap_actuator.yaml, networks/inlet_actuators.yaml), at every output time:
      flow into the cylinders = pump delivery - servo bypass - relief flow - accumulator flow
                                - compression of the supply and hose volumes
  the servo bypass being the part of its supply flow that does not go to the cap side (Q_supply - Q_A),
  the compression flows the volumes' (V / beta) dp/dt. Every term is a recorded variable. The recorded
  samples between steps come from the BDF's dense output (the node balances hold exactly only at the
  steps), so the balance holds to the interpolation error (2e-4 of the peak pump flow at rtol 1e-4) in
  the run, to 1e-9 at the trimmed start and to Newton's tolerance (1e-6) at the final step.
- Power balance in a constant-velocity phase (a cylinder pushing a constant load from a servo valve at a
  fixed opening, trimmed with the piston velocity steady, written here): pump hydraulic power =
  mechanical power out + losses, each loss computed here from recorded pressures and flows (servo
  lands from its port flows and pressures, line and relief Q dp, cylinder ports Q dp, seal friction
  and internal leakage from the parameters), plus the boost pressure's work on the single-rod
  cylinder's net intake. To 1e-6.
- Supply-pressure sag of the inlet when all three flaps move at once vs the LS cowl alone (overrides).
- Sizing rows and warnings (relief opening, cylinder stall) in the JSON summary.
- Both pumps on a dc motor and battery, open loop on speed: the speed droops by less than 3 %, and the
  pack's energy drawn is the integral of its recorded terminal power.
"""

from __future__ import annotations

import json
import textwrap

import numpy as np
import pytest

from hitecc.cli.main import main
from hitecc.simulate import Simulation

FLAPS = ("ramp", "ls_cowl", "hs_cowl")


@pytest.fixture(scope="module")
def nozzle(networks_dir):
    r = Simulation.from_file(networks_dir / "nozzle_flap_actuator.yaml").run()
    assert r.status == "ok", r.error
    return r


@pytest.fixture(scope="module")
def inlet(networks_dir):
    r = Simulation.from_file(networks_dir / "inlet_actuators.yaml").run()
    assert r.status == "ok", r.error
    return r


@pytest.fixture(scope="module")
def inlet_one(networks_dir):
    """Only the low-speed cowl moves: the ramp and HS cowl schedules are held at Mach 2.5."""
    r = Simulation.from_file(networks_dir / "inlet_actuators.yaml",
                             overrides=["controls.ramp_schedule.u=2.5", "controls.hs_cowl_schedule.u=2.5"]).run()
    assert r.status == "ok", r.error
    return r


def supply_side(r, servos):
    """pump delivery - servo bypass - relief - accumulator - supply compression, from recorded variables."""
    bypass = sum(r[f"elements.{s}.Q_supply"] - r[f"elements.{s}.Q_A"] for s in servos)
    return (r["elements.pump.Q"] - bypass - r["elements.relief.Q"] - r["elements.accumulator.Q"]
            - r["nodes.supply.compression_flow"])


def test_nozzle_flow_into_the_cylinder_balances_the_supply(nozzle):
    r = nozzle
    into_cylinder = r["elements.actuator.Q_a"] + r["nodes.cyl_a.compression_flow"]
    scale = np.max(np.abs(r["elements.pump.Q"]))
    err = np.abs(into_cylinder - supply_side(r, ["servo"])) / scale
    assert np.max(err) < 1e-3 and err[0] < 1e-9 and err[-1] < 1e-6, (np.max(err), err[0], err[-1])
    assert np.max(np.abs(r["elements.actuator.Q_a"])) > 0.5 * scale  # the check is not vacuous


def test_inlet_flow_into_the_cylinders_balances_the_shared_supply(inlet):
    r = inlet
    into = sum(r[f"elements.{f}_actuator.Q_a"] + r[f"nodes.{f}_a.compression_flow"] for f in FLAPS)
    scale = np.max(np.abs(r["elements.pump.Q"]))
    err = np.abs(into - supply_side(r, [f"{f}_servo" for f in FLAPS])) / scale
    assert np.max(err) < 1e-3 and err[0] < 1e-9 and err[-1] < 1e-6, (np.max(err), err[0], err[-1])


@pytest.mark.parametrize("network", ["nozzle", "inlet"])
def test_pump_on_the_motor_runs_open_loop(network, request):
    r = request.getfixturevalue(network)
    speed = r["nodes.motor.omega"]
    # constant duty command, no speed loop: the speed droops when the pump strokes up, by at most a few %
    assert np.all(np.abs(speed / (2 * np.pi * 100.0) - 1.0) < 0.03)
    assert np.ptp(speed) > 0.1
    # the pack's energy drawn is the integral of its terminal power (trapezoid over the output times)
    energy = np.trapezoid(r["elements.pack.power"], r.times)
    assert r["elements.pack.energy"][-1] - r["elements.pack.energy"][0] == pytest.approx(energy, rel=1e-3)


# --- power balance at constant velocity --------------------------------------------------------------

P_RES, F_LOAD, A1, A2 = 3e5, -6000.0, 10e-4, 6e-4
FC, CV, VS, CLEAK = 150.0, 2000.0, 2e-3, 1e-13
CONSTANT_VELOCITY = f"""\
    format-version: 1
    name: power_balance
    nodes:
      reservoir: {{domain: hydraulic, boundary: {{p: {P_RES}}}}}
      shaft: {{domain: rotational, boundary: {{omega: 6000 rpm}}}}
      supply: {{domain: hydraulic, storage: {{volume: 0.5 L}}, init: {{p: 205 bar}}}}
      return: {{domain: hydraulic, init: {{p: 4 bar}}}}
      cyl_a: {{domain: hydraulic, storage: {{volume: 0.05 L}}, init: {{p: 100 bar}}}}
      cyl_b: {{domain: hydraulic, storage: {{volume: 0.05 L}}, init: {{p: 10 bar}}}}
    elements:
      pump: {{type: hydraulic-pump-compensated, ports: {{in: reservoir, out: supply, shaft: shaft}},
             displacement: 2 cm^3/revolution, rated_pressure: 210 bar, rated_speed: 6000 rpm,
             volumetric_efficiency: 0.93, mechanical_efficiency: 0.88, cutoff_pressure: 200 bar, band: 10 bar}}
      relief: {{type: relief-valve, ports: {{in: supply, out: reservoir}}, cracking_pressure: 230 bar,
               gradient: 5e-11 m^3/(s*Pa)}}
      accumulator: {{type: accumulator, ports: {{a: supply}}, volume: 1 L, precharge: 100 bar,
                    init: {{p_g: 205 bar}}}}
      return_line: {{type: hydraulic-line, ports: {{a: return, b: reservoir}}, length: 2 m, diameter: 6 mm}}
      servo: {{type: servo-valve, ports: {{P: supply, T: return, A: cyl_a, B: cyl_b}}, area: 1.5 mm^2,
              underlap: 0.01, natural_frequency: 400 rad/s, damping_ratio: 0.7, command: 0.4}}
      cyl: {{type: hydraulic-cylinder, ports: {{A: cyl_a, B: cyl_b}}, mass: 20 kg, area_a: {A1}, area_b: {A2},
            stroke: 2 m, leakage: {CLEAK}, coulomb_friction: {FC}, viscous_friction: {CV}, friction_velocity: {VS},
            force: {F_LOAD}, init: {{x: 0.1 m, v: 0.05, p_a: 100 bar, p_b: 10 bar}}, trim: {{x: freeze, v: steady}}}}
    solver: {{t_end: 1.5 s, rtol: 1e-6, output_interval: 0.01 s}}
    """


def test_power_balance_at_constant_velocity(tmp_path):
    path = tmp_path / "power_balance.yaml"
    path.write_text(textwrap.dedent(CONSTANT_VELOCITY))
    r = Simulation.from_file(path).run()
    assert r.status == "ok", r.error
    late = r.times >= 0.5  # trimmed with the velocity steady: constant velocity from the start
    g = {name: r[name][late] for name in r.names}
    v = g["elements.cyl.v"]
    assert np.ptp(v) < 1e-9 * np.max(np.abs(v)) and np.min(v) > 0.01  # a constant-velocity phase
    p = {n: g[f"nodes.{n}.p"] for n in ("supply", "return", "cyl_a", "cyl_b", "reservoir")}
    pa, pb = g["elements.cyl.p_a"], g["elements.cyl.p_b"]
    qa, qb = g["elements.cyl.Q_a"], g["elements.cyl.Q_b"]
    q_sup, q_a, q_b = g["elements.servo.Q_supply"], g["elements.servo.Q_A"], g["elements.servo.Q_B"]
    q_t = q_sup - q_a - q_b
    q_pump, q_relief, q_line = g["elements.pump.Q"], g["elements.relief.Q"], g["elements.return_line.Q"]
    delivered = q_pump * (p["supply"] - p["reservoir"])
    mechanical = -F_LOAD * v
    losses = {
        "servo lands": p["supply"] * q_sup - p["return"] * q_t - p["cyl_a"] * q_a - p["cyl_b"] * q_b,
        "return line": q_line * (p["return"] - p["reservoir"]),
        "relief": q_relief * (p["supply"] - p["reservoir"]),
        "cylinder ports": qa * (p["cyl_a"] - pa) + qb * (p["cyl_b"] - pb),
        "internal leakage": CLEAK * (pa - pb) ** 2,
        "seal friction": (FC * np.tanh(v / VS) + CV * v) * v,
    }
    # the reservoir's boost pressure pushes the oil the single-rod cylinder takes in, (A1 - A2) v
    boost = P_RES * (q_pump - q_relief - q_line)
    np.testing.assert_allclose(q_pump - q_relief - q_line, (A1 - A2) * v, rtol=1e-6)
    balance = mechanical + sum(losses.values()) - boost
    np.testing.assert_allclose(balance, delivered, rtol=1e-6)
    assert np.min(losses["servo lands"]) > 0.1 * np.max(delivered)  # the loss terms matter at 1e-6
    assert np.min(mechanical) > 0.1 * np.max(delivered)


# --- the inlet's shared supply -----------------------------------------------------------------------

def sag(r):
    p = r["nodes.supply.p"]
    return p[0] - np.min(p)


def test_supply_sags_more_when_all_three_flaps_move(inlet, inlet_one):
    for f in ("ramp", "hs_cowl"):  # the variant holds these two
        assert np.ptp(inlet_one[f"nodes.{f}.theta"]) < 1e-3 < np.ptp(inlet[f"nodes.{f}.theta"])
    assert np.ptp(inlet_one["nodes.ls_cowl.theta"]) == pytest.approx(np.ptp(inlet["nodes.ls_cowl.theta"]), rel=0.02)
    s_all, s_one = sag(inlet), sag(inlet_one)
    assert s_all > 1.8 * s_one > 2e5
    # all three together take the pump to full stroke and draw on the accumulator; one alone does not
    assert np.max(inlet["elements.pump.displacement_fraction"]) > 0.98
    assert np.max(inlet_one["elements.pump.displacement_fraction"]) < 0.8
    assert np.min(inlet["elements.accumulator.Q"]) < 2.0 * np.min(inlet_one["elements.accumulator.Q"]) < 0.0


def test_inlet_flaps_follow_their_mach_schedules(inlet):
    for f in FLAPS:
        err = np.abs(inlet[f"nodes.{f}.theta"] - inlet[f"controls.{f}_schedule.y"])
        assert np.max(err) < 0.03, f
        assert np.ptp(inlet[f"nodes.{f}.theta"]) > 0.1, f


# --- sizing table and warnings -----------------------------------------------------------------------

def summary(path, tmp_path, *sets):
    out = tmp_path / "s.json"
    args = ["solve", str(path), "--quiet", "--json", str(out)]
    for s in sets:
        args += ["--set", s]
    main(args)
    return json.loads(out.read_text())


def test_sizing_rows_in_the_summary(inlet, tmp_path, networks_dir):
    s = summary(networks_dir / "inlet_actuators.yaml", tmp_path, "solver.t_end=3")
    sizing = s["sizing"]
    rows = sizing["elements.ls_cowl_actuator"]
    for label in ("peak_rod_force", "rms_rod_force", "peak_pressure_a", "peak_pressure_b", "stroke_used",
                  "stroke_available", "peak_hydraulic_power"):
        assert label in rows, label
    assert rows["stroke_available"]["value"] == pytest.approx(0.12)
    assert 0.0 < rows["stroke_used"]["value"] < 0.12
    assert set(sizing["elements.pump"]) >= {"peak_flow", "mean_flow", "peak_shaft_power"}
    assert not any(m["exceeded"] for m in s["monitors"])


@pytest.mark.parametrize("network", ["nozzle", "inlet"])
def test_sizing_has_the_battery_energy(network, request):
    r = request.getfixturevalue(network)
    rows = r.sizing["elements.pack"]
    assert rows["energy_drawn"]["value"] == pytest.approx(
        r["elements.pack.energy"][-1] - r["elements.pack.energy"][0], rel=1e-12)
    assert rows["energy_drawn"]["value"] > 0.0


def test_sizing_statistics_match_the_recording(inlet):
    f = inlet["elements.ramp_actuator.rod_force"]
    rows = inlet.sizing["elements.ramp_actuator"]
    assert rows["peak_rod_force"]["value"] == pytest.approx(np.max(np.abs(f)), rel=1e-12)
    rms = np.sqrt(np.trapezoid(f * f, inlet.times) / (inlet.times[-1] - inlet.times[0]))
    assert rows["rms_rod_force"]["value"] == pytest.approx(rms, rel=1e-12)
    assert rows["stroke_used"]["value"] == pytest.approx(np.ptp(inlet["elements.ramp_actuator.position"]), rel=1e-12)


def test_warnings_relief_opens_and_cylinder_stalls(tmp_path, networks_dir):
    path = networks_dir / "nozzle_flap_actuator.yaml"
    relief = summary(path, tmp_path, "solver.t_end=1", "elements.relief.cracking_pressure=195 bar")
    flags = {m["name"]: m["exceeded"] for m in relief["monitors"]}
    assert flags["relief_open"] and not flags["actuator_stall"]
    # almost four times the gas load: more than the supply can hold by 5 s, the cylinder is pushed open
    stall = summary(path, tmp_path, "solver.t_end=5.5", "elements.gas_load.span=3 m")
    assert stall["status"] == "ok", stall["error"]
    flags = {m["name"]: m["exceeded"] for m in stall["monitors"]}
    assert flags["actuator_stall"]

"""Hydraulic elements against closed forms written here (not against the library code).

- cylinder holding a load: p_A = (p_B A2 - F) / A1 from the force balance;
- blocked cylinder with a mass: omega^2 = (beta / m) (A1^2 / V1 + A2^2 / V2), from the
  eigenvalues of the linearised DAE (generalized eigenproblem -dF/dy v = lambda dF/dyd v)
  within 0.5 % and from a recorded free oscillation within 2 %;
- end stop: the piston never passes the stop by more than 1e-9 m;
- servo valve land flows vs the orifice equation Q = Cd A o sqrt(2 dp / rho);
- relief valve: leakage only below cracking, k (dp - p_crack) above;
- accumulator: gas volume at equilibrium V0 (p0 / p)^(1/n) (polytropic law);
- pumps: delivery D omega eta_v at the rated point, torque D dp / eta_m, compensator dead-head.
"""

from __future__ import annotations

import textwrap

import numpy as np
import pytest
import scipy.linalg

from hitecc.simulate import Simulation
from hitecc.testing.jacobian import build_system, check_network

BETA, MASS = 1.5e9, 50.0
A1, A2, STROKE, VD = 5e-4, 3e-4, 0.1, 1e-5  # m^2, m^2, m, m^3 (dead volume each side)
X0 = 0.04
V1, V2 = VD + A1 * X0, VD + A2 * (STROKE - X0)
OMEGA = np.sqrt(BETA / MASS * (A1**2 / V1 + A2**2 / V2))
F_LOAD, P_TANK = -8e3, 5e5  # N (retracting), Pa
P_HOLD = (P_TANK * A2 - F_LOAD) / A1  # cap side pressure that holds the load with B at tank


def write(tmp_path, text: str, name: str = "net"):
    path = tmp_path / f"{name}.yaml"
    path.write_text(textwrap.dedent(text))
    return path


def cylinder_net(b_node: str, extra: str = "", p_a: float = P_HOLD, cyl_trim: str = "",
                 solver: str = "{t_end: 0.1 s, rtol: 1e-8, atol: 1e-10, output_interval: 0.2 ms}") -> str:
    return f"""\
        format-version: 1
        name: cyl
        nodes:
          a: {{domain: hydraulic, init: {{p: {p_a}}}, bulk_modulus: {BETA}}}
          {b_node}
        elements:
          cyl: {{type: hydraulic-cylinder, ports: {{A: a, B: b}}, area_a: {A1}, area_b: {A2}, stroke: {STROKE},
                dead_volume_a: {VD}, dead_volume_b: {VD}, mass: {MASS}, force: {F_LOAD},
                init: {{x: {X0}, v: 0.0, p_a: {p_a}, p_b: {P_TANK}}}{cyl_trim}}}
          {extra}
        solver: {solver}
        """


BLOCKED_B = f"b: {{domain: hydraulic, init: {{p: {P_TANK}}}, bulk_modulus: {BETA}}}"
TANK_B = f"b: {{domain: hydraulic, boundary: {{p: {P_TANK}}}}}"


def test_cylinder_holds_the_load_at_the_force_balance_pressure(tmp_path):
    # B on the tank, A blocked; trim with the velocity steady: chamber A must carry the load
    path = write(tmp_path, cylinder_net(TANK_B, p_a=0.8 * P_HOLD, cyl_trim=", trim: {x: freeze, v: steady}"))
    r = Simulation.from_file(path).run(steady=True)
    assert r.status == "ok", r.error
    assert r.final["elements.cyl.p_a"] == pytest.approx(P_HOLD, rel=1e-8)
    assert r.final["nodes.a.p"] == pytest.approx(P_HOLD, rel=1e-8)
    assert r.final["elements.cyl.v"] == pytest.approx(0.0, abs=1e-12)


def test_blocked_cylinder_natural_frequency_from_the_linearised_system(tmp_path):
    system = build_system(write(tmp_path, cylinder_net(BLOCKED_B)))
    y = system.initial_y.copy()
    yd = np.zeros_like(y)
    jy, jyd = system.jacobians(0.0, y, yd)
    lam = scipy.linalg.eig(-jy.toarray(), jyd.toarray(), right=False)
    lam = lam[np.isfinite(lam)]
    oscillatory = lam[np.abs(lam.imag) > 1.0]
    assert len(oscillatory) == 2
    omega = np.max(np.abs(oscillatory.imag))
    assert abs(omega / OMEGA - 1.0) < 0.005
    assert np.max(np.abs(oscillatory.real)) < 1e-3 * OMEGA  # undamped: no friction, no leakage


def test_blocked_cylinder_oscillation_period_from_a_run(tmp_path):
    # start 2 bar off the hold pressure with everything frozen: a free oscillation about the equilibrium.
    # A run needs a storage node to fix the level: the blocked ports get 1 mm^3 volumes, which the
    # port orifices couple within nanoseconds, so they simply add to the chamber volumes.
    vn = 1e-9
    omega = np.sqrt(BETA / MASS * (A1**2 / (V1 + vn) + A2**2 / (V2 + vn)))
    dt_max = 2.0 * np.pi / omega / 50.0  # the bound: dt_max at most T/50
    text = cylinder_net(BLOCKED_B.replace("init:", f"storage: {{volume: {vn}}}, init:"), p_a=P_HOLD + 2e5,
                        cyl_trim=", trim: freeze",
                        solver=f"{{t_end: 0.1 s, rtol: 1e-8, atol: 1e-10, dt_max: {dt_max}, output_interval: 0.2 ms}}"
                        ).replace(
        "a: {domain: hydraulic, init:", f"a: {{domain: hydraulic, storage: {{volume: {vn}}}, trim: freeze, init:")
    text = text.replace("storage: {volume: 1e-09}, init:", "storage: {volume: 1e-09}, trim: freeze, init:", 1)
    r = Simulation.from_file(write(tmp_path, text)).run()
    assert r.status == "ok", r.error
    t, v = r.times, r["elements.cyl.v"]
    up = np.flatnonzero((v[:-1] < 0.0) & (v[1:] >= 0.0))
    crossings = t[up] - v[up] * (t[up + 1] - t[up]) / (v[up + 1] - v[up])
    assert len(crossings) >= 5
    period = np.mean(np.diff(crossings))
    assert abs(2.0 * np.pi / period / omega - 1.0) < 0.02


def test_end_stop_has_no_overshoot(tmp_path):
    # A on a 200 bar supply, B on tank: the piston runs out and hits x = stroke
    text = f"""\
        format-version: 1
        name: stop
        nodes:
          sup: {{domain: hydraulic, boundary: {{p: 200 bar}}}}
          tank: {{domain: hydraulic, boundary: {{p: 5 bar}}}}
        elements:
          cyl: {{type: hydraulic-cylinder, ports: {{A: sup, B: tank}}, area_a: {A1}, area_b: {A2}, stroke: {STROKE},
                mass: {MASS}, viscous_friction: 2000 N*s/m, port_area: 2e-6 m^2,
                init: {{x: 0.09, v: 0.0, p_a: 150 bar, p_b: 5 bar}}, trim: freeze}}
        solver: {{t_end: 0.3 s, output_interval: 1 ms}}
        """
    r = Simulation.from_file(write(tmp_path, text)).run()
    assert r.status == "ok", r.error
    hits = [t for t, what in r.events if "hit_max" in what]
    assert len(hits) == 1
    x = r["elements.cyl.x"]
    assert np.max(x) - STROKE <= 1e-9
    after = r.times > hits[0]
    assert np.max(np.abs(r["elements.cyl.v"][after])) <= 1e-12
    assert np.max(np.abs(x[after] - STROKE)) <= 1e-12


def test_switched_modes_jacobians():
    from pathlib import Path
    cases = Path(__file__).parents[2] / "unit" / "assembly" / "jacobian_cases"
    check_network(cases / "hydraulic_circuit.yaml", modes={"hydraulic-cylinder": 1, "accumulator": 1})
    check_network(cases / "flap_actuator.yaml", modes={"hinge-flap": 2})


def four_boundaries(valve: str, pressures=(210e5, 5e5, 150e5, 60e5)) -> str:
    pp, pt, pa, pb = pressures
    return f"""\
        format-version: 1
        name: valve
        nodes:
          P: {{domain: hydraulic, boundary: {{p: {pp}}}}}
          T: {{domain: hydraulic, boundary: {{p: {pt}}}}}
          A: {{domain: hydraulic, boundary: {{p: {pa}}}}}
          B: {{domain: hydraulic, boundary: {{p: {pb}}}}}
        elements:
          {valve}
        """


def oil_density(r, node):
    return r.final[f"nodes.{node}.rho"]


@pytest.mark.parametrize("command", [0.6, -0.4])
def test_servo_valve_land_flows_follow_the_orifice_equation(tmp_path, command):
    cd, area, u0 = 0.65, 3e-6, 0.0
    valve = (f"sv: {{type: servo-valve, ports: {{P: P, T: T, A: A, B: B}}, area: {area}, cd: {cd}, "
             f"underlap: {u0}, leakage: 0, command: {command}}}")
    r = Simulation.from_file(write(tmp_path, four_boundaries(valve))).run(steady=True)
    assert r.status == "ok", r.error
    assert r.final["elements.sv.x"] == pytest.approx(command, abs=1e-12)  # spool at the command
    rho = oil_density(r, "P")
    pp, pt, pa, pb = 210e5, 5e5, 150e5, 60e5
    o = abs(command)
    if command > 0:  # P -> A and B -> T open
        q_a = cd * area * o * np.sqrt(2.0 * (pp - pa) / rho)
        q_b = -cd * area * o * np.sqrt(2.0 * (pb - pt) / r.final["nodes.P.rho"])
    else:  # P -> B and A -> T open
        q_a = -cd * area * o * np.sqrt(2.0 * (pa - pt) / rho)
        q_b = cd * area * o * np.sqrt(2.0 * (pp - pb) / rho)
    # the law's laminar blend dp / (dp^2 + dp_lam^2)^(1/4) departs from sqrt(dp) by (dp_lam / dp)^2 / 4 < 1e-6
    assert r.final["elements.sv.Q_A"] == pytest.approx(q_a, rel=1e-5)
    assert r.final["elements.sv.Q_B"] == pytest.approx(q_b, rel=1e-5)


def test_servo_valve_null_flow_of_an_underlapped_valve(tmp_path):
    cd, area, u0 = 0.61, 3e-6, 0.05
    pp, pt, mid = 210e5, 5e5, 107.5e5
    valve = (f"sv: {{type: servo-valve, ports: {{P: P, T: T, A: A, B: B}}, area: {area}, cd: {cd}, "
             f"underlap: {u0}, leakage: 0, command: 0}}")
    r = Simulation.from_file(write(tmp_path, four_boundaries(valve, (pp, pt, mid, mid)))).run(steady=True)
    assert r.status == "ok", r.error
    rho = oil_density(r, "P")
    # two lands P->A and P->B, each opened u0, each across (pp - mid)
    null = 2.0 * cd * area * u0 * np.sqrt(2.0 * (pp - mid) / rho)
    assert r.final["elements.sv.Q_supply"] == pytest.approx(null, rel=1e-5)
    assert r.final["elements.sv.Q_A"] == pytest.approx(0.0, abs=1e-9 * null)


def two_boundaries(element: str, p_in: float, p_out: float | None, extra_nodes: str = "") -> str:
    outlet = "" if p_out is None else f"o: {{domain: hydraulic, boundary: {{p: {p_out}}}}}"
    return textwrap.dedent(f"""\
        format-version: 1
        name: two
        nodes:
          i: {{domain: hydraulic, boundary: {{p: {p_in}}}}}
          {outlet}
          {extra_nodes}
        elements:
          {element}
        """)


@pytest.mark.parametrize("dp_over", [-0.2, 0.2, 0.5])
def test_relief_valve_cracking(tmp_path, dp_over):
    pc, k, p_out = 200e5, 2e-11, 3e5
    dp = pc * (1.0 + dp_over)
    relief = f"rv: {{type: relief-valve, ports: {{in: i, out: o}}, cracking_pressure: {pc}, gradient: {k}}}"
    r = Simulation.from_file(write(tmp_path, two_boundaries(relief, p_out + dp, p_out))).run(steady=True)
    q = r.final["elements.rv.Q"]
    if dp_over < 0:
        assert q == pytest.approx(1e-6 * k * dp, rel=1e-9)  # closed: only the leakage (1e-6 of k)
    else:
        assert q == pytest.approx(k * (dp - pc) + 1e-6 * k * dp, rel=1e-9)


def test_accumulator_follows_the_polytropic_law(tmp_path):
    v0, p0, n, p1 = 1e-3, 80e5, 1.4, 180e5
    acc = (f"acc: {{type: accumulator, ports: {{a: i}}, volume: {v0}, precharge: {p0}, polytropic_index: {n},"
           f" neck_area: 1e-4, trim: freeze}}")
    text = two_boundaries(acc, p1, None) + "solver: {t_end: 2 s, rtol: 1e-8, output_interval: 0.01 s}\n"
    r = Simulation.from_file(write(tmp_path, text)).run()
    assert r.status == "ok", r.error
    assert r["elements.acc.gas_volume"][0] == pytest.approx(v0, rel=1e-9)  # starts at the precharge
    assert r.final["elements.acc.gas_volume"] == pytest.approx(v0 * (p0 / p1) ** (1.0 / n), rel=1e-6)
    assert r.final["elements.acc.p_g"] == pytest.approx(p1, rel=1e-6)


def test_accumulator_empties_below_its_precharge(tmp_path):
    v0, p0 = 1e-3, 80e5
    acc = (f"acc: {{type: accumulator, ports: {{a: i}}, volume: {v0}, precharge: {p0}, neck_area: 1e-4,"
           f" init: {{p_g: 150e5}}, trim: freeze}}")
    text = two_boundaries(acc, "inputs.supply", None) + textwrap.dedent("""\
        inputs:
          supply: {table: {time: [0 s, 0.2 s, 0.4 s], value: [150 bar, 150 bar, 40 bar]}}
        solver: {t_end: 2 s, output_interval: 0.01 s}
        """)
    r = Simulation.from_file(write(tmp_path, textwrap.dedent(text))).run()
    assert r.status == "ok", r.error
    assert any("elements.acc: empty" in what for _, what in r.events)
    late = r.times > 1.5
    assert np.all(r["elements.acc.Q"][late] == 0.0)
    assert np.max(np.abs(r["elements.acc.oil_volume"][late])) <= 1e-12


PUMP = dict(D=2e-6 / (2 * np.pi), eta_v=0.92, eta_m=0.88, dp_r=210e5, w_r=4000 * np.pi / 30)


def pump_net(kind: str, dp: float, speed: float, extra: str = "") -> str:
    p = PUMP
    pump = (f"pump: {{type: {kind}, ports: {{in: i, out: o, shaft: m}}, displacement: {p['D']}, "
            f"volumetric_efficiency: {p['eta_v']}, mechanical_efficiency: {p['eta_m']}, "
            f"rated_pressure: {p['dp_r']}, rated_speed: {p['w_r']}{extra}}}")
    return two_boundaries(pump, 3e5, 3e5 + dp, f"m: {{domain: rotational, boundary: {{omega: {speed}}}}}")


def test_pump_delivery_at_the_rated_point(tmp_path):
    p = PUMP
    r = Simulation.from_file(write(tmp_path, pump_net("hydraulic-pump", p["dp_r"], p["w_r"]))).run(steady=True)
    assert r.final["elements.pump.Q"] == pytest.approx(p["D"] * p["w_r"] * p["eta_v"], rel=1e-12)
    assert r.final["elements.pump.shaft_torque"] == pytest.approx(p["D"] * p["dp_r"] / p["eta_m"], rel=1e-12)


def test_pump_leakage_is_laminar_in_pressure(tmp_path):
    p = PUMP
    speed = 0.5 * p["w_r"]
    r = Simulation.from_file(write(tmp_path, pump_net("hydraulic-pump", 0.5 * p["dp_r"], speed))).run(steady=True)
    leak_rated = (1.0 - p["eta_v"]) * p["D"] * p["w_r"]
    assert r.final["elements.pump.Q"] == pytest.approx(p["D"] * speed - 0.5 * leak_rated, rel=1e-12)


@pytest.mark.parametrize("dp, fraction", [(150e5, 1.0), (230e5, 0.0)])
def test_compensated_pump_destrokes(tmp_path, dp, fraction):
    p = PUMP
    extra = ", cutoff_pressure: 200e5, band: 20e5"
    r = Simulation.from_file(write(tmp_path, pump_net("hydraulic-pump-compensated", dp, p["w_r"], extra))
                             ).run(steady=True)
    assert r.final["elements.pump.displacement_fraction"] == pytest.approx(fraction, abs=1e-12)


def test_volume_compliance_with_entrained_air(tmp_path):
    # a leak-free pump fills a closed volume: dp/dt = beta_e Q / V, beta_e from Merritt's
    # formula written out here with the liquid modulus fixed by the node's override
    beta_l, air, n, vol, p = 1.6e9, 0.01, 1.0, 2e-4, 50e5
    D, w = 1e-6 / (2 * np.pi), 300.0
    text = textwrap.dedent(f"""\
        format-version: 1
        name: fill
        nodes:
          tank: {{domain: hydraulic, boundary: {{p: 1e5}}}}
          m: {{domain: rotational, boundary: {{omega: {w}}}}}
          vol: {{domain: hydraulic, storage: {{volume: {vol}}}, init: {{p: {p}}}, trim: freeze,
                bulk_modulus: {beta_l}, air_fraction: {air}, polytropic_index: {n}}}
        elements:
          pump: {{type: hydraulic-pump, ports: {{in: tank, out: vol, shaft: m}}, displacement: {D},
                  volumetric_efficiency: 1, rated_pressure: 200e5, rated_speed: {w}}}
        """)
    system = build_system(write(tmp_path, text))
    y, yd = system.consistent_init(0.0, system.initial_y)
    r = air / (1.0 - air) * (101325.0 / p) ** (1.0 / n)
    beta_e = beta_l * (1.0 + r) / (1.0 + r * beta_l / (n * p))
    k = system.layout.unknown_names.index("nodes.vol.p")
    # (the air law floors p smoothly at 0.1 bar: a 1e-8 relative shift at 50 bar)
    assert yd[k] == pytest.approx(beta_e * D * w / vol, rel=1e-7)

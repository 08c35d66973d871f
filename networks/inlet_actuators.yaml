# CCE-LIMX-style inlet variable geometry (paper Figures 5 and 6): the inlet ramp, the low-speed cowl lip
# and the high-speed cowl lip, each a flap on its hinge driven by its own servo-valve-controlled actuator
# (linear-actuator on a ground pivot), all three on ONE hydraulic supply: a pressure-compensated pump
# on the shaft of a PM dc motor fed by a Li-ion pack (the nozzle network's motor and pack; Table 1: the
# pump runs open loop on speed, a constant duty command and no speed feedback, so the speed droops a
# little when the pump strokes up), an accumulator and a relief valve. The pump is sized for one flap
# moving at a time: when all three move at once the demand
# exceeds its delivery, the compensator is fully on stroke, the accumulator discharges and the supply
# pressure sags (tests/networks/test_hydraulic_networks.py compares with only the LS cowl moving).
#
# Flight Mach number is an input schedule, 2.5 -> 7 over 20 s (10 s simulated: Mach 2.5 -> 4.75).
# Each flap's angle set point is a `table-1d` of Mach (Table 1: inlet ramp/cowl angles closed loop on
# position, scheduled on M0); a PI on the flap angle sets the servo command. The angle schedules
# (theta in rad, positive opening under the air load; plausible shapes, not data from the paper):
#   Mach             2.5    3.0    3.5    4.0    5.5    7.0
#   ramp             0.05   0.08   0.12   0.16   0.27   0.35   more compression as Mach rises
#   ls_cowl          0.45   0.45   0.10  -0.10  -0.10  -0.10   closes the turbojet flow path (mode transition M 3-4)
#   hs_cowl         -0.10  -0.10   0.10   0.25   0.35   0.40   opens the scramjet flow path over M 3-5.5
# so all three move between t = 2.2 s (M 3) and 6.7 s (M 4), the LS cowl fastest.
# Initial values are the trimmed state (a close guess keeps the trim short).
# Air loads: a net pressure on each flap rising with the flight dynamic pressure (a time table).
#
# Warnings: monitors on the relief valve's opened flow (`Q_open`, exactly 0 while closed: max 0) and on
# each actuator's stall margin (a `sum` block, kN: rod force minus the most retracting force the supply
# can give, p_return A1 - p_supply A2; the air loads pull the rods in; below 0 the cylinder stalls).
format-version: 1
name: inlet_actuators
nodes:
  gnd: {domain: electrical, boundary: {V: 0 V}}
  bus: {domain: electrical, init: {V: 270 V}}
  motor: {domain: rotational, storage: {inertia: 3e-3 kg*m^2}, init: {omega: 6000 rpm}}  # rotor + pump
  reservoir: {domain: hydraulic, boundary: {p: 3 bar}}
  supply: {domain: hydraulic, storage: {volume: 0.5 L}, init: {p: 209.7 bar}, air_fraction: 0.002}
  return: {domain: hydraulic, init: {p: 3.01 bar}}
  # inlet ramp
  ramp_a: {domain: hydraulic, storage: {volume: 0.03 L}, init: {p: 63.8 bar}}
  ramp_b: {domain: hydraulic, storage: {volume: 0.03 L}, init: {p: 148.9 bar}}
  ramp: {domain: hinge, model: hinge-flap, inertia: 1.0 kg*m^2, damping: 30 N*m*s/rad, friction_torque: 8 N*m,
        friction_omega: 0.01 rad/s, theta_min: -0.2 rad, theta_max: 0.6 rad, init: {theta: 0.05 rad, omega: 0}}
  # low-speed cowl lip
  ls_cowl_a: {domain: hydraulic, storage: {volume: 0.03 L}, init: {p: 56.4 bar}}
  ls_cowl_b: {domain: hydraulic, storage: {volume: 0.03 L}, init: {p: 156.2 bar}}
  ls_cowl: {domain: hinge, model: hinge-flap, inertia: 1.0 kg*m^2, damping: 30 N*m*s/rad, friction_torque: 8 N*m,
        friction_omega: 0.01 rad/s, theta_min: -0.2 rad, theta_max: 0.6 rad, init: {theta: 0.45 rad, omega: 0}}
  # high-speed cowl lip
  hs_cowl_a: {domain: hydraulic, storage: {volume: 0.03 L}, init: {p: 65.2 bar}}
  hs_cowl_b: {domain: hydraulic, storage: {volume: 0.03 L}, init: {p: 147.5 bar}}
  hs_cowl: {domain: hinge, model: hinge-flap, inertia: 1.0 kg*m^2, damping: 30 N*m*s/rad, friction_torque: 8 N*m,
        friction_omega: 0.01 rad/s, theta_min: -0.2 rad, theta_max: 0.6 rad, init: {theta: -0.1 rad, omega: 0}}
elements:
  pack: {type: battery, ports: {pos: bus, neg: gnd}, capacity: 5 A*h, resistance: 0.02 ohm, n_series: 66,
         n_parallel: 4, soc_initial: 0.9}
  drive_motor: {type: dc-motor, ports: {pos: bus, neg: gnd, shaft: motor}, resistance: 0.15 ohm,
                inductance: 0.3 mH, k: 0.34 N*m/A, viscous: 1e-4 N*m*s/rad, coulomb: 0.05 N*m,
                coulomb_speed: 10 rad/s, i_nominal: 20 A, v_nominal: 270 V, command: 0.80}
  pump: {type: hydraulic-pump-compensated, ports: {in: reservoir, out: supply, shaft: motor},
         displacement: 0.3 cm^3/revolution, rated_pressure: 210 bar, rated_speed: 6000 rpm,
         volumetric_efficiency: 0.93, mechanical_efficiency: 0.88, cutoff_pressure: 200 bar, band: 10 bar}
  relief: {type: relief-valve, ports: {in: supply, out: reservoir}, cracking_pressure: 230 bar,
           gradient: 5e-11 m^3/(s*Pa)}
  accumulator: {type: accumulator, ports: {a: supply}, volume: 0.5 L, precharge: 100 bar, init: {p_g: 209.7 bar}}
  return_line: {type: hydraulic-line, ports: {a: return, b: reservoir}, length: 2 m, diameter: 10 mm}
  ramp_servo:
    type: servo-valve
    ports: {P: supply, T: return, A: ramp_a, B: ramp_b}
    area: 1.5 mm^2
    underlap: 0.01
    natural_frequency: 400 rad/s
    damping_ratio: 0.7
    command: 0
    control: {type: pi, measure: {from: nodes.ramp.theta}, setpoint: {from: controls.ramp_schedule.y}, kp: 8, ki: 4,
              out_min: -1, out_max: 1}
  ramp_actuator:
    type: linear-actuator
    ports: {A: ramp_a, B: ramp_b, hinge: ramp}
    pivot_x: -0.45 m
    pivot_y: -0.3 m
    attach_x: 0.15 m
    attach_y: -0.1 m
    retracted_length: 0.59 m
    stroke: 0.12 m
    theta_min: -0.2 rad
    theta_max: 0.6 rad
    area_a: 10 cm^2
    area_b: 6 cm^2
    piston_mass: 3 kg
    coulomb_friction: 120 N
    viscous_friction: 10000 N*s/m
    friction_velocity: 2 mm/s
    init: {p_a: 63.8 bar, p_b: 148.9 bar}
  ramp_load: {type: aero-load, ports: {hinge: ramp}, chord: 0.4 m, span: 0.6 m, direction: 1,
             p_hinge: inputs.p_air, p_tip: inputs.p_air_tip}
  ls_cowl_servo:
    type: servo-valve
    ports: {P: supply, T: return, A: ls_cowl_a, B: ls_cowl_b}
    area: 1.5 mm^2
    underlap: 0.01
    natural_frequency: 400 rad/s
    damping_ratio: 0.7
    command: 0
    control: {type: pi, measure: {from: nodes.ls_cowl.theta}, setpoint: {from: controls.ls_cowl_schedule.y}, kp: 8, ki: 4,
              out_min: -1, out_max: 1}
  ls_cowl_actuator:
    type: linear-actuator
    ports: {A: ls_cowl_a, B: ls_cowl_b, hinge: ls_cowl}
    pivot_x: -0.45 m
    pivot_y: -0.3 m
    attach_x: 0.15 m
    attach_y: -0.1 m
    retracted_length: 0.59 m
    stroke: 0.12 m
    theta_min: -0.2 rad
    theta_max: 0.6 rad
    area_a: 10 cm^2
    area_b: 6 cm^2
    piston_mass: 3 kg
    coulomb_friction: 120 N
    viscous_friction: 10000 N*s/m
    friction_velocity: 2 mm/s
    init: {p_a: 56.4 bar, p_b: 156.2 bar}
  ls_cowl_load: {type: aero-load, ports: {hinge: ls_cowl}, chord: 0.4 m, span: 0.6 m, direction: 1,
             p_hinge: inputs.p_air, p_tip: inputs.p_air_tip}
  hs_cowl_servo:
    type: servo-valve
    ports: {P: supply, T: return, A: hs_cowl_a, B: hs_cowl_b}
    area: 1.5 mm^2
    underlap: 0.01
    natural_frequency: 400 rad/s
    damping_ratio: 0.7
    command: 0
    control: {type: pi, measure: {from: nodes.hs_cowl.theta}, setpoint: {from: controls.hs_cowl_schedule.y}, kp: 8, ki: 4,
              out_min: -1, out_max: 1}
  hs_cowl_actuator:
    type: linear-actuator
    ports: {A: hs_cowl_a, B: hs_cowl_b, hinge: hs_cowl}
    pivot_x: -0.45 m
    pivot_y: -0.3 m
    attach_x: 0.15 m
    attach_y: -0.1 m
    retracted_length: 0.59 m
    stroke: 0.12 m
    theta_min: -0.2 rad
    theta_max: 0.6 rad
    area_a: 10 cm^2
    area_b: 6 cm^2
    piston_mass: 3 kg
    coulomb_friction: 120 N
    viscous_friction: 10000 N*s/m
    friction_velocity: 2 mm/s
    init: {p_a: 65.2 bar, p_b: 147.5 bar}
  hs_cowl_load: {type: aero-load, ports: {hinge: hs_cowl}, chord: 0.4 m, span: 0.6 m, direction: 1,
             p_hinge: inputs.p_air, p_tip: inputs.p_air_tip}
controls:
  ramp_schedule: {type: table-1d, u: inputs.mach, x: [2.5, 3.0, 3.5, 4.0, 5.5, 7.0], values: [0.05, 0.08, 0.12, 0.16, 0.27, 0.35], interpolation: linear}
  ramp_stall_margin: {type: sum, u1: {from: elements.ramp_actuator.rod_force}, w1: 1e-3, u2: {from: nodes.supply.p},
                     w2: 6e-7, u3: {from: nodes.return.p}, w3: -1e-6}
  ls_cowl_schedule: {type: table-1d, u: inputs.mach, x: [2.5, 3.0, 3.5, 4.0, 5.5, 7.0], values: [0.45, 0.45, 0.1, -0.1, -0.1, -0.1], interpolation: linear}
  ls_cowl_stall_margin: {type: sum, u1: {from: elements.ls_cowl_actuator.rod_force}, w1: 1e-3, u2: {from: nodes.supply.p},
                     w2: 6e-7, u3: {from: nodes.return.p}, w3: -1e-6}
  hs_cowl_schedule: {type: table-1d, u: inputs.mach, x: [2.5, 3.0, 3.5, 4.0, 5.5, 7.0], values: [-0.1, -0.1, 0.1, 0.25, 0.35, 0.4], interpolation: linear}
  hs_cowl_stall_margin: {type: sum, u1: {from: elements.hs_cowl_actuator.rod_force}, w1: 1e-3, u2: {from: nodes.supply.p},
                     w2: 6e-7, u3: {from: nodes.return.p}, w3: -1e-6}
inputs:
  mach: {ramp: {from: 2.5, to: 7.0, start: 0 s, duration: 20 s}}
  p_air: {ramp: {from: 10 kPa, to: 16 kPa, start: 0 s, duration: 10 s}}
  p_air_tip: {ramp: {from: 6 kPa, to: 10 kPa, start: 0 s, duration: 10 s}}
monitors:
  supply_pressure: {variable: nodes.supply.p, max: 240 bar, min: 120 bar}
  relief_open: {variable: elements.relief.Q_open, max: 0}
  ramp_stall: {variable: controls.ramp_stall_margin.y, min: 0}
  ls_cowl_stall: {variable: controls.ls_cowl_stall_margin.y, min: 0}
  hs_cowl_stall: {variable: controls.hs_cowl_stall_margin.y, min: 0}
  pack_soc: {variable: elements.pack.SOC, min: 0.1}
solver:
  t_end: 10 s
  rtol: 1e-4
  output_interval: 0.02 s

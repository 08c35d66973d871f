format-version: 1
name: turbojet
description: >-
  Single-spool turbojet of the TBCC vehicle's low-speed side (HiTECC, "Propulsion System Model", Table 1) on the
  constant-dynamic-pressure trajectory (q = 47.9 kPa). Design point Mach 2.5: compressor PR 5 (efficiency 0.85,
  NPSS axi5 map), turbine inlet 1600 K (hpt1269 map, efficiency 0.89), burner loss 4 %, airflow about 10 kg/s.
  Main fuel control (Table 1): closed loop on shaft speed with a PLA schedule, limited by turbine inlet
  temperature (1700 K) and by acceleration / deceleration fuel-air ratio limits, through smoothed min/max
  selectors. Nozzle throat area: open-loop schedule on PLA. Transient: PLA ramps from part power to military
  while the flight Mach number ramps from 2.5 to 3. The afterburner is not part of this network yet.
gas_model: {model: nasa-frozen, fuel: jet-a}

nodes:
  fs: {domain: gaspath, model: gaspath-flight, trajectory: constant-q, boundary: {mach: inputs.mach, q: 47.9 kPa},
       init: {Pt: 187 kPa, Tt: 487 K}}
  st2: {domain: gaspath, init: {Pt: 162.8 kPa, Tt: 487.5 K}}
  st3: {domain: gaspath, init: {Pt: 814 kPa, Tt: 822 K}}
  st4: {domain: gaspath, section: hot, storage: {volume: 0.08 m^3}, init: {Pt: 781 kPa, Tt: 1600 K, far: 0.022}}
  st5: {domain: gaspath, section: hot, storage: {volume: 0.15 m^3}, init: {Pt: 310 kPa, Tt: 1330 K, far: 0.022}}
  ambient: {domain: gaspath, boundary: {Pt: {from: nodes.fs.p_amb}, Tt: 216.65 K}, init: {Pt: 10.9 kPa}}
  spool: {domain: rotational, storage: {inertia: 1.2 kg*m^2}, init: {omega: 12000 rpm}}
  tank: {domain: liquid, fluid: n-dodecane, boundary: {p: 50 bar, T: 300 K}}
  manifold: {domain: liquid, fluid: n-dodecane, init: {p: 8 bar, T: 300 K}}

elements:
  inlet: {type: ram-inlet, ports: {a: fs, b: st2}, mach: {from: nodes.fs.flight_mach}, V0: {from: nodes.fs.V0},
          m_nominal: 10 kg/s}
  comp: {type: compressor, ports: {a: st2, b: st3, shaft: spool}, map: axi5, design_flow: 8.1 kg/s,
         design_PR: 5, design_eff: 0.85, design_speed: 12000 rpm, design_Tt: 487.5 K, init: {m_dot: 10 kg/s}}
  burner: {type: burner, ports: {a: st3, b: st4, fuel: manifold}, dPqP: 0.04, eta: 0.99, m_nominal: 10 kg/s,
           w_nominal: 0.22 kg/s}
  turb: {type: turbine, ports: {a: st4, b: st5, shaft: spool}, map: hpt1269, design_flow: 3.15 kg/s,
         design_PR: 2.52, design_eff: 0.89, design_speed: 12000 rpm, design_Tt: 1600 K,
         init: {m_dot: 10.2 kg/s, pr_map: 6}}
  nozzle: {type: cd-nozzle, ports: {a: st5, b: ambient}, exit_area: 0.077 m^2, m_nominal: 10 kg/s}
  metering: {type: fuel-metering, ports: {in: tank, out: manifold}, w_nominal: 0.22 kg/s}

controls:
  # shaft-speed demand from the power lever (PLA 0-100 %): 85 % to 100 % of the design speed
  speed_demand: {type: table-1d, u: inputs.pla, x: [0, 50, 100], values: [1068, 1162, 1257], interpolation: linear,
                 init: {y: 1162}}
  speed_loop: {type: pi, measure: {from: nodes.spool.omega}, setpoint: {from: controls.speed_demand.y},
               kp: 4e-4, ki: 2e-3, out_min: 0.02, out_max: 0.5, tt: 0.2 s, track: {from: controls.fuel_command.y},
               init: {u: 0.2, I: 0.2}}
  # turbine inlet temperature limit (1700 K)
  tt4_loop: {type: pi, measure: {from: nodes.st4.Tt}, setpoint: 1700 K, kp: 2e-4, ki: 2e-3, out_min: 0.02,
             out_max: 0.5, tt: 0.2 s, track: {from: controls.fuel_command.y}, init: {u: 0.3, I: 0.3}}
  # acceleration and deceleration fuel-air ratio limits (surge / blow-out protection): 0.032 and 0.008 of the airflow
  accel_limit: {type: gain, u: {from: elements.comp.m_dot}, gain: 0.032, init: {y: 0.32}}
  decel_limit: {type: gain, u: {from: elements.comp.m_dot}, gain: 0.008, init: {y: 0.08}}
  loops_min: {type: min-select, a: {from: controls.speed_loop.u}, b: {from: controls.tt4_loop.u}, width: 0.002,
              init: {y: 0.2}}
  accel_min: {type: min-select, a: {from: controls.loops_min.y}, b: {from: controls.accel_limit.y}, width: 0.002,
              init: {y: 0.2}}
  fuel_command: {type: max-select, a: {from: controls.accel_min.y}, b: {from: controls.decel_limit.y}, width: 0.002,
                 actuates: elements.metering.flow, init: {y: 0.2}}
  # nozzle throat area: open-loop schedule on PLA (Table 1, part power)
  throat_schedule: {type: table-1d, u: inputs.pla, x: [0, 100], values: [0.975, 1.0], interpolation: linear,
                    init: {y: 0.99}}
  # throat area at PLA 100 (sized by the design point: the area that gives 1600 K at the design speed)
  throat_area: {type: gain, u: {from: controls.throat_schedule.y}, gain: 0.0308, init: {y: 0.0304},
                actuates: elements.nozzle.throat_area}

design:
  # the design point (Mach 2.5 at PLA 100): the turbine map's scalars, the nozzle throat area and the
  # maps' corrected-speed references are solved so that the compressor sits on its map design point
  # (R-line 2, corrected speed 1: PR 5, efficiency 0.85) with 1600 K at the turbine inlet
  conditions: {pla: 100, mach: 2.5}
  vary: [elements.turb.design_flow, elements.turb.design_PR, elements.comp.design_Tt, elements.turb.design_Tt,
         controls.throat_area.gain]
  targets: {elements.comp.rline: 2.0, elements.turb.pr_map: 6.0, elements.comp.Nc: 1.0, elements.turb.Np: 1.0,
            nodes.st4.Tt: 1600 K}

inputs:
  pla: {table: {time: [0, 1, 6, 20], value: [50, 50, 100, 100]}}
  mach: {table: {time: [0, 6, 16, 20], value: [2.5, 2.5, 3.0, 3.0]}}

monitors:
  turbine_inlet_T: {variable: nodes.st4.Tt, max: 1700 K}
  surge: {variable: elements.comp.surge_margin, min: 0.05}

solver: {t_end: 20 s, rtol: 1e-4, output_interval: 0.1 s, dt_max: 0.5 s}

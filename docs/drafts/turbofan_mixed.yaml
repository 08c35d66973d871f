# DRAFT (issue 6, not yet a network): the two-spool mixed turbofan. It loads, and its off-design trim at the
# design conditions converges (PLA 70: at PLA 100 the speed demand is out of reach and the 1700 K limiter
# takes the fuel, which makes the Tt4 design target singular), but the design-point solve from there fails
# even with continuation on the targets (10 % of the way: line search). Suspects: the target set (fan R-line
# by the LPT flow scalar, Tt4 by the throat, BPR by the mixer's bypass area) is nearly dependent, or the
# file's first guesses are too far. Move it to networks/ once it trims; networks/*.yaml are run by the tests.
format-version: 1
name: turbofan_mixed
description: >-
  Two-spool mixed-flow afterburning turbofan assembled from the turbojet's element types and the same two
  maps, rescaled (topology is data): the NPSS axi5 compressor map serves the fan (PR 2.5) and the
  high-pressure compressor (PR 4), the hpt1269 turbine map both turbines. Fan, splitter, bypass duct,
  high-pressure spool (compressor, burner, turbine), low-pressure turbine, constant-area mixer (static-
  pressure balance), one afterburner stage, CD nozzle. Design point at Mach 2.5 on the q = 47.9 kPa
  trajectory: 10 kg/s, bypass ratio 0.5, 1600 K at the turbine inlet; the design-point solve scales the
  turbines, the maps' speed references, the nozzle throat and the mixer's bypass area. Controls: PI on
  the high-pressure spool speed with a PLA schedule and a 1700 K limiter; open-loop afterburner fuel and
  throat schedule. Transient: PLA 70 -> 100 -> 120 (the stage lights) at Mach 2.5.
gas_model: {model: nasa-frozen, fuel: jet-a}

nodes:
  fs: {domain: gaspath, model: gaspath-flight, trajectory: constant-q, boundary: {mach: 2.5, q: 47.9 kPa}}
  st2: {domain: gaspath, init: {Pt: 162.8 kPa, Tt: 487.5 K}}
  st21: {domain: gaspath, init: {Pt: 407 kPa, Tt: 657 K}}
  st24: {domain: gaspath, init: {Pt: 405 kPa, Tt: 657 K}}
  st13: {domain: gaspath, init: {Pt: 405 kPa, Tt: 657 K}}
  st16: {domain: gaspath, init: {Pt: 393 kPa, Tt: 657 K}}
  st3: {domain: gaspath, init: {Pt: 1620 kPa, Tt: 1030 K}}
  st4: {domain: gaspath, section: hot, storage: {volume: 0.05 m^3}, init: {Pt: 1560 kPa, Tt: 1600 K, far: 0.016}}
  st45: {domain: gaspath, section: hot, init: {Pt: 585 kPa, Tt: 1290 K, far: 0.016}}
  st5: {domain: gaspath, section: hot, init: {Pt: 272 kPa, Tt: 1090 K, far: 0.016}}
  st6: {domain: gaspath, section: hot, init: {Pt: 265 kPa, Tt: 950 K, far: 0.011}}
  st7: {domain: gaspath, section: hot, storage: {volume: 0.2 m^3}, init: {Pt: 260 kPa, Tt: 950 K, far: 0.011}}
  ambient: {domain: gaspath, boundary: {Pt: {from: nodes.fs.p_amb}, Tt: 216.65 K}, init: {Pt: 10.9 kPa}}
  lp_spool: {domain: rotational, storage: {inertia: 0.8 kg*m^2, torque_nominal: 1500 N*m},
             init: {omega: 10000 rpm}}
  hp_spool: {domain: rotational, storage: {inertia: 0.4 kg*m^2, torque_nominal: 1500 N*m},
             init: {omega: 15000 rpm}}
  tank: {domain: liquid, fluid: n-dodecane, boundary: {p: 60 bar, T: 300 K}}
  manifold: {domain: liquid, fluid: n-dodecane, init: {p: 16 bar, T: 300 K}}
  ab_manifold: {domain: liquid, fluid: n-dodecane, init: {p: 3 bar, T: 300 K}}

elements:
  inlet: {type: ram-inlet, ports: {a: fs, b: st2}, mach: {from: nodes.fs.flight_mach}, V0: {from: nodes.fs.V0},
          m_nominal: 10 kg/s}
  fan: {type: compressor, ports: {a: st2, b: st21, shaft: lp_spool}, map: axi5, design_flow: 8.1 kg/s,
        design_PR: 2.5, design_eff: 0.86, design_speed: 10000 rpm, design_Tt: 487.5 K, init: {m_dot: 10 kg/s}}
  splitter: {type: splitter, ports: {a: st21, core: st24, bypass: st13}, dPqP_core: 0.005, dPqP_bypass: 0.005,
             init: {m_core: 6.67 kg/s, m_bypass: 3.33 kg/s}}
  hpc: {type: compressor, ports: {a: st24, b: st3, shaft: hp_spool}, map: axi5, design_flow: 2.8 kg/s,
        design_PR: 4, design_eff: 0.85, design_speed: 15000 rpm, design_Tt: 657 K, init: {m_dot: 6.67 kg/s}}
  burner: {type: burner, ports: {a: st3, b: st4, fuel: manifold}, dPqP: 0.04, eta: 0.99, m_nominal: 6.7 kg/s,
           w_nominal: 0.1 kg/s}
  hpt: {type: turbine, ports: {a: st4, b: st45, shaft: hp_spool}, map: hpt1269, design_flow: 1.03 kg/s,
        design_PR: 2.67, design_eff: 0.89, design_speed: 15000 rpm, design_Tt: 1600 K,
        init: {m_dot: 6.77 kg/s, pr_map: 6}}
  lpt: {type: turbine, ports: {a: st45, b: st5, shaft: lp_spool}, map: hpt1269, design_flow: 2.48 kg/s,
        design_PR: 2.15, design_eff: 0.9, design_speed: 10000 rpm, design_Tt: 1290 K,
        init: {m_dot: 6.77 kg/s, pr_map: 6}}
  bypass_duct: {type: duct, ports: {a: st13, b: st16}, dPqP: 0.03, m_nominal: 3.3 kg/s, init: {m_dot: 3.33 kg/s}}
  mixer: {type: mixer, ports: {core: st5, bypass: st16, b: st6}, core_area: 0.0425 m^2, bypass_area: 0.0055 m^2,
          init: {m_core: 6.77 kg/s, m_bypass: 3.33 kg/s}}
  ab: {type: afterburner-stage, ports: {a: st6, b: st7, fuel: ab_manifold}, dPqP_lit: 0.05, dPqP_unlit: 0.02,
       eta_max: 0.95, eta_ref: 0.9, Pt_ref: 250 kPa, Tt_ref: 950 K, m_ref: 10 kg/s, Tt_min: 600 K,
       w_nominal: 0.2 kg/s, w_min: 5 g/s, far_lean: 0.006, far_blowout: 0.003}
  nozzle: {type: cd-nozzle, ports: {a: st7, b: ambient}, exit_area: 0.07 m^2, m_nominal: 10 kg/s}
  metering: {type: fuel-metering, ports: {in: tank, out: manifold}, w_nominal: 0.1 kg/s, init: {m_dot: 0.1 kg/s}}
  ab_metering: {type: fuel-metering, ports: {in: tank, out: ab_manifold}, w_nominal: 0.2 kg/s, init: {m_dot: 0}}

controls:
  speed_demand: {type: table-1d, u: inputs.pla, x: [0, 50, 100, 130], values: [1335, 1440, 1571, 1571],
                 interpolation: linear, init: {y: 1571}}
  speed_loop: {type: pi, measure: {from: nodes.hp_spool.omega}, setpoint: {from: controls.speed_demand.y},
               kp: 2e-4, ki: 1e-3, out_min: 0.01, out_max: 0.3, tt: 0.2 s, track: {from: controls.fuel_command.y},
               init: {u: 0.1, I: 0.1}}
  tt4_loop: {type: pi, measure: {from: nodes.st4.Tt}, setpoint: 1700 K, kp: 1e-4, ki: 1e-3, out_min: 0.01,
             out_max: 0.3, tt: 0.2 s, track: {from: controls.fuel_command.y}, init: {u: 0.15, I: 0.15}}
  fuel_command: {type: min-select, a: {from: controls.speed_loop.u}, b: {from: controls.tt4_loop.u}, width: 0.001,
                 init: {y: 0.1}, actuates: elements.metering.flow}
  throat_schedule: {type: table-1d, u: inputs.pla, x: [0, 100, 130], values: [0.98, 1.0, 1.15],
                    interpolation: linear, init: {y: 1.0}}
  throat_area: {type: gain, u: {from: controls.throat_schedule.y}, gain: 0.0303, init: {y: 0.0303},
                actuates: elements.nozzle.throat_area}
  ab_fuel: {type: table-1d, u: inputs.pla, x: [0, 100, 130], values: [0, 0, 0.15], interpolation: linear,
            actuates: elements.ab_metering.flow}

design:
  # the fan and the compressor on the axi5 design point (R-line 2, corrected speed 1), both turbines on
  # the hpt1269 design point (pr_map 6, corrected speed 1), bypass ratio 0.5, 1600 K at the turbine inlet
  conditions: {pla: 70}
  vary: [elements.fan.design_Tt, elements.hpc.design_Tt, elements.hpt.design_Tt, elements.lpt.design_Tt,
         elements.hpt.design_flow, elements.hpt.design_PR, elements.lpt.design_flow, elements.lpt.design_PR,
         elements.mixer.bypass_area, controls.throat_area.gain]
  targets: {elements.fan.Nc: 1.0, elements.hpc.Nc: 1.0, elements.hpt.Np: 1.0, elements.lpt.Np: 1.0,
            elements.hpc.rline: 2.0, elements.hpt.pr_map: 6.0, elements.fan.rline: 2.0, elements.lpt.pr_map: 6.0,
            elements.splitter.bpr: 0.5, nodes.st4.Tt: 1600 K}

inputs:
  pla: {table: {time: [0, 1, 3, 5, 7, 10], value: [70, 70, 100, 100, 120, 120]}}

monitors:
  turbine_inlet_T: {variable: nodes.st4.Tt, max: 1700 K}
  fan_surge: {variable: elements.fan.surge_margin, min: 0.05}
  hpc_surge: {variable: elements.hpc.surge_margin, min: 0.05}

solver: {t_end: 10 s, rtol: 1e-4, output_interval: 0.1 s, dt_max: 0.5 s}

# Jacobian case: a small single-spool turbojet gas path (about 0.9 kg/s at 36000 rpm) on the
# nasa-frozen model (variable cp, Jet-A): flight condition on the constant-q trajectory, ram inlet,
# compressor and turbine on their maps and a shaft inertia, a duct, a burner fed by fuel metering
# from a liquid supply, volumes at stations 4 and 5 and a CD nozzle to the ambient. The fuel flow is
# a ramp so the metering input moves with time; the far of the cold stations starts just above zero
# (the gas models clip a negative far, which would put a kink at the perturbed state).
# Small on purpose: at full turbojet size (networks/turbojet.yaml, 8.6 kg/s, 1900 N*m on the spool)
# the spool's torque row (equation scale 10 N*m) carries ~1e-11 N*m of round-off from the absolute
# (NASA-datum) enthalpies, which the far column's FD step (1.5e-8 x 0.02) lifts above the check's bound.
format-version: 1
name: engine_gas_path
gas_model: {model: nasa-frozen, fuel: jet-a}
nodes:
  fs: {domain: gaspath, model: gaspath-flight, trajectory: constant-q, boundary: {mach: inputs.mach, q: 47.9 kPa},
       init: {Pt: 187 kPa, Tt: 487 K, far: 0.001}}
  st2: {domain: gaspath, init: {Pt: 162 kPa, Tt: 488 K, far: 0.001}}
  st3: {domain: gaspath, init: {Pt: 600 kPa, Tt: 730 K, far: 0.001}}
  st31: {domain: gaspath, init: {Pt: 590 kPa, Tt: 732 K, far: 0.002}}
  st4: {domain: gaspath, section: hot, storage: {volume: 0.008 m^3}, init: {Pt: 570 kPa, Tt: 1180 K, far: 0.0125}}
  st5: {domain: gaspath, section: hot, storage: {volume: 0.015 m^3}, init: {Pt: 224 kPa, Tt: 965 K, far: 0.0126}}
  ambient: {domain: gaspath, boundary: {Pt: 10.95 kPa, Tt: 216.65 K}}
  spool: {domain: rotational, storage: {inertia: 0.01 kg*m^2}, init: {omega: 33300 rpm}}
  tank: {domain: liquid, fluid: n-dodecane, boundary: {p: 50 bar, T: 300 K}}
  manifold: {domain: liquid, fluid: n-dodecane, init: {p: 6 bar, T: 301 K}}
elements:
  inlet: {type: ram-inlet, ports: {a: fs, b: st2}, mach: {from: nodes.fs.flight_mach}, V0: {from: nodes.fs.V0},
          m_nominal: 1 kg/s, init: {m_dot: 0.86 kg/s}}
  comp: {type: compressor, ports: {a: st2, b: st3, shaft: spool}, map: axi5, design_flow: 0.81 kg/s,
         design_PR: 5, design_eff: 0.85, design_speed: 36000 rpm, design_Tt: 487.5 K,
         init: {m_dot: 0.86 kg/s, rline: 2.15}}
  diffuser: {type: duct, ports: {a: st3, b: st31}, dPqP: 0.02, m_nominal: 1 kg/s, init: {m_dot: 0.87 kg/s}}
  burner: {type: burner, ports: {a: st31, b: st4, fuel: manifold}, dPqP: 0.04, eta: 0.99, m_nominal: 1 kg/s,
           w_nominal: 0.022 kg/s, init: {m_dot: 0.855 kg/s, w_fuel: 0.011 kg/s}}
  turb: {type: turbine, ports: {a: st4, b: st5, shaft: spool}, map: hpt1269, design_flow: 0.315 kg/s,
         design_PR: 2.52, design_eff: 0.89, design_speed: 36000 rpm, design_Tt: 1600 K, mech_eff: 0.99,
         init: {m_dot: 0.873 kg/s, pr_map: 6.07}}
  nozzle: {type: cd-nozzle, ports: {a: st5, b: ambient}, throat_area: 0.00304 m^2, exit_area: 0.0077 m^2,
           m_nominal: 1 kg/s, init: {m_dot: 0.87 kg/s}}
  metering: {type: fuel-metering, ports: {in: tank, out: manifold}, flow: inputs.fuel, w_nominal: 0.022 kg/s,
             init: {m_dot: 0.011 kg/s}}
inputs:
  mach: {ramp: {from: 2.4, to: 2.6, start: 0 s, duration: 1 s}}
  fuel: {ramp: {from: 0.010 kg/s, to: 0.012 kg/s, start: 0 s, duration: 1 s}}

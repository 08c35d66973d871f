# Jacobian case: a gas generator on the two-gas model (constant cp and gamma per section: cold
# before the burner, hot after it) on a test stand: a supply boundary, a compressor and a turbine on
# a shaft held at a fixed speed (a dynamometer), a burner with a fuel supply, a hot volume, a duct
# to a second hot volume and an unchoked CD nozzle (NPR about 1.3, A9/A8 about 1.07) to a back-pressure
# boundary. A second air stream comes from a flight node (altitude trajectory, Mach 1.6) through a
# ram inlet into the compressor inlet station.
format-version: 1
name: engine_two_gas
gas_model: {model: two-gas, cp_cold: 1004.5, gamma_cold: 1.4, cp_hot: 1148, gamma_hot: 1.3333}
nodes:
  supply: {domain: gaspath, boundary: {Pt: 130 kPa, Tt: 300 K, far: 0}}
  fs: {domain: gaspath, model: gaspath-flight, trajectory: altitude, boundary: {mach: 1.6, altitude: inputs.alt},
       init: {Pt: 250 kPa, Tt: 400 K, far: 0.001}}
  st2: {domain: gaspath, init: {Pt: 125 kPa, Tt: 310 K, far: 0.001}}
  st3: {domain: gaspath, init: {Pt: 400 kPa, Tt: 480 K, far: 0.001}}
  st4: {domain: gaspath, section: hot, storage: {volume: 0.01 m^3}, init: {Pt: 380 kPa, Tt: 1200 K, far: 0.02}}
  st5: {domain: gaspath, section: hot, init: {Pt: 200 kPa, Tt: 1000 K, far: 0.02}}
  st6: {domain: gaspath, section: hot, storage: {volume: 0.02 m^3}, init: {Pt: 190 kPa, Tt: 990 K, far: 0.021}}
  ambient: {domain: gaspath, boundary: {Pt: 150 kPa, Tt: 288 K}, init: {Pt: 150 kPa, Tt: 288 K}}
  dyno: {domain: rotational, boundary: {omega: 3500 rad/s}}
  tank: {domain: liquid, fluid: n-dodecane, boundary: {p: 30 bar, T: 300 K}}
  manifold: {domain: liquid, fluid: n-dodecane, init: {p: 4 bar, T: 300 K}}
elements:
  feed: {type: duct, ports: {a: supply, b: st2}, dPqP: 0.03, m_nominal: 1 kg/s, init: {m_dot: 0.5 kg/s}}
  scoop: {type: ram-inlet, ports: {a: fs, b: st2}, mach: {from: nodes.fs.flight_mach}, V0: {from: nodes.fs.V0},
          pi_d: 0.97, m_nominal: 1 kg/s, init: {m_dot: 0.4 kg/s}}
  comp: {type: compressor, ports: {a: st2, b: st3, shaft: dyno}, map: ncp01, design_flow: 0.8 kg/s,
         design_PR: 3.2, design_eff: 0.84, design_speed: 3600 rad/s, design_Tt: 300 K,
         init: {m_dot: 0.85 kg/s, rline: 2.1}}
  burner: {type: burner, ports: {a: st3, b: st4, fuel: manifold}, dPqP: 0.05, eta: 0.97, lhv: 43 MJ/kg,
           m_nominal: 1 kg/s, w_nominal: 0.02 kg/s, init: {m_dot: 0.84 kg/s, w_fuel: 0.017 kg/s}}
  turb: {type: turbine, ports: {a: st4, b: st5, shaft: dyno}, map: lpt2269, design_flow: 0.5 kg/s,
         design_PR: 1.9, design_eff: 0.9, design_speed: 3600 rad/s, design_Tt: 1200 K, mech_eff: 0.98,
         init: {m_dot: 0.86 kg/s, pr_map: 5.5}}
  tailpipe: {type: duct, ports: {a: st5, b: st6}, dPqP: 0.02, m_nominal: 1 kg/s, init: {m_dot: 0.86 kg/s}}
  nozzle: {type: cd-nozzle, ports: {a: st6, b: ambient}, throat_area: inputs.a8, exit_area: 0.0115 m^2,
           m_nominal: 1 kg/s, init: {m_dot: 0.86 kg/s}}
  metering: {type: fuel-metering, ports: {in: tank, out: manifold}, flow: 0.017 kg/s, w_nominal: 0.02 kg/s}
inputs:
  alt: {ramp: {from: 2000 m, to: 2500 m, start: 0 s, duration: 1 s}}
  a8: {ramp: {from: 0.0105 m^2, to: 0.011 m^2, start: 0 s, duration: 1 s}}

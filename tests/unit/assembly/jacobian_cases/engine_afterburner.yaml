# Jacobian case: two afterburner stages in series behind a hot-gas supply (nasa-frozen, jet-a), each fed by
# its own metering valve from an n-dodecane tank, into a volume and a CD nozzle (test_jacobian_check.py also
# checks the lit mode: afterburner@lit).
format-version: 1
name: engine_afterburner
nodes:
  supply: {domain: gaspath, section: hot, boundary: {Pt: 300 kPa, Tt: 1250 K, far: 0.02}}
  mid: {domain: gaspath, section: hot, init: {Pt: 290 kPa, Tt: 1400 K, far: 0.03}}
  plenum: {domain: gaspath, section: hot, storage: {volume: 0.2 m^3}, init: {Pt: 285 kPa, Tt: 1600 K, far: 0.04}}
  ambient: {domain: gaspath, boundary: {Pt: 20 kPa, Tt: 220 K}}
  tank: {domain: liquid, fluid: n-dodecane, boundary: {p: 40 bar, T: 300 K}}
  ring1: {domain: liquid, fluid: n-dodecane, init: {p: 3 bar, T: 305 K}}
  ring2: {domain: liquid, fluid: n-dodecane, init: {p: 3 bar, T: 305 K}}
elements:
  stage1: {type: afterburner-stage, ports: {a: supply, b: mid, fuel: ring1}, dPqP_lit: 0.05, dPqP_unlit: 0.02,
           m_nominal: 10 kg/s, w_nominal: 0.15 kg/s, init: {m_dot: 10 kg/s, w_fuel: 0.12 kg/s}}
  stage2: {type: afterburner-stage, ports: {a: mid, b: plenum, fuel: ring2}, m_nominal: 10 kg/s,
           w_nominal: 0.15 kg/s, init: {m_dot: 10.1 kg/s, w_fuel: 0.1 kg/s}}
  nozzle: {type: cd-nozzle, ports: {a: plenum, b: ambient}, throat_area: 0.04 m^2, exit_area: 0.08 m^2}
  valve1: {type: fuel-metering, ports: {in: tank, out: ring1}, flow: 0.12 kg/s, w_nominal: 0.15 kg/s}
  valve2: {type: fuel-metering, ports: {in: tank, out: ring2}, flow: 0.1 kg/s, w_nominal: 0.15 kg/s}
controls:
  performance: {type: engine-performance, thrust_gross: {from: elements.nozzle.thrust_gross},
                air_flow: {from: elements.stage1.m_dot}, fuel1: {from: elements.stage1.w_fuel},
                fuel2: {from: elements.stage2.w_fuel}, init: {net_thrust: 9000 N, fuel_flow: 0.2 kg/s}}

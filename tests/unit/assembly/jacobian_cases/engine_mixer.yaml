# Jacobian case: a splitter, a bypass duct and a constant-area mixer between a supply and a choked nozzle
# (nasa-frozen air; the core branch through a duct heated by nothing: the two streams differ in pressure).
format-version: 1
name: engine_mixer
nodes:
  supply: {domain: gaspath, boundary: {Pt: 300 kPa, Tt: 600 K}}
  core_in: {domain: gaspath, init: {Pt: 298 kPa, Tt: 600 K}}
  core_out: {domain: gaspath, init: {Pt: 280 kPa, Tt: 600 K}}
  bypass_in: {domain: gaspath, init: {Pt: 297 kPa, Tt: 600 K}}
  bypass_out: {domain: gaspath, init: {Pt: 290 kPa, Tt: 600 K}}
  mixed: {domain: gaspath, storage: {volume: 0.1 m^3}, init: {Pt: 283 kPa, Tt: 600 K}}
  ambient: {domain: gaspath, boundary: {Pt: 100 kPa, Tt: 288 K}}
elements:
  split: {type: splitter, ports: {a: supply, core: core_in, bypass: bypass_in}, dPqP_core: 0.01, dPqP_bypass: 0.02,
          init: {m_core: 6 kg/s, m_bypass: 3 kg/s}}
  core_duct: {type: duct, ports: {a: core_in, b: core_out}, dPqP: 0.06, m_nominal: 6 kg/s, init: {m_dot: 6 kg/s}}
  bypass_duct: {type: duct, ports: {a: bypass_in, b: bypass_out}, dPqP: 0.02, m_nominal: 3 kg/s,
                init: {m_dot: 3 kg/s}}
  mix: {type: mixer, ports: {core: core_out, bypass: bypass_out, b: mixed}, core_area: 0.04 m^2,
        bypass_area: 0.015 m^2, init: {m_core: 6 kg/s, m_bypass: 3 kg/s}}
  nozzle: {type: cd-nozzle, ports: {a: mixed, b: ambient}, throat_area: 0.02 m^2, exit_area: 0.022 m^2,
           m_nominal: 9 kg/s}

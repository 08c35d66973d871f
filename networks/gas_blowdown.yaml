# Proof network 3: an air vessel blowing down through an orifice to ambient.
# 0.1 m3 at 10 bar and 300 K, 1 cm^2 throat. Choked until p falls to about
# 1.89 bar (near t = 6.7 s), then subsonic to equalisation. Adiabatic vessel.
format-version: 1
name: gas_blowdown
nodes:
  vessel: {domain: gas, storage: {volume: 0.1 m3}, init: {p: 10 bar, T: 300 K}, trim: freeze}
  ambient: {domain: gas, boundary: {p: 1 bar, T: 300 K}}
elements:
  throat: {type: gas-orifice, ports: {a: vessel, b: ambient}, area: 1 cm^2, cd: 1.0, m_nominal: 0.2 kg/s}
monitors:
  vessel_cold: {variable: nodes.vessel.T, min: 150 K}
solver:
  t_end: 12 s
  rtol: 1e-6
  atol: 1e-8
  output_interval: 0.05 s

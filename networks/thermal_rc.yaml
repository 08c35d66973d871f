# Proof network 2: a thermal RC chain stepped by a heat input.
# Five heat capacities in a row, each 1 kJ/K, joined by 20 W/K conductors, the
# last one tied to a 300 K ambient through 10 W/K; 500 W switched onto the
# first at t = 0.5 s. Linear, so the exact response is a matrix exponential.
format-version: 1
name: thermal_rc
nodes:
  c1: {domain: thermal, storage: {capacity: 1 kJ/K}, init: {T: 300 K}}
  c2: {domain: thermal, storage: {capacity: 1 kJ/K}, init: {T: 300 K}}
  c3: {domain: thermal, storage: {capacity: 1 kJ/K}, init: {T: 300 K}}
  c4: {domain: thermal, storage: {capacity: 1 kJ/K}, init: {T: 300 K}}
  c5: {domain: thermal, storage: {capacity: 1 kJ/K}, init: {T: 300 K}}
  ambient: {domain: thermal, boundary: {T: 300 K}}
elements:
  heater: {type: heat-source, ports: {a: c1}, heat: inputs.heater_power}
  g12: {type: conductor, ports: {a: c1, b: c2}, conductance: 20 W/K}
  g23: {type: conductor, ports: {a: c2, b: c3}, conductance: 20 W/K}
  g34: {type: conductor, ports: {a: c3, b: c4}, conductance: 20 W/K}
  g45: {type: conductor, ports: {a: c4, b: c5}, conductance: 20 W/K}
  g5a: {type: conductor, ports: {a: c5, b: ambient}, conductance: 10 W/K}
inputs:
  heater_power: {step: {from: 0 W, to: 500 W, at: 0.5 s}}
monitors:
  c1_hot: {variable: nodes.c1.T, max: 400 K}
solver:
  t_end: 200 s
  rtol: 1e-4
  output_interval: 1 s

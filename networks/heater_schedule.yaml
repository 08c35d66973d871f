# Lookup tables and a global mode: a heater whose power follows a 1-D schedule
# (pchip) of a ramp signal, gated by a mode `power` (values off/on, index 0/1)
# that switches off when the mass first exceeds 301.5 K, plus a 2-D bilinear
# table read from time and the mass temperature.
format-version: 1
name: heater_schedule
nodes:
  mass: {domain: thermal, storage: {capacity: 1 kJ/K}, init: {T: 300 K}}
  ambient: {domain: thermal, boundary: {T: 300 K}}
elements:
  loss: {type: conductor, ports: {a: mass, b: ambient}, conductance: 10 W/K}
  heater: {type: heat-source, ports: {a: mass}, heat: {from: controls.gated.y}}
controls:
  sched: {type: table-1d, u: inputs.time_ramp, x: [0, 5, 10], values: [0, 400, 100]}
  gated: {type: product, u1: {from: controls.sched.y}, u2: modes.power}
  grid: {type: table-2d, u1: inputs.time_ramp, u2: {from: nodes.mass.T}, x1: [0, 10], x2: [300, 400],
         values: [0, 1, 10, 11]}
inputs:
  time_ramp: {ramp: {from: 0, to: 10, duration: 10 s}}
modes:
  power: {values: [off, on], initial: on, switch: [{when: "nodes.mass.T > 301.5 K", to: off}]}
monitors:
  warm: {variable: nodes.mass.T, max: 310 K}
solver: {t_end: 10 s, rtol: 1e-7, output_interval: 0.05 s}

# The PI heater loop of pi_heater.yaml with the controller sampled at 2 Hz
# (a discrete controller: zero-order hold between samples).
# A 1 kJ/K mass losing heat to 300 K ambient through 10 W/K, heated by a
# heater whose power a PI controller sets (0 to 1500 W) to hold the mass at
# a set point that steps 300 -> 320 K at t = 1 s.
format-version: 1
name: pi_heater_sampled
nodes:
  mass: {domain: thermal, storage: {capacity: 1 kJ/K}, init: {T: 300 K}}
  ambient: {domain: thermal, boundary: {T: 300 K}}
elements:
  loss: {type: conductor, ports: {a: mass, b: ambient}, conductance: 10 W/K}
  heater:
    type: heat-source
    ports: {a: mass}
    heat: 0 W
    control: {type: pi, measure: {from: nodes.mass.T}, setpoint: inputs.T_set, kp: 100, ki: 4,
              out_min: 0, out_max: 1500, sampled: {rate: 2 Hz}}
inputs:
  T_set: {step: {from: 300 K, to: 320 K, at: 1 s}}
monitors:
  overheat: {variable: nodes.mass.T, max: 330 K}
solver:
  t_end: 120 s
  rtol: 1e-6
  output_interval: 0.1 s

# Proof network 5: a valve driven to its stop.
# A 1 kg slider pushed by a force ramp F = 6 t N moves x = t^3 m and opens a
# control valve (position = x); it reaches its stop x = 1 at t* = 1 s exactly,
# where an event resets its velocity to zero and holds it there.
format-version: 1
name: valve_stop
nodes:
  supply: {domain: liquid, fluid: water, boundary: {p: 3 bar, T: 300 K}}
  drain: {domain: liquid, fluid: water, boundary: {p: 1 bar, T: 300 K}}
elements:
  actuator: {type: slider, mass: 1 kg, damping: 0, x_min: 0 m, x_max: 1 m, force: inputs.push}
  valve: {type: control-valve, ports: {in: supply, out: drain}, kv_max: 10, position: {from: elements.actuator.x}}
inputs:
  push: {ramp: {from: 0 N, to: 12 N, start: 0 s, duration: 2 s}}
solver:
  t_end: 2 s
  dt_max: 0.1 s
  rtol: 1e-8
  atol: 1e-10
  output_interval: 0.02 s

# Proof network 1: a pumped water loop.
# tank -> pump -> pipe1 -> control valve -> pipe2 -> tank. The tank is frozen in
# trim (its mass and energy have no steady value while the pump heats the
# water); the valve closes partly from t = 1 s to 3 s and the loop settles.
format-version: 1
name: liquid_loop
nodes:
  tank: {domain: liquid, fluid: water, storage: {volume: 2 m3}, init: {p: 2 bar, T: 300 K}, trim: freeze}
  n1:   {domain: liquid, fluid: water}
  n2:   {domain: liquid, fluid: water}
  n3:   {domain: liquid, fluid: water}
elements:
  pump:
    type: centrifugal-pump
    ports: {in: tank, out: n1}
    shutoff_head: 40 m
    rated_head: 30 m
    rated_flow: 0.01 m^3/s
    reference_speed: 3000 rpm
    efficiency: 0.7
    speed: 3000 rpm
    m_nominal: 10 kg/s
  pipe1: {type: pipe, ports: {a: n1, b: n2}, length: 20 m, diameter: 5 cm, roughness: 0.05 mm, k_minor: 1.5,
          m_nominal: 10 kg/s}
  valve: {type: control-valve, ports: {in: n2, out: n3}, kv_max: 60, characteristic: equal-percentage,
          position: inputs.valve_cmd, m_nominal: 10 kg/s}
  pipe2: {type: pipe, ports: {a: n3, b: tank}, length: 15 m, diameter: 5 cm, roughness: 0.05 mm, k_minor: 2.0,
          dz: -1 m, m_nominal: 10 kg/s}
inputs:
  valve_cmd: {table: {time: [0 s, 1 s, 3 s, 10 s], value: [1.0, 1.0, 0.6, 0.6]}}
monitors:
  pump_outlet: {variable: nodes.n1.p, max: 6 bar}
solver:
  t_end: 5 s
  rtol: 1e-5
  output_interval: 0.05 s

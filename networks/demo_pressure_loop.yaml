# Demo: a pumped water loop whose pump speed is closed-loop on discharge pressure.
# The valve closes from fully open to 40% between t = 2 s and 4 s and reopens
# from 8 s; a PI controller on pump speed holds the discharge at 4.5 bar, within
# speed limits, and a monitor watches the pump outlet pressure.
format-version: 1
name: demo_pressure_loop
nodes:
  tank: {domain: liquid, fluid: water, storage: {volume: 0.5 m3}, init: {p: 2 bar, T: 300 K}, trim: freeze}
  discharge: {domain: liquid, fluid: water}
  mid: {domain: liquid, fluid: water}
  ret: {domain: liquid, fluid: water}
elements:
  pump:
    type: centrifugal-pump
    ports: {in: tank, out: discharge}
    shutoff_head: 40 m
    rated_head: 30 m
    rated_flow: 0.01 m^3/s
    reference_speed: 3000 rpm
    efficiency: 0.7
    speed: 2500 rpm
    m_nominal: 10 kg/s
    control: {type: pi, measure: {from: nodes.discharge.p}, setpoint: 4.5 bar, kp: 2e-4, ki: 2e-3,
              out_min: 1000 rpm, out_max: 3600 rpm}
  supply_line: {type: pipe, ports: {a: discharge, b: mid}, length: 20 m, diameter: 5 cm, roughness: 0.05 mm,
                k_minor: 1.5, m_nominal: 10 kg/s}
  valve: {type: control-valve, ports: {in: mid, out: ret}, kv_max: 60, characteristic: equal-percentage,
          position: inputs.valve_cmd, m_nominal: 10 kg/s}
  return_line: {type: pipe, ports: {a: ret, b: tank}, length: 15 m, diameter: 5 cm, roughness: 0.05 mm,
                k_minor: 2.0, m_nominal: 10 kg/s}
inputs:
  valve_cmd: {table: {time: [0 s, 2 s, 4 s, 8 s, 10 s], value: [1.0, 1.0, 0.4, 0.4, 0.8]}}
monitors:
  discharge_pressure: {variable: nodes.discharge.p, max: 5 bar}
  pump_power: {variable: elements.pump.shaft_power, max: 5 kW}
solver:
  t_end: 15 s
  rtol: 1e-5
  output_interval: 0.02 s

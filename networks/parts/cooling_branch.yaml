# A reusable sub-network: supply line -> throttling valve -> return line between
# two nodes the including network provides (`external`). Parameters are
# substituted where a value is written `$name`.
format-version: 1
parameters: {length: 10 m, diameter: 4 cm, valve_position: 1.0}
external: [inlet, outlet]
nodes:
  mid: {domain: liquid, fluid: water}
  after_valve: {domain: liquid, fluid: water}
elements:
  supply: {type: pipe, ports: {a: inlet, b: mid}, length: $length, diameter: $diameter, roughness: 0.05 mm,
           k_minor: 1.0, m_nominal: 5 kg/s}
  valve: {type: control-valve, ports: {in: mid, out: after_valve}, kv_max: 40, position: $valve_position,
          m_nominal: 5 kg/s}
  back: {type: pipe, ports: {a: after_valve, b: outlet}, length: $length, diameter: $diameter,
         roughness: 0.05 mm, m_nominal: 5 kg/s}
monitors:
  branch_flow_low: {variable: elements.valve.m_dot, min: 0.5 kg/s}

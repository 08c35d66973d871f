# Two copies of one sub-network (networks/parts/cooling_branch.yaml) in parallel
# between a supply and a return header, with different lengths and valve
# openings: topology and parameters are data (`include:`).
format-version: 1
name: parallel_branches
nodes:
  supply: {domain: liquid, fluid: water, boundary: {p: 3 bar, T: 300 K}}
  header: {domain: liquid, fluid: water}
  drain: {domain: liquid, fluid: water, boundary: {p: 1 bar, T: 300 K}}
elements:
  feed: {type: pipe, ports: {a: supply, b: header}, length: 5 m, diameter: 6 cm, m_nominal: 10 kg/s}
include:
  short: {file: parts/cooling_branch.yaml, parameters: {length: 5 m}, connect: {inlet: header, outlet: drain}}
  long:
    file: parts/cooling_branch.yaml
    parameters: {length: 20 m, valve_position: inputs.long_valve}
    connect: {inlet: header, outlet: drain}
inputs:
  long_valve: {ramp: {from: 1.0, to: 0.3, start: 1 s, duration: 2 s}}
solver: {t_end: 5 s, output_interval: 0.05 s}

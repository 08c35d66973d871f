"""`log: {variables: [...]}` limits what the recording holds; the run's results keep everything."""

from hitecc.record.readback import read_rrd
from hitecc.simulate import Simulation

NETWORK = """format-version: 1
nodes:
  mass: {domain: thermal, storage: {capacity: 1 kJ/K}, init: {T: 300 K}}
  ambient: {domain: thermal, boundary: {T: 300 K}}
elements:
  loss: {type: conductor, ports: {a: mass, b: ambient}, conductance: 10 W/K}
  heater: {type: heat-source, ports: {a: mass}, heat: 100 W}
log: {variables: [nodes.mass.T]}
solver: {t_end: 10 s, output_interval: 1 s}
"""


def test_only_the_logged_variables_are_recorded(tmp_path):
    path = tmp_path / "logged.yaml"
    path.write_text(NETWORK)
    rrd = tmp_path / "logged.rrd"
    result = Simulation.from_file(path).run(rrd=rrd)
    recorded = read_rrd(rrd)
    assert "nodes.mass.T" in recorded
    assert not any(name.startswith(("nodes.ambient", "elements.")) for name in recorded)
    times, values = recorded["nodes.mass.T"]
    assert list(values) == list(result["nodes.mass.T"])  # the recording holds the run's values
    assert "elements.loss.Q_dot" in result.names  # results in memory are complete

"""A run that fails mid-transient exits 3, names the cause, and keeps what it recorded."""

from pathlib import Path

import numpy as np

from hitecc.cli.main import main
from hitecc.record.readback import read_events, read_rrd

NETWORKS = Path(__file__).parents[2] / "networks"


def test_failed_transient_keeps_the_recording(tmp_path, capsys):
    rrd, summary = tmp_path / "fail.rrd", tmp_path / "fail.json"
    # a step must shrink below dt_min right after the heater switches on at 0.5 s
    code = main(["solve", str(NETWORKS / "thermal_rc.yaml"), "--quiet", "--rrd", str(rrd), "--json", str(summary),
                 "--set", "solver.dt_min=20", "--set", "solver.dt_max=40", "--set", "solver.output_interval=0.1"])
    err = capsys.readouterr().err
    assert code == 3
    assert "below dt_min" in err and "nodes.c1.T" in err  # the failure names the unknowns
    data = read_rrd(rrd)
    times, temps = data["nodes.c1.T"]
    assert len(times) >= 5 and times[-1] >= 0.5 - 1e-9  # everything up to the failure is there
    assert np.allclose(temps, 300.0)  # before the step the chain sits at ambient
    events = read_events(rrd)
    assert events and events[-1][1] == "ERROR" and "dt_min" in events[-1][2]


def test_control_annotation_on_a_node(tmp_path):
    from hitecc.simulate import Simulation

    net = tmp_path / "node_control.yaml"
    net.write_text("""format-version: 1
nodes:
  mass: {domain: thermal, storage: {capacity: 1 kJ/K}, init: {T: 300 K}}
  ambient:
    domain: thermal
    boundary: {T: 300 K}
    control: {type: gain, u: inputs.T_amb, gain: 1.0}
elements:
  loss: {type: conductor, ports: {a: mass, b: ambient}, conductance: 10 W/K}
inputs:
  T_amb: {step: {from: 300 K, to: 310 K, at: 1 s}}
solver: {t_end: 101 s, rtol: 1e-8, atol: 1e-10, output_interval: 1 s}
""")
    result = Simulation.from_file(net).run()
    t = result.times
    T = result["nodes.mass.T"]
    # first-order response of the mass to the ambient step: tau = C/G = 100 s
    expected = np.where(t < 1.0, 300.0, 310.0 - 10.0 * np.exp(-(t - 1.0) / 100.0))
    assert np.max(np.abs(T - expected)) < 1e-4  # tolerances 1e-8 of ~300 K per step
    assert result["nodes.ambient.T"][-1] == 310.0

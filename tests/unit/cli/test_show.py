"""`hitecc show NET`: the network as text tables."""

from __future__ import annotations

import re
from pathlib import Path

from hitecc.cli.main import main
from hitecc.simulate import Simulation

NETWORKS = Path(__file__).parents[3] / "networks"
DEMO, PARALLEL = str(NETWORKS / "demo_pressure_loop.yaml"), str(NETWORKS / "parallel_branches.yaml")


def show(capsys, *args) -> tuple[int, str, str]:
    code = main(["show", *args])
    out, err = capsys.readouterr()
    return code, out, err


def section(text: str, title: str) -> list[list[str]]:
    """Rows (cells split on runs of 2+ spaces) of the table under a `title (n)` heading."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(title))
    rows = []
    for line in lines[start + 1:]:
        if not line.strip():
            break
        if set(line.strip()) <= {"-", " "}:
            continue
        rows.append(re.split(r"\s{2,}", line.strip()))
    return rows


def test_demo_control_row(capsys):
    code, out, _ = show(capsys, DEMO)
    assert code == 0
    header, *rows = section(out, "controls (1)")
    assert header[:3] == ["control", "type", "effector"] and "sensed" in header
    (row,) = rows
    cell = dict(zip(header, row, strict=True))
    assert cell["control"] == "pump" and cell["type"] == "pi"
    assert cell["effector"] == "elements.pump.speed"
    assert cell["control variable"] == "controls.pump.u"
    assert cell["loop"] == "closed loop"
    assert cell["sensed"] == "nodes.discharge.p"
    assert cell["regulated (set point)"] == "450000 Pa"  # 4.5 bar, in SI with the measured variable's unit


def test_demo_nodes_elements_monitors(capsys):
    _, out, _ = show(capsys, DEMO)
    nodes = {r[0]: r for r in section(out, "nodes (4)")[1:]}
    assert nodes["tank"][1:3] == ["liquid", "liquid-volume"] and "trim freeze" in nodes["tank"][-1]
    assert nodes["discharge"][2] == "liquid-junction"
    elements = {r[0]: r for r in section(out, "elements (4)")[1:]}
    assert elements["pump"][1:3] == ["centrifugal-pump", "in -> tank, out -> discharge"]
    assert elements["valve"][3] == "position=inputs.valve_cmd"
    monitors = {r[0]: r for r in section(out, "monitors (2)")[1:]}
    assert monitors["discharge_pressure"][1:] == ["nodes.discharge.p", "max 500000 Pa"]
    assert monitors["pump_power"][2] == "max 5000 W"


def check_counts(out: str, network: str) -> None:
    sim = Simulation.from_file(network)
    header, *rows = section(out, "unknowns and equations")
    col = {name: k for k, name in enumerate(header)}
    total = rows[-1]
    assert total[0] == "total"
    body = [r for r in rows[:-1]]
    diff = sum(int(r[col["differential"]]) for r in body)
    alg = sum(int(r[col["algebraic"]]) for r in body)
    eqs = sum(int(r[col["equations"]]) for r in body)
    # the total row has no kind cell, so its numbers are its last five cells
    t_inst, t_diff, t_alg, t_unk, t_eq = map(int, total[1:])
    assert (t_diff, t_alg, t_unk, t_eq) == (diff, alg, diff + alg, eqs)
    assert t_unk == sim.system.n == t_eq and t_diff == int(sim.system.differential.sum())
    assert t_inst == len(sim.network.components())


def test_counts_match_the_system(capsys):
    for network in (DEMO, PARALLEL):
        code, out, _ = show(capsys, network)
        assert code == 0
        check_counts(out, network)
    _, out, _ = show(capsys, DEMO)
    rows = {r[0]: r for r in section(out, "unknowns and equations")[1:]}
    assert rows["liquid-volume"][1:6] == ["node", "1", "2", "0", "2"]  # p and h differential
    assert rows["pi"][1:6] == ["control", "1", "1", "1", "2"]  # integral I differential, u algebraic


def test_parallel_branches_includes_and_prefixes(capsys):
    code, out, _ = show(capsys, PARALLEL)
    assert code == 0
    includes = {r[0]: r for r in section(out, "includes (2)")[1:]}
    assert includes["long"][1:] == ["parts/cooling_branch.yaml", "length=20 m, valve_position=inputs.long_valve",
                                    "inlet -> header, outlet -> drain"]
    elements = {r[0]: r for r in section(out, "elements (7)")[1:]}
    assert elements["long.valve"][3] == "position=inputs.long_valve"
    assert elements["short.supply"][2] == "a -> header, b -> short.mid"
    nodes = {r[0]: r for r in section(out, "nodes (7)")[1:]}
    assert nodes["supply"][-1] == "boundary p=300000 Pa, T=300 K"
    assert "controls (" not in out and "modes (" not in out


def test_set_override_is_applied(capsys):
    _, out, _ = show(capsys, PARALLEL, "--set", "include.long.parameters.length=7 m")
    assert {r[0]: r for r in section(out, "includes (2)")[1:]}["long"][2].startswith("length=7 m")


def test_bad_input_is_located_exit_2(capsys, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text((NETWORKS / "demo_pressure_loop.yaml").read_text().replace("length: 20 m", "lenght: 20 m"))
    code, out, err = show(capsys, str(bad))
    assert code == 2 and out == ""
    assert f"{bad}:" in err and "lenght" in err and "Traceback" not in err
    code, _, err = show(capsys, DEMO, "--set", "elements.pump9.speed=1")
    assert code == 2 and "pump9" in err


def test_promoted_outputs_are_counted(capsys, tmp_path):
    # a block reading an element output (Q_dot of a conductor) turns it into an unknown with its own equation
    net = tmp_path / "promoted.yaml"
    net.write_text("""\
format-version: 1
nodes:
  mass: {domain: thermal, storage: {capacity: 1 kJ/K}, init: {T: 300 K}}
  ambient: {domain: thermal, boundary: {T: 290 K}}
elements:
  loss: {type: conductor, ports: {a: mass, b: ambient}, conductance: 10 W/K}
controls:
  sensor: {type: lag, u: {from: elements.loss.Q_dot}, tau: 1 s}
""")
    code, out, _ = show(capsys, str(net))
    assert code == 0
    check_counts(out, str(net))
    rows = {r[0]: r for r in section(out, "unknowns and equations")[1:]}
    assert rows["(outputs read by others)"][1:] == ["promoted", "-", "0", "1", "1", "1"]
    (row,) = section(out, "controls (1)")[1:]
    assert row[:5] == ["sensor", "lag", "-", "controls.sensor.y", "closed loop"]

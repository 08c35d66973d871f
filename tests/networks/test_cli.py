"""The `hitecc` command line: check, --steady, --set, --json -, --strict, bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hitecc.cli.main import main

NETWORKS = Path(__file__).parents[2] / "networks"
LOOP, HEATER = str(NETWORKS / "liquid_loop.yaml"), str(NETWORKS / "pi_heater.yaml")


def solve(tmp_path, network, *extra):
    j, r = tmp_path / "s.json", tmp_path / "r.rrd"
    code = main(["solve", network, "--quiet", "--json", str(j), "--rrd", str(r), *extra])
    return code, (json.loads(j.read_text()) if j.exists() else None)


def test_check_ok(capsys):
    assert main(["check", LOOP]) == 0
    out = capsys.readouterr().out
    assert "ok" in out and "12 unknowns" in out  # 4 nodes x (p, h) + 4 flows


def test_check_bad_override_is_input_error(capsys):
    assert main(["check", LOOP, "--set", "elements.pipe9.length=3 m"]) == 2
    err = capsys.readouterr().err
    assert "pipe9" in err and "Traceback" not in err


def test_steady_runs_no_transient(tmp_path):
    code, s = solve(tmp_path, LOOP, "--steady")
    assert code == 0 and s["status"] == "ok"
    assert s["solver"]["steps"] == 0 and s["solver"]["rejected_steps"] == 0
    assert s["sim_time_s"] == 0.0 and s["timing"]["transient_s"] == 0.0
    assert s["final_values"]["nodes.tank.p"] == pytest.approx(2e5)


def test_set_t_end_changes_sim_time(tmp_path):
    code, s = solve(tmp_path, HEATER, "--set", "solver.t_end=0.5")
    assert code == 0 and s["sim_time_s"] == pytest.approx(0.5, abs=1e-12)
    code, s = solve(tmp_path, HEATER, "--t-end", "2 s")
    assert code == 0 and s["sim_time_s"] == pytest.approx(2.0, abs=1e-12)


def test_json_to_stdout(tmp_path, capsys):
    # not --quiet: with --json - stdout must still hold nothing but the JSON document
    assert main(["solve", HEATER, "--set", "solver.t_end=2", "--json", "-", "--rrd", str(tmp_path / "r.rrd")]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["network"] == "pi_heater" and summary["status"] == "ok"
    assert summary["sim_time_s"] == pytest.approx(2.0)


def test_strict_exit_code(tmp_path):
    # the set point is 320 K, so a 305 K limit on the mass temperature is exceeded
    lowered = ["--set", "monitors.overheat.max=305 K"]
    code, s = solve(tmp_path, HEATER, *lowered, "--strict")
    assert code == 4
    assert s["status"] == "ok" and [m["exceeded"] for m in s["monitors"]] == [True]
    assert main(["solve", HEATER, "--quiet", "--rrd", str(tmp_path / "a.rrd"), *lowered]) == 0  # not strict
    assert main(["solve", HEATER, "--quiet", "--rrd", str(tmp_path / "b.rrd"), "--strict"]) == 0  # within limits

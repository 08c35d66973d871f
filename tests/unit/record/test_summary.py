"""Run summary JSON and text view, and the progress bar."""

import io
import json
import math

import numpy as np

from hitecc.record.progress import Progress
from hitecc.record.summary import Timing, build_summary, format_summary, write_summary

MONITORS = [
    {
        "name": "fuel_T",
        "variable": "nodes.fuel.T",
        "max": 400.0,
        "min": None,
        "exceeded": True,
        "exceedances": [
            {"first_time": 1.5, "duration": 0.25, "worst": 410.0},
            {"first_time": 3.0, "duration": 0.5, "worst": 420.0},
        ],
    },
    {
        "name": "tank_p_low",
        "variable": "nodes.tank.p",
        "max": None,
        "min": 1e5,
        "exceeded": False,
        "exceedances": [],
    },
]


def _summary(**extra):
    return build_summary(
        network="demo",
        final_values={f"nodes.n{i:02d}.p": 1e5 + i for i in range(30)} | {"nodes.bad.T": math.nan},
        monitors=MONITORS,
        solver={
            "steps": 10,
            "newton_iterations": 25,
            "jacobians": 2,
            "factorisations": 3,
            "colours": 4,
            "rejected_steps": 1,
            "events": 0,
        },
        sim_time_s=5.0,
        timing=Timing(load_s=0.1, total_s=1.0),
        extra=extra or None,
    )


def test_json_is_strict(tmp_path):
    s = _summary(units={"nodes.n00.p": "Pa"}, residual=np.float64(np.inf), counts=np.array([1, 2]))
    dest = tmp_path / "out" / "summary.json"
    write_summary(s, str(dest))
    text = dest.read_text()
    assert "NaN" not in text and "Infinity" not in text
    data = json.loads(text, parse_constant=lambda c: (_ for _ in ()).throw(ValueError(c)))
    assert data["final_values"]["nodes.bad.T"] is None
    assert data["residual"] is None and data["counts"] == [1, 2]
    assert data["solver"]["colours"] == 4 and data["timing"]["load_s"] == 0.1


def test_write_stdout(capsys):
    write_summary(_summary(), "-")
    assert json.loads(capsys.readouterr().out)["network"] == "demo"


def test_format_mentions_monitors_and_limits_values():
    text = format_summary(_summary(units={"nodes.n00.p": "Pa"}), width=100)
    for m in MONITORS:
        assert m["name"] in text
    assert "not exceeded" in text
    assert "first at t=1.5 s" in text and "worst 420" in text
    assert "= 100000 Pa" in text
    assert len([ln for ln in text.splitlines() if " = " in ln]) == 20
    assert all(len(ln) <= 100 for ln in text.splitlines())
    assert "steps 10" in text


def test_progress_disabled_without_tty_and_forced():
    quiet = io.StringIO()
    p = Progress(0.0, 2.0, stream=quiet)
    p.update(1.0)
    p.close()
    assert quiet.getvalue() == ""
    out = io.StringIO()
    with Progress(0.0, 2.0, force=True, stream=out) as p:
        p.update(1.0)
        p.update(1.5)  # rate-limited: not drawn
    text = out.getvalue()
    assert text.count("\r") == 2 and "50.0%" in text and text.endswith("\n")
    assert "75.0%" in text.split("\r")[-1]  # close() draws the latest state

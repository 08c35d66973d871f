"""Recorder -> .rrd -> readback round trips."""

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from hitecc.record.readback import read_events, read_rrd, split_entity_path
from hitecc.record.recorder import Recorder, entity_path

VARS = ["nodes.tank.p", "elements.pump-1.m_dot", "controls.loop-a.u"]
UNITS = {"nodes.tank.p": "Pa", "elements.pump-1.m_dot": "kg/s", "controls.loop-a.u": "1"}
RERUN = Path("/work/venv/bin/rerun")


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """3 variables x 2500 rows with flush_every=1000, so each entity spans 3 chunks."""
    path = tmp_path_factory.mktemp("rec") / "sub" / "run.rrd"
    rng = np.random.default_rng(1)
    times = np.arange(2500) * 1e-3
    data = rng.normal(size=(2500, 3)) * [1e5, 1.0, 1e-3]
    data[10, 1] = np.nan
    with Recorder(path, VARS, UNITS, flush_every=1000, recording_name="t", properties={"dt": 1e-3}) as rec:
        rec.log_graph([("tank", "tank", "node"), ("pump-1", "pump 1", "element")], [("tank", "pump-1")])
        for t, row in zip(times, data, strict=True):
            rec.append(t, row)
        rec.event(0.5, "mode switch: pump-1 on", "INFO")
        rec.event(1.25, "step rejected", "WARN")
    return path, times, data


def test_values_round_trip_exactly(recorded):
    path, times, data = recorded
    back = read_rrd(path)
    assert sorted(back) == sorted(VARS)
    for j, var in enumerate(VARS):
        t, v = back[var]
        np.testing.assert_allclose(t, times, rtol=0, atol=1e-12)  # ns resolution on the timeline
        np.testing.assert_array_equal(v, data[:, j])  # NaN compares equal here


def test_events_round_trip(recorded):
    expected = [(0.5, "INFO", "mode switch: pump-1 on"), (1.25, "WARN", "step rejected")]
    assert read_events(recorded[0]) == expected


@pytest.mark.parametrize("name", ["pump-1", "a b/c", "x:y", "t[0]", "é€", "back\\slash"])
def test_entity_path_escaping_round_trip(name):
    ent = entity_path(f"elements.{name}.m_dot")
    assert ent.startswith("/elements/")
    assert split_entity_path(ent) == ["elements", name, "m_dot"]


def test_exception_inside_with_keeps_rows(tmp_path):
    path = tmp_path / "fail.rrd"
    with pytest.raises(RuntimeError, match="solver failed"):
        with Recorder(path, VARS[:2], UNITS, flush_every=10_000) as rec:
            for k in range(5):
                rec.append(0.1 * k, np.array([k, -k], dtype=float))
            rec.event(0.4, "solver failed", "ERROR")
            raise RuntimeError("solver failed")
    back = read_rrd(path)
    np.testing.assert_array_equal(back["nodes.tank.p"][1], np.arange(5.0))
    np.testing.assert_array_equal(back["elements.pump-1.m_dot"][1], -np.arange(5.0))
    assert read_events(path) == [(0.4, "ERROR", "solver failed")]
    rec.close()  # idempotent


def test_growth_and_validation(tmp_path):
    path = tmp_path / "grow.rrd"
    rec = Recorder(path, ["inputs.cmd"], {}, flush_every=100_000)
    for k in range(1000):  # beyond the initial capacity: exercises doubling
        rec.append(float(k), np.array([k * 0.5]))
    with pytest.raises(ValueError):
        rec.append(1.0, np.array([1.0, 2.0]))
    rec.close()
    with pytest.raises(RuntimeError):
        rec.append(2.0, np.array([1.0]))
    t, v = read_rrd(path)["inputs.cmd"]
    np.testing.assert_array_equal(t, np.arange(1000.0))
    np.testing.assert_array_equal(v, np.arange(1000) * 0.5)


@pytest.mark.skipif(not RERUN.exists() and shutil.which("rerun") is None, reason="rerun CLI not found")
def test_rrd_verify(recorded):
    exe = str(RERUN) if RERUN.exists() else shutil.which("rerun")
    res = subprocess.run([exe, "rrd", "verify", str(recorded[0])], capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stdout + res.stderr

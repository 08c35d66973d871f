"""Recording through the recorder process (hitecc.record.remote) against recording in-process."""

import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
from rerun.chunk import RrdReader

from hitecc.record import remote
from hitecc.record.readback import read_events, read_rrd
from hitecc.simulate import Simulation

ROOT = Path(__file__).resolve().parents[3]


def _chunk_contents(path: Path) -> dict:
    """(entity, static) -> the component columns the file holds for it."""
    out: dict = {}
    for chunk in RrdReader(str(path)).stream():
        out.setdefault((chunk.entity_path, chunk.is_static), set()).update(chunk.to_record_batch().schema.names)
    return out


def _same_recording(a: Path, b: Path) -> None:
    ra, rb = read_rrd(a), read_rrd(b)
    assert ra.keys() == rb.keys()
    for var in ra:
        np.testing.assert_array_equal(ra[var][0], rb[var][0], err_msg=var)
        np.testing.assert_array_equal(ra[var][1], rb[var][1], err_msg=var)
    assert read_events(a) == read_events(b)
    assert _chunk_contents(a) == _chunk_contents(b)


@pytest.mark.parametrize("network", ["heater_schedule", "valve_stop"])
def test_process_and_thread_recordings_are_the_same(network, tmp_path, monkeypatch):
    """Mode colours, events, monitor limits, properties and every series: the same file content."""
    files = {}
    for mode in ("thread", "process"):
        monkeypatch.setenv(remote.ENV, mode)
        files[mode] = tmp_path / f"{mode}.rrd"
        result = Simulation.from_file(ROOT / "networks" / f"{network}.yaml").run(rrd=files[mode])
        assert result.status == "ok"
    _same_recording(files["thread"], files["process"])
    assert read_events(files["process"]) or network == "heater_schedule"


def test_many_small_blocks_keep_every_row_in_order(tmp_path, monkeypatch):
    """Blocks of 7 rows: the two shared blocks are reused many times; the solver waits for the
    recorder process whenever it runs a block ahead, and no row is lost or reordered."""
    monkeypatch.setattr(remote, "MAX_BLOCK_ROWS", 7)
    monkeypatch.setenv(remote.ENV, "process")
    path = tmp_path / "small.rrd"
    result = Simulation.from_file(ROOT / "networks" / "heater_schedule.yaml").run(rrd=path)
    back = read_rrd(path)
    var = "nodes.heater_mass.T" if "nodes.heater_mass.T" in back else sorted(back)[0]
    t, values = back[var]
    np.testing.assert_allclose(t, result.times, rtol=0, atol=1e-9)  # the file keeps whole nanoseconds
    np.testing.assert_array_equal(values, result[var])


def test_recorder_process_death_is_a_clear_error(tmp_path, monkeypatch):
    monkeypatch.setenv(remote.ENV, "process")
    rec = remote.open_recording(tmp_path / "x.rrd", Simulation.from_file(ROOT / "networks" / "thermal_rc.yaml").network,
                                ["a"], {"a": "K"}, t_end=1.0)
    rec.append(0.0, np.array([1.0]))
    remote.server().process.kill()
    remote.server().process.wait()
    with pytest.raises(remote.RecorderError, match="recorder process stopped"):
        for k in range(5000):  # the death shows at the next exchange: a full block or the close
            rec.append(k * 1e-3, np.array([1.0]))
        rec.close()
    assert remote.server().alive()  # the next recording starts a new process


def test_a_killed_solver_still_leaves_what_it_sent(tmp_path):
    """The solver process dies without closing: the recorder process reads end of file, closes
    the recording and removes the shared buffer file."""
    path = tmp_path / "killed.rrd"
    script = textwrap.dedent(f"""
        import os, sys
        import numpy as np
        from hitecc.record import remote
        from hitecc.simulate import Simulation
        net = Simulation.from_file({str(ROOT / "networks" / "thermal_rc.yaml")!r}).network
        remote.MAX_BLOCK_ROWS = 10
        rec = remote.open_recording({str(path)!r}, net, ["nodes.x.T"], {{"nodes.x.T": "K"}}, t_end=1.0)
        for k in range(30):
            rec.append(k * 0.1, np.array([300.0 + k]))
        rec.event(1.5, "about to die")
        print(remote.server().process.pid, remote.server().buffer_path, flush=True)
        os._exit(3)
    """)
    # run outside the checkout: `-c` puts the working directory first on sys.path, and a source tree's
    # hitecc/ lacks hitecc.library (installed from library/)
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120,
                         env={**os.environ, remote.ENV: "process"}, cwd=tmp_path)
    assert out.returncode == 3, out.stderr
    pid, buffer = out.stdout.split()
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and Path(f"/proc/{pid}").exists():
        time.sleep(0.05)
    t, values = read_rrd(path)["nodes.x.T"]
    np.testing.assert_allclose(t, np.arange(30) * 0.1, rtol=0, atol=1e-9)  # three full blocks were sent
    np.testing.assert_array_equal(values, 300.0 + np.arange(30))
    assert not Path(buffer).exists()


def test_a_script_without_main_guard_records_once(tmp_path):
    """The recorder process is `python -m hitecc.record.remote`, not multiprocessing's spawn, which
    would run the caller's script again."""
    script = tmp_path / "run.py"
    script.write_text(textwrap.dedent(f"""
        from hitecc.simulate import Simulation
        print("run", flush=True)
        Simulation.from_file({str(ROOT / "networks" / "thermal_rc.yaml")!r}).run(rrd={str(tmp_path / "s.rrd")!r})
    """))
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=120,
                         env={**os.environ, remote.ENV: "process"}, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["run"]
    assert read_rrd(tmp_path / "s.rrd")


def test_without_a_recorder_process_the_run_records_in_process(tmp_path, monkeypatch):
    """A machine where the process cannot start (no POSIX descriptor passing, say): the same file,
    written by the in-process recorder."""
    def refuse(self):
        raise OSError("no processes here")

    monkeypatch.setenv(remote.ENV, "process")
    monkeypatch.setattr(remote, "_server", None)
    monkeypatch.setattr(remote._Server, "__init__", refuse)
    path = tmp_path / "fallback.rrd"
    result = Simulation.from_file(ROOT / "networks" / "thermal_rc.yaml").run(rrd=path)
    assert result.status == "ok"
    t, values = read_rrd(path)["nodes.c1.T"]
    np.testing.assert_array_equal(values, result["nodes.c1.T"])


def test_a_second_recording_meanwhile_records_in_process(tmp_path, monkeypatch):
    """One recording at a time goes through the recorder process (another thread's, say, while the
    first is open): the second is written in-process, and both files are complete."""
    from hitecc.record.recorder import Recorder

    monkeypatch.setenv(remote.ENV, "process")
    net = Simulation.from_file(ROOT / "networks" / "thermal_rc.yaml").network
    first = remote.open_recording(tmp_path / "a.rrd", net, ["nodes.x.T"], {"nodes.x.T": "K"}, t_end=1.0)
    second = remote.open_recording(tmp_path / "b.rrd", net, ["nodes.x.T"], {"nodes.x.T": "K"}, t_end=1.0)
    assert isinstance(first, remote.RemoteRecorder) and isinstance(second, Recorder)
    for k in range(5):
        first.append(0.1 * k, np.array([300.0 + k]))
        second.append(0.1 * k, np.array([400.0 + k]))
    first.close()
    second.close()
    np.testing.assert_array_equal(read_rrd(tmp_path / "a.rrd")["nodes.x.T"][1], 300.0 + np.arange(5))
    np.testing.assert_array_equal(read_rrd(tmp_path / "b.rrd")["nodes.x.T"][1], 400.0 + np.arange(5))
    third = remote.open_recording(tmp_path / "c.rrd", net, ["nodes.x.T"], {"nodes.x.T": "K"}, t_end=1.0)
    assert isinstance(third, remote.RemoteRecorder)  # free again once the first has closed
    third.close()


def test_an_unknown_recorder_mode_is_named_with_the_allowed_ones(monkeypatch):
    monkeypatch.setenv(remote.ENV, "proces")
    with pytest.raises(ValueError, match=r"HITECC_RECORDER='proces': expected one of process, thread"):
        remote.enabled()
    monkeypatch.setenv(remote.ENV, "Thread")
    assert not remote.enabled()


def test_solve_with_an_unknown_recorder_mode_exits_2(monkeypatch, capsys):
    from hitecc.cli.main import main

    monkeypatch.setenv(remote.ENV, "bogus")
    assert main(["solve", str(ROOT / "networks" / "thermal_rc.yaml"), "--quiet"]) == 2
    assert "HITECC_RECORDER='bogus': expected one of process, thread" in capsys.readouterr().err

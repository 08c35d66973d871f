"""`hitecc view`: bad files (exit 2), the native command line (launch mocked), and the web viewer
end to end in headless Chromium (skipped when no chromium is on PATH).

The end-to-end test drives Chromium over the DevTools protocol on a pipe (--remote-debugging-pipe:
NUL-terminated JSON on fds 3 and 4, no extra packages). A plain `chromium --screenshot` does not
work for this page: it shoots as soon as the document loads, while the viewer (a wasm app drawn by
WebGL on SwiftShader) is still on its "Loading Application Bundle" screen, even with
--virtual-time-budget.
"""

from __future__ import annotations

import argparse
import base64
import io
import json
import os
import queue
import select
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from hitecc.cli import view

ROOT = Path(__file__).resolve().parents[3]
NETWORK = ROOT / "networks" / "thermal_rc.yaml"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync"]
TEST_BUDGET = 55.0  # seconds for the whole end-to-end test; every wait below is cut to what is left
MIN_STD = 10.0  # grey-level standard deviation of a screenshot that is not blank (loading screen: ~1.2)
MIN_HUES = 4  # hues (of 12) with >= 30 saturated pixels below the top bar: welcome screen 1 (its blue), plots 8
WINDOW = (800, 600)  # the page gets 800x513; 1280x800 took 25-36 s to draw the data here (SwiftShader, 2 busy cores)


def run_view(argv: list[str]) -> int:
    """Parse with only the view subcommand (independent of the other commands) and run it."""
    parser = argparse.ArgumentParser(prog="hitecc")
    view.add_parser(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(["view", *argv])
    return args.handler(args)


def fake_rrd(path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(b"RRF2" + bytes(60))
    return path


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def listening(port: int) -> bool:
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=0.5):
            return True
    except OSError:
        return False


def hitecc_command() -> list[str]:
    beside = Path(sys.executable).parent / "hitecc"
    return [str(beside)] if beside.is_file() else [sys.executable, "-m", "hitecc.cli.main"]


# -- registration, bad input --------------------------------------------------------
def test_view_is_a_subcommand():
    from hitecc.cli.main import commands

    assert view in commands() and view.ORDER == 70


def test_missing_file_is_exit_2_with_suggestion(tmp_path, capsys):
    fake_rrd(tmp_path / "thermal_rc.rrd")
    assert run_view([str(tmp_path / "thermal-rc.rrd")]) == 2
    err = capsys.readouterr().err
    assert "no such recording" in err and "did you mean" in err and str(tmp_path / "thermal_rc.rrd") in err
    assert "Traceback" not in err


def test_missing_folder_is_exit_2(tmp_path, capsys):
    assert run_view([str(tmp_path / "nowhere" / "x.rrd")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_not_rrd_is_exit_2(tmp_path, capsys):
    (tmp_path / "run.yaml").write_text("nodes: {}\n")
    fake_rrd(tmp_path / "run.rrd")
    assert run_view([str(tmp_path / "run.yaml")]) == 2
    err = capsys.readouterr().err
    assert "not a Rerun recording" in err and ".yaml" in err and str(tmp_path / "run.rrd") in err


def test_rrd_name_without_rrd_content_is_exit_2(tmp_path, capsys):
    (tmp_path / "text.rrd").write_text("hello")
    (tmp_path / "empty.rrd").write_bytes(b"")
    assert run_view([str(tmp_path / "text.rrd")]) == 2
    assert run_view([str(tmp_path / "empty.rrd")]) == 2
    err = capsys.readouterr().err
    assert "does not start with the .rrd header" in err and "is empty" in err


def test_folder_is_exit_2(tmp_path, capsys):
    fake_rrd(tmp_path / "a.rrd")
    assert run_view([str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "is a folder" in err and str(tmp_path / "a.rrd") in err


def test_web_port_in_use_is_exit_2(tmp_path, capsys):
    rrd = fake_rrd(tmp_path / "x.rrd")
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        assert run_view([str(rrd), "--web", "--port", str(port)]) == 2
    assert f"port {port} on 127.0.0.1 is already in use" in capsys.readouterr().err


def test_web_ports_must_differ_and_be_ports(tmp_path, capsys):
    rrd = fake_rrd(tmp_path / "x.rrd")
    assert run_view([str(rrd), "--web", "--port", "70000"]) == 2
    assert run_view([str(rrd), "--web", "--port", "9999", "--grpc-port", "9999"]) == 2
    err = capsys.readouterr().err
    assert "is not a port" in err and "both 9999" in err


# -- command lines ---------------------------------------------------------------------
class FakePopen:
    """Stands in for subprocess.Popen: records the command, exits with `code`."""

    calls: list[list[str]] = []
    code = 0

    def __init__(self, cmd, **kwargs):
        FakePopen.calls.append(list(cmd))

    def wait(self, timeout=None):
        return FakePopen.code

    def poll(self):
        return FakePopen.code


@pytest.fixture
def fake_popen(monkeypatch):
    FakePopen.calls, FakePopen.code = [], 0
    monkeypatch.setattr(view.subprocess, "Popen", FakePopen)
    return FakePopen


def test_native_command_line(tmp_path, monkeypatch, fake_popen):
    monkeypatch.setenv("DISPLAY", ":99")
    rrd = fake_rrd(tmp_path / "x.rrd")
    assert run_view([str(rrd)]) == 0
    [cmd] = fake_popen.calls
    exe = Path(cmd[0])
    assert exe.name in ("rerun", "rerun.exe") and exe.is_file()
    assert cmd[1:] == ["--bind", "127.0.0.1", str(rrd)]


def test_native_viewer_failure_is_exit_1(tmp_path, monkeypatch, fake_popen, capsys):
    monkeypatch.setenv("DISPLAY", ":99")
    fake_popen.code = 1
    assert run_view([str(fake_rrd(tmp_path / "x.rrd"))]) == 1
    assert "exited with code 1" in capsys.readouterr().err


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the display check is Linux-only")
def test_native_without_display_suggests_web(tmp_path, monkeypatch, fake_popen, capsys):
    for var in ("DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"):
        monkeypatch.delenv(var, raising=False)
    rrd = fake_rrd(tmp_path / "x.rrd")
    assert run_view([str(rrd)]) == 2
    assert fake_popen.calls == []
    assert f"hitecc view {rrd} --web" in capsys.readouterr().err


def test_web_command_line_and_url():
    cmd = view.web_command("/x/rerun", Path("r.rrd"), 9090, 40000)
    assert cmd == ["/x/rerun", "--serve-web", "--bind", "127.0.0.1", "--web-viewer-port", "9090",
                   "--port", "40000", "r.rrd"]
    assert "--web-viewer" not in cmd  # that flag would try to open a desktop browser
    assert view.web_url(9090, 40000) == "http://127.0.0.1:9090/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A40000%2Fproxy"


# -- web viewer in headless Chromium ---------------------------------------------------
class DevTools:
    """Chromium driven over --remote-debugging-pipe (fd 3: commands in, fd 4: replies out)."""

    def __init__(self, chromium: str, profile: Path, log: Path):
        to_chrome, self._w = os.pipe()
        self._r, from_chrome = os.pipe()

        def wire_fds():  # runs in the child: put the pipe ends on fds 3 and 4
            a, b = os.dup(to_chrome), os.dup(from_chrome)
            os.dup2(a, 3)
            os.dup2(b, 4)

        cmd = [chromium, *CHROMIUM_FLAGS, f"--user-data-dir={profile}", f"--window-size={WINDOW[0]},{WINDOW[1]}",
               "--remote-debugging-pipe", "about:blank"]
        with log.open("wb") as err:
            self.proc = subprocess.Popen(cmd, preexec_fn=wire_fds, pass_fds=(3, 4), stdin=subprocess.DEVNULL,
                                         stdout=subprocess.DEVNULL, stderr=err, start_new_session=True)
        os.close(to_chrome)
        os.close(from_chrome)
        self._buf, self._id = b"", 0

    def send(self, method: str, params: dict | None = None, session: str | None = None,
             timeout: float = 10.0) -> dict:
        self._id += 1
        msg = {"id": self._id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self._w, json.dumps(msg).encode() + b"\0")
        end = time.monotonic() + max(timeout, 0.1)
        while True:
            while b"\0" in self._buf:
                raw, self._buf = self._buf.split(b"\0", 1)
                reply = json.loads(raw)
                if reply.get("id") == self._id:
                    if "error" in reply:
                        raise RuntimeError(f"{method}: {reply['error']}")
                    return reply["result"]
            left = end - time.monotonic()
            if left <= 0:
                raise TimeoutError(f"{method}: no reply within {timeout:.1f} s")
            ready, _, _ = select.select([self._r], [], [], left)
            if ready:
                chunk = os.read(self._r, 1 << 20)
                if not chunk:
                    raise EOFError(f"{method}: chromium closed the pipe (exit {self.proc.poll()})")
                self._buf += chunk

    def close(self):
        for fd in (self._w, self._r):
            try:
                os.close(fd)
            except OSError:
                pass
        kill_group(self.proc)


def kill_group(proc: subprocess.Popen, timeout: float = 5.0) -> None:
    """SIGTERM the process group of `proc` (a session leader), SIGKILL it if it lingers; reap."""
    for sig in (signal.SIGTERM, signal.SIGKILL):
        try:
            os.killpg(proc.pid, sig)
        except (ProcessLookupError, PermissionError):
            pass
        try:
            proc.wait(timeout)
            break
        except subprocess.TimeoutExpired:
            continue
    try:  # the group may outlive its leader: make sure nothing of it is left
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def screenshot_numbers(png: bytes) -> dict:
    """Grey-level spread of the shot, and the saturated pixels below the viewer's top bar and their hues.

    The welcome screen and the loading screen are grey but for the blue of the selected item; a drawn
    recording adds the plot colours (green, red, cyan, purple, yellow, ...), whatever the layout."""
    from PIL import Image

    image = Image.open(io.BytesIO(png)).convert("RGB")
    w, h = image.size
    grey = np.asarray(image.convert("L"), dtype=float)
    hsv = np.asarray(image.convert("HSV").crop((0, 45, w, h))).astype(int)
    saturated = (hsv[..., 1] > 100) & (hsv[..., 2] > 80)
    hues = np.bincount(hsv[..., 0][saturated] * 12 // 256, minlength=12)
    return {"size": (w, h), "std": round(float(grey.std()), 2), "saturated": int(saturated.sum()),
            "hues": int((hues >= 30).sum())}


def read_lines(stream, lines: queue.Queue) -> None:
    for line in stream:
        lines.put(line)
    lines.put(None)


@pytest.mark.skipif(CHROMIUM is None, reason="chromium (or chromium-browser) is not on PATH: "
                    "install Debian's chromium (apt-get install chromium) to run the web viewer test")
def test_web_viewer_renders_in_headless_chromium(tmp_path):
    psutil = pytest.importorskip("psutil")  # a dependency of rerun-sdk
    start = time.monotonic()

    def left() -> float:
        return TEST_BUDGET - (time.monotonic() - start)

    rrd = tmp_path / "x.rrd"
    subprocess.run([*hitecc_command(), "solve", str(NETWORK), "--quiet", "--rrd", str(rrd)], check=True,
                   timeout=30, cwd=tmp_path)
    assert rrd.is_file()

    web_port = free_port()
    server_log = tmp_path / "view.err"
    with server_log.open("w") as err:
        server = subprocess.Popen([*hitecc_command(), "view", str(rrd), "--web", "--port", str(web_port)],
                                  stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=err, text=True,
                                  start_new_session=True)
    browser = None
    try:
        lines: queue.Queue = queue.Queue()
        threading.Thread(target=read_lines, args=(server.stdout, lines), daemon=True).start()
        url, seen = None, []
        while url is None:
            line = lines.get(timeout=max(min(left(), 30.0), 0.1))  # queue.Empty fails the test: no hang
            assert line is not None, f"hitecc view exited ({server.poll()}): {seen} {server_log.read_text()}"
            seen.append(line)
            if line.startswith("http://"):
                url = line.strip()
        assert url.startswith(f"http://127.0.0.1:{web_port}/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A")
        grpc_port = int(url.rsplit("%3A", 1)[1].split("%2F")[0])

        # the servers listen on 127.0.0.1 only: nothing on 0.0.0.0 or [::]
        tree = [psutil.Process(server.pid), *psutil.Process(server.pid).children(recursive=True)]
        listeners = {(c.laddr.ip, c.laddr.port) for p in tree for c in p.net_connections("inet")
                     if c.status == psutil.CONN_LISTEN}
        assert listeners == {("127.0.0.1", web_port), ("127.0.0.1", grpc_port)}

        browser = DevTools(CHROMIUM, tmp_path / "profile", tmp_path / "chromium.err")
        target = browser.send("Target.createTarget", {"url": url}, timeout=min(left(), 20))["targetId"]
        session = browser.send("Target.attachToTarget", {"targetId": target, "flatten": True},
                               timeout=min(left(), 10))["sessionId"]
        shot, history = tmp_path / "viewer.png", []
        while True:  # until the recording is drawn; screenshots are slow (seconds) on a software rasterizer
            assert left() > 2, f"the recording was not drawn in time; screenshots: {history}"
            try:
                png = base64.b64decode(browser.send("Page.captureScreenshot", {"format": "png"}, session=session,
                                                    timeout=left() - 1)["data"])
            except TimeoutError:
                continue
            shot.write_bytes(png)
            numbers = screenshot_numbers(png)
            history.append({"t": round(time.monotonic() - start, 1), **numbers})
            if numbers["std"] > MIN_STD and numbers["hues"] >= MIN_HUES:
                break
            time.sleep(min(1.0, max(left() - 2, 0)))
        print("screenshots:", history)
        assert shot.is_file() and shot.stat().st_size > 10_000
        assert numbers["size"][0] == WINDOW[0]
    finally:
        if browser is not None:
            browser.close()
        descendants = []
        try:
            descendants = psutil.Process(server.pid).children(recursive=True)
        except psutil.NoSuchProcess:
            pass
        kill_group(server)  # SIGTERM to hitecc's process group: hitecc stops the server and exits
        for p in psutil.wait_procs(descendants, timeout=5)[1]:
            p.kill()
    assert server.returncode == 0, server_log.read_text()
    assert not listening(web_port) and not listening(grpc_port)
    assert not [p for p in descendants if p.is_running()]
    assert time.monotonic() - start < 60

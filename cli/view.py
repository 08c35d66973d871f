"""`hitecc view F.rrd [--web [--port N] [--grpc-port M]]`: open a recording in the Rerun viewer.

Without `--web` this runs the native viewer of the rerun-sdk installed with hitecc,
`rerun --bind 127.0.0.1 F.rrd`, and waits until its window is closed. It needs a display:
on Linux with neither DISPLAY nor WAYLAND_DISPLAY set it says so and suggests `--web`
(exit 2) instead of letting the viewer fail with a winit error.

With `--web` it serves the web viewer and the recording from this machine, prints the URL
to open, and blocks until Ctrl-C (or SIGTERM / SIGHUP), then stops the server. What it runs:

    rerun --serve-web --bind 127.0.0.1 --web-viewer-port N --port M F.rrd

- `--serve-web` hosts the web viewer over HTTP (port N, default 9090) and a gRPC server
  (port M) that streams the file to it. `--web-viewer` is deliberately not used: it would
  also try to open a desktop browser. hitecc never opens a browser; it prints the URL.
- `--bind 127.0.0.1` (the rerun CLI's default is 0.0.0.0) applies to both servers. Checked
  with `ss -ltnp` on rerun-sdk 0.41.0: the only listeners are 127.0.0.1:N and 127.0.0.1:M,
  nothing on 0.0.0.0 or [::]. So the CLI itself can be restricted to loopback, and the
  Python-side `rr.serve_web_viewer` / `rr.serve_grpc` (which take no bind address) are not
  needed. The native viewer gets `--bind 127.0.0.1` too, for its own gRPC server (9876).
- The printed URL names the gRPC server as 127.0.0.1 (rerun's own log line says
  `localhost`, which a browser may try as ::1 first, where nothing listens).
- `--grpc-port` defaults to a free port, so a native viewer already on 9876 does not
  collide; `--port 0` picks a free web port as well. A port already taken is exit 2.
- RUST_LOG defaults to `warn` for the server, so its INFO lines (and its localhost URL) do
  not bury the URL printed here; set RUST_LOG to see them.

Which rerun runs: the CLI binary of the `rerun_cli` package importable by this Python
(honouring RERUN_CLI_PATH, as rerun's launcher does), else `rerun` next to sys.executable,
else `rerun` on PATH. The `rerun` script in the venv's bin/ is a Python launcher that runs
the binary as its child, and killing the launcher leaves the binary running; starting the
binary itself means one process to stop. The server stays in hitecc's process group (so
Ctrl-C in a terminal, or killing hitecc's group, reaches it directly), hitecc terminates it
(then kills it after 5 s) on Ctrl-C / SIGTERM / SIGHUP, and on Linux the server also gets
SIGTERM if hitecc itself dies (PR_SET_PDEATHSIG).
"""

from __future__ import annotations

import contextlib
import importlib.util
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path
from urllib.parse import quote

from hitecc.cli.exit_codes import EXIT_INPUT, EXIT_INTERNAL, EXIT_OK

ORDER = 70
HOST = "127.0.0.1"
DEFAULT_WEB_PORT = 9090
READY_TIMEOUT = 30.0  # seconds for the server to accept connections
STOP_TIMEOUT = 5.0  # seconds between SIGTERM and SIGKILL
RRD_MAGIC = b"RRF"  # .rrd files start with RRF0/RRF1/RRF2 (0.41 writes RRF2)


def add_parser(sub) -> None:
    view = sub.add_parser("view", help="open a .rrd recording in the Rerun viewer (native, or --web on 127.0.0.1)")
    view.add_argument("recording", help="a .rrd file, e.g. from `hitecc solve NET --rrd F.rrd`")
    view.add_argument("--web", action="store_true",
                      help="serve the web viewer on 127.0.0.1 and print its URL (no browser is opened); "
                           "blocks until Ctrl-C")
    view.add_argument("--port", type=int, default=DEFAULT_WEB_PORT, metavar="N",
                      help=f"HTTP port of the web viewer (default {DEFAULT_WEB_PORT}; 0 picks a free port)")
    view.add_argument("--grpc-port", type=int, default=0, metavar="M",
                      help="gRPC port the web viewer streams the recording from (default: a free port)")
    view.set_defaults(handler=run)


def run(args) -> int:
    from hitecc.errors import InputError

    try:
        path = check_recording(args.recording)
        exe = rerun_executable()
        if args.web:
            web_port, grpc_port = choose_ports(args.port, args.grpc_port)
    except InputError as exc:
        print(exc.format(), file=sys.stderr)
        return EXIT_INPUT
    if args.web:
        return serve_web(exe, path, web_port, grpc_port)
    return open_native(exe, path)


# -- checks ----------------------------------------------------------------------
def check_recording(name: str) -> Path:
    """The recording as a Path, or an InputError: missing, a folder, not .rrd, not a Rerun file."""
    from hitecc.errors import InputError, Location

    path = Path(name)
    where = Location(file=name)
    if path.is_dir():
        inside = sorted(p.name for p in path.glob("*.rrd"))
        raise InputError("is a folder, not a recording", where, allowed="a .rrd file",
                         suggestions=[str(path / n) for n in inside[:3]])
    if not path.exists():
        folder = path.parent
        if not folder.is_dir():
            raise InputError(f"no such recording (folder {str(folder)!r} does not exist)", where)
        raise InputError("no such recording", where, suggestions=_close_names(path))
    if path.suffix.lower() != ".rrd":
        raise InputError(f"not a Rerun recording: the name ends in {path.suffix or 'no suffix'!r}, not '.rrd'",
                         where, allowed="a .rrd file, e.g. from `hitecc solve NET --rrd F.rrd`",
                         suggestions=_close_names(path, rrd_only=True))
    try:
        with path.open("rb") as handle:
            head = handle.read(len(RRD_MAGIC))
    except OSError as exc:
        raise InputError(f"cannot read the recording: {exc.strerror or exc}", where) from None
    if not head:
        raise InputError("the recording is empty", where)
    if head != RRD_MAGIC:
        raise InputError("not a Rerun recording (the file does not start with the .rrd header)", where)
    return path


def _close_names(path: Path, rrd_only: bool = False) -> list[str]:
    """Files in path's folder whose names are close to path's: .rrd files first, then (unless rrd_only) any."""
    from hitecc.errors import did_you_mean

    folder = path.parent
    try:
        files = [p.name for p in folder.iterdir() if p.is_file()]
    except OSError:
        return []
    rrd = {Path(n).stem: n for n in files if n.lower().endswith(".rrd")}  # compare stems: '.rrd' is no likeness
    hits = [rrd[s] for s in did_you_mean(path.stem, rrd)]
    if not hits and not rrd_only:
        hits = did_you_mean(path.name, [n for n in files if n not in rrd.values()])
    return [str(folder / n) if str(folder) != "." else n for n in hits]


def _port_free(port: int) -> bool:
    """True when nothing listens on HOST:port (SO_REUSEADDR so TIME_WAIT does not count)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            probe.bind((HOST, port))
        except OSError:
            return False
    return True


def free_port(avoid: set[int] | frozenset = frozenset()) -> int:
    """A port on HOST that is free now (the kernel's choice), not in `avoid`."""
    for _ in range(20):
        with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
            probe.bind((HOST, 0))
            port = probe.getsockname()[1]
        if port not in avoid:
            return port
    raise OSError("no free port found")


def choose_ports(web: int, grpc: int) -> tuple[int, int]:
    """(web, grpc) ports: 0 means a free one; a port out of range, repeated or taken is an InputError."""
    from hitecc.errors import InputError, Location

    for flag, port in (("--port", web), ("--grpc-port", grpc)):
        if not 0 <= port <= 65535:
            raise InputError(f"{flag} {port} is not a port", Location(file=flag), allowed="0 to 65535 (0: a free port)")
    if web and web == grpc:
        raise InputError(f"--port and --grpc-port are both {web}", Location(file="--grpc-port"),
                         allowed="two different ports")
    for flag, port in (("--port", web), ("--grpc-port", grpc)):
        if port and not _port_free(port):
            raise InputError(f"port {port} on {HOST} is already in use", Location(file=flag),
                             allowed=f"a free port, or {flag} 0 to pick one")
    web = web or free_port({grpc})
    grpc = grpc or free_port({web})
    return web, grpc


def rerun_executable() -> str:
    """The rerun CLI to run (see the module docstring), or an InputError when there is none."""
    from hitecc.errors import InputError

    suffix = ".exe" if os.name == "nt" else ""
    override = os.environ.get("RERUN_CLI_PATH")
    if override:
        return override
    spec = importlib.util.find_spec("rerun_cli")
    for folder in (spec.submodule_search_locations or []) if spec else []:
        candidates = [Path(folder) / "Rerun.app" / "Contents" / "MacOS" / "Rerun"] if sys.platform == "darwin" else []
        for binary in [*candidates, Path(folder) / f"rerun{suffix}"]:
            if binary.is_file() and os.access(binary, os.X_OK):
                return str(binary)
    beside = Path(sys.executable).parent / f"rerun{suffix}"
    if beside.is_file():
        return str(beside)
    found = shutil.which("rerun")
    if found:
        return found
    raise InputError("the rerun viewer is not installed (no rerun_cli package, no `rerun` beside "
                     f"{sys.executable} or on PATH)", allowed="pip install 'rerun-sdk==0.41.*'")


# -- native viewer -----------------------------------------------------------------
def native_command(exe: str, path: Path) -> list[str]:
    return [exe, "--bind", HOST, str(path)]


def _has_display() -> bool:
    if not sys.platform.startswith("linux"):
        return True
    return any(os.environ.get(v) for v in ("DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"))


def open_native(exe: str, path: Path) -> int:
    if not _has_display():
        print(f"{path}: error: the native viewer needs a display and neither DISPLAY nor WAYLAND_DISPLAY is set\n"
              f"  use the web viewer instead: hitecc view {path} --web", file=sys.stderr)
        return EXIT_INPUT
    proc = subprocess.Popen(native_command(exe, path))
    try:
        code = proc.wait()
    except KeyboardInterrupt:
        stop(proc)
        return EXIT_OK
    if code != 0:
        print(f"{path}: error: the Rerun viewer exited with code {code}", file=sys.stderr)
        return EXIT_INTERNAL
    return EXIT_OK


# -- web viewer --------------------------------------------------------------------
def web_command(exe: str, path: Path, web_port: int, grpc_port: int) -> list[str]:
    return [exe, "--serve-web", "--bind", HOST, "--web-viewer-port", str(web_port), "--port", str(grpc_port),
            str(path)]


def web_url(web_port: int, grpc_port: int) -> str:
    """The page to open: the web viewer, told to stream from the gRPC proxy (both on HOST)."""
    proxy = f"rerun+http://{HOST}:{grpc_port}/proxy"
    return f"http://{HOST}:{web_port}/?url={quote(proxy, safe='')}"


class _Stop(Exception):
    """SIGTERM or SIGHUP arrived."""


def _raise_stop(signum, frame):
    raise _Stop(signum)


def _die_with_parent():  # pragma: no cover - runs in the child between fork and exec
    """Linux: SIGTERM this child when the process that started it dies (even by SIGKILL)."""
    try:
        import ctypes

        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except Exception:
        pass


def _listening(port: int) -> bool:
    with contextlib.suppress(OSError), socket.create_connection((HOST, port), timeout=0.5):
        return True
    return False


def stop(proc: subprocess.Popen, timeout: float = STOP_TIMEOUT) -> None:
    """SIGTERM, then SIGKILL after `timeout` s; always reaps the process."""
    if proc.poll() is not None:
        return
    with contextlib.suppress(ProcessLookupError):
        proc.terminate()
    try:
        proc.wait(timeout)
    except subprocess.TimeoutExpired:
        with contextlib.suppress(ProcessLookupError):
            proc.kill()
        proc.wait(timeout)


def serve_web(exe: str, path: Path, web_port: int, grpc_port: int) -> int:
    env = dict(os.environ)
    env.setdefault("RUST_LOG", "warn")
    handlers = {}
    for name in ("SIGTERM", "SIGHUP"):
        if hasattr(signal, name):
            sig = getattr(signal, name)
            handlers[sig] = signal.signal(sig, _raise_stop)
    proc = None
    try:
        proc = subprocess.Popen(web_command(exe, path, web_port, grpc_port), env=env, stdin=subprocess.DEVNULL,
                                preexec_fn=_die_with_parent if sys.platform.startswith("linux") else None)
        deadline = time.monotonic() + READY_TIMEOUT
        while not (_listening(web_port) and _listening(grpc_port)):
            if proc.poll() is not None:
                print(f"{path}: error: the Rerun server exited with code {proc.returncode} before serving "
                      f"(ports {web_port} and {grpc_port} on {HOST})", file=sys.stderr)
                return EXIT_INTERNAL
            if time.monotonic() > deadline:
                print(f"{path}: error: the Rerun server did not listen on {HOST}:{web_port} and "
                      f"{HOST}:{grpc_port} within {READY_TIMEOUT:g} s", file=sys.stderr)
                return EXIT_INTERNAL
            time.sleep(0.1)
        print(f"Serving {path} in the Rerun web viewer, on {HOST} only (no browser is opened).\n"
              f"Open this URL in a browser on this machine:\n{web_url(web_port, grpc_port)}\n"
              "Press Ctrl-C to stop.", flush=True)
        code = proc.wait()
        if code != 0:
            print(f"{path}: error: the Rerun server exited with code {code}", file=sys.stderr)
            return EXIT_INTERNAL
        return EXIT_OK
    except (KeyboardInterrupt, _Stop):
        print("stopping the Rerun server", file=sys.stderr, flush=True)
        return EXIT_OK
    finally:
        if proc is not None:
            stop(proc)
        for sig, old in handlers.items():
            signal.signal(sig, old)

"""Recording from a separate process, so that the solver's core never waits for Rerun.

Everything a recording costs besides copying each output row once happens in a recorder process:
the entity layout, blueprint and graph of a 1e4-variable network (about 80 ms of Python), Rerun's
import (0.4 s) and its encoding of the values (about 10 ns per value). On a machine with a second
core they overlap the solve; the solver only writes rows into a shared block and says which block
is full.

Protocol (one long-lived process per solver process, over a socket pair; recordings one at a time):

    solver -> recorder   ("open", request)          the outline of the network, the variables, ...
                         ("rows", slot, n, times)   rows 0..n of shared block `slot` are ready
                         ("event", t, level, text)
                         ("close",)
    recorder -> solver   ("free", slot)             block `slot` is copied out: reuse it
                         ("done", error or None)    the file is complete

The shared blocks (a ring of SLOTS) live in a memory-mapped file (in /dev/shm where there is one):
the solver runs up to SLOTS blocks ahead of the recorder process, which covers the recorder's own
start of a recording (its entity layout and blueprint, 50-100 ms for 1e4 variables). If the solver
process dies the recorder process reads end-of-file and closes the recording: what was sent is
written. `HITECC_RECORDER=thread` records in the solver's own process instead (hitecc.record.
recorder's sender thread), as does a failure to start the process.
"""

from __future__ import annotations

import atexit
import mmap
import os
import queue
import signal
import socket
import subprocess
import sys
import tempfile
import threading
from multiprocessing.connection import Connection
from pathlib import Path

import numpy as np

from hitecc.record.outline import OutlinedNetwork, network_topology, outline, run_properties

ENV = "HITECC_RECORDER"  # "process" (the default) or "thread"
MODES = ("process", "thread")
BLOCK_VALUES = 250_000  # values per shared block (2 MB): sends of many rows, a small ring
MAX_BLOCK_ROWS = 2000
SLOTS = 16  # blocks in the ring: 32 MB at most (Docker's default /dev/shm is 64 MB; a full one: in-process)


class RecorderError(RuntimeError):
    """The recorder process failed, or could not write the recording."""


def enabled() -> bool:
    """Whether recordings go through the recorder process (HITECC_RECORDER, default "process")."""
    mode = os.environ.get(ENV, "process").strip().lower() or "process"
    if mode not in MODES:
        raise ValueError(f"{ENV}={mode!r}: expected one of {', '.join(MODES)}")
    return mode == "process"


# -- the recorder process, seen from the solver ----------------------------------------------------
class _Server:
    """The recorder process: `python -m hitecc.record.remote FD`, talking over a socket pair. Not
    multiprocessing's spawn, which re-runs the caller's main script in the child (a script without a
    ``__main__`` guard would run twice), nor fork, which rerun's threads do not survive."""

    def __init__(self) -> None:
        if os.name != "posix":
            raise OSError("the recorder process needs POSIX file-descriptor passing")
        ours, theirs = socket.socketpair()
        with ours, theirs:
            # the same hitecc as this process: where it was imported from, then its sys.path, and -P so
            # that `-m` does not put the working directory first (a source checkout's hitecc/ lacks
            # hitecc.library, which installs from library/)
            home = str(Path(__file__).resolve().parents[2])
            env = {**os.environ, "PYTHONPATH": os.pathsep.join([home] + [p for p in sys.path if p and p != home])}
            self.process = subprocess.Popen([sys.executable, "-P", "-m", "hitecc.record.remote", str(theirs.fileno())],
                                            pass_fds=(theirs.fileno(),), stdin=subprocess.DEVNULL, env=env)
            self.conn = Connection(ours.detach())
        self.in_use = threading.Lock()  # one recording at a time: another one meanwhile records in-process

        self._map: mmap.mmap | None = None
        self.buffer_path: str | None = None
        atexit.register(self._remove_buffer)

    def alive(self) -> bool:
        return self.process.poll() is None

    def blocks(self, shape: tuple[int, int, int]) -> np.ndarray:
        """The shared blocks, (SLOTS, rows, variables) float64. One file for all the recordings, grown when
        one needs more: pages once written stay mapped, so later recordings take no page faults."""
        size = 8 * int(np.prod(shape))
        if self._map is None or len(self._map) < size:
            self._remove_buffer()
            fd, self.buffer_path = tempfile.mkstemp(prefix="hitecc-record-", suffix=".f64", dir=_buffer_dir())
            try:
                # reserve the pages now: writing to a tmpfs file that cannot grow is a SIGBUS, not an error
                if hasattr(os, "posix_fallocate"):
                    os.posix_fallocate(fd, 0, size)
                else:
                    os.ftruncate(fd, size)
                self._map = mmap.mmap(fd, size)
            finally:
                os.close(fd)
        return np.frombuffer(self._map, dtype=np.float64, count=int(np.prod(shape))).reshape(shape)

    def _remove_buffer(self) -> None:
        if self._map is not None:
            try:
                self._map.close()
            except BufferError:  # a recorder still holds a view: the file goes at exit
                pass
            self._map = None
        if self.buffer_path is not None:
            Path(self.buffer_path).unlink(missing_ok=True)
            self.buffer_path = None


_server: _Server | None = None


def server() -> _Server:
    """The recorder process, started on first use (and again if it has died)."""
    global _server
    if _server is None or not _server.alive():
        _server = _Server()
    return _server


def prestart() -> None:
    """Start the recorder process now, so that its imports overlap the caller's (the CLI)."""
    if enabled():
        try:
            server()
        except OSError:
            pass  # open_recording falls back to recording in this process


def _buffer_dir() -> str | None:
    shm = Path("/dev/shm")
    return str(shm) if shm.is_dir() and os.access(shm, os.W_OK) else None


class RemoteRecorder:
    """A Recorder whose work happens in the recorder process: `append`, `event`, `close`."""

    def __init__(self, path: str | Path, request: dict, n_variables: int) -> None:
        self.path = Path(path)
        self.block_rows = max(1, min(MAX_BLOCK_ROWS, BLOCK_VALUES // max(n_variables, 1)))
        self._n = n_variables
        shape = (SLOTS, self.block_rows, max(n_variables, 1))
        self._server = server()
        if not self._server.in_use.acquire(blocking=False):  # another thread's recording is open
            raise RecorderError("the recorder process is busy")
        try:
            self._blocks = self._server.blocks(shape)
            self._times = np.empty(self.block_rows)
            self._slot, self._rows = 0, 0
            self._busy = [False] * SLOTS
            self._closed = False
            self._error: str | None = None
            self._send(("open", {**request, "buffer": self._server.buffer_path, "shape": shape}))
        except BaseException:
            self._server.in_use.release()
            raise

    def _send(self, message) -> None:
        try:
            self._server.conn.send(message)
        except (OSError, EOFError) as exc:
            raise RecorderError(f"the recorder process stopped ({exc}); {self.path} is incomplete") from None

    def _receive(self) -> tuple:
        try:
            message = self._server.conn.recv()
        except (OSError, EOFError) as exc:
            raise RecorderError(f"the recorder process stopped ({exc or 'end of file'}); "
                                f"{self.path} is incomplete") from None
        if message[0] == "free":
            self._busy[message[1]] = False
        return message

    def append(self, t: float, values: np.ndarray) -> None:
        """Buffer one output row; ``values`` is aligned with the recording's variables."""
        if self._closed:
            raise RuntimeError("Recorder is closed")
        if len(values) != self._n:
            raise ValueError(f"expected {self._n} values, got {len(values)}")
        self._blocks[self._slot, self._rows, : self._n] = values
        self._times[self._rows] = t
        self._rows += 1
        if self._rows == self.block_rows:
            self._ship()
            while self._busy[self._slot]:  # the recorder is a whole ring behind: wait for it
                self._receive()

    def _ship(self) -> None:
        self._send(("rows", self._slot, self._rows, self._times[: self._rows].copy()))
        self._busy[self._slot] = True
        self._slot, self._rows = (self._slot + 1) % SLOTS, 0

    def event(self, t: float, text: str, level: str = "INFO") -> None:
        if self._closed:
            raise RuntimeError("Recorder is closed")
        self._send(("event", float(t), str(level), str(text)))

    def close(self) -> None:
        """Send what is buffered, wait until the file is complete; safe to call twice."""
        if self._closed:
            return
        self._closed = True
        try:
            if self._rows:
                self._ship()
            self._send(("close",))
            while True:
                message = self._receive()
                if message[0] == "done":
                    self._error = message[1]
                    break
        finally:
            self._blocks = None
            self._server.in_use.release()
        if self._error:
            raise RecorderError(f"recording {self.path} failed in the recorder process: {self._error}")

    def __enter__(self) -> RemoteRecorder:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        self.close()


def open_recording(path, network, variables: list[str], units: dict[str, str], *, t_end: float | None = None,
                   recording_name: str | None = None):
    """A recorder for one run: in the recorder process (RemoteRecorder) unless HITECC_RECORDER=thread
    or the process cannot start; else in this process (hitecc.record.blueprint.start_recording).
    Either has `append(t, values)`, `event(t, text, level)` and `close()`."""
    path = Path(path).absolute()  # the recorder process keeps the working directory it started in
    if enabled():
        path.parent.mkdir(parents=True, exist_ok=True)  # the usual failure, raised here and now
        request = {"path": str(path), "outline": outline(network), "variables": list(variables),
                   "units": [units.get(v, "") for v in variables], "t_end": t_end,
                   "recording_name": recording_name, "properties": run_properties(network, t_end)}
        try:
            return RemoteRecorder(path, request, len(variables))
        except (OSError, RecorderError):
            pass  # no process (or one that stopped at once, or one busy with another thread's recording)
            # or no shared file here: record in this process
    from hitecc.record.blueprint import start_recording

    return start_recording(path, network, variables, units, *network_topology(network), t_end=t_end,
                           recording_name=recording_name)


# -- the recorder process --------------------------------------------------------------------------
class _Session:
    """One recording in the recorder process; the first error is kept and reported at close."""

    def __init__(self, request: dict) -> None:
        self.error: str | None = None
        self.recorder = None
        self._map = None
        try:
            from hitecc.record.blueprint import start_recording

            shape = request["shape"]
            with open(request["buffer"], "rb") as f:
                self._map = mmap.mmap(f.fileno(), 8 * int(np.prod(shape)), access=mmap.ACCESS_READ)
            self.blocks = np.frombuffer(self._map, dtype=np.float64).reshape(shape)
            self.n = len(request["variables"])
            net = OutlinedNetwork.from_outline(request["outline"])
            variables = request["variables"]
            self.recorder = start_recording(
                request["path"], net, variables, dict(zip(variables, request["units"], strict=True)),
                *network_topology(net), t_end=request["t_end"], recording_name=request["recording_name"],
                properties=request["properties"])
        except Exception as exc:  # reported to the solver at close
            self._fail(exc)

    def _fail(self, exc: BaseException) -> None:
        if self.error is None:
            self.error = f"{type(exc).__name__}: {exc}"

    def rows(self, slot: int, rows: int, times: np.ndarray) -> None:
        if self.recorder is None or self.error:
            return
        try:
            self.recorder.append_rows(times, self.blocks[slot, :rows, : self.n])
        except Exception as exc:
            self._fail(exc)

    def event(self, t: float, level: str, text: str) -> None:
        if self.recorder is not None and not self.error:
            try:
                self.recorder.event(t, text, level)
            except Exception as exc:
                self._fail(exc)

    def close(self) -> str | None:
        try:
            if self.recorder is not None:
                self.recorder.close()
        except Exception as exc:
            self._fail(exc)
        finally:
            self.blocks = None
            if self._map is not None:
                self._map.close()
        return self.error


def serve(conn) -> None:
    """The recorder process's loop (see the module docstring)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the solver's to handle: it closes the file
    # A reader thread takes the solver's messages from the start: its first request (the outline of a
    # large network, more than a socket buffer holds) must not wait for this process's imports.
    inbox: queue.SimpleQueue = queue.SimpleQueue()

    def read() -> None:
        while True:
            try:
                inbox.put(conn.recv())
            except (EOFError, OSError):
                inbox.put(None)
                return

    threading.Thread(target=read, name="hitecc-recorder-reader", daemon=True).start()
    from hitecc.model.registry import load_library
    from hitecc.record import blueprint  # noqa: F401  (rerun's import, before the first request)

    def reply(message) -> None:
        try:
            conn.send(message)
        except OSError:  # the solver is gone: the messages it sent are still to be recorded
            pass

    load_library()  # the registry: the port domains of elements without connections
    session: _Session | None = None
    buffer_path = None
    while True:
        message = inbox.get()
        if message is None:  # the solver is gone: keep what it sent, remove its buffer file
            if session is not None:
                session.close()
            if buffer_path is not None:
                Path(buffer_path).unlink(missing_ok=True)
            return
        kind = message[0]
        if kind == "open":
            if session is not None:
                session.close()
            session = _Session(message[1])
            buffer_path = message[1]["buffer"]
        elif kind == "rows":
            session.rows(message[1], message[2], message[3])
            reply(("free", message[1]))
        elif kind == "event":
            session.event(message[1], message[2], message[3])
        elif kind == "close":
            reply(("done", session.close() if session is not None else None))
            session = None


if __name__ == "__main__":
    serve(Connection(int(sys.argv[1])))

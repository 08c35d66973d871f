"""Columnar recording of a transient run to a Rerun ``.rrd`` file.

Values are buffered in a numpy block and sent with ``send_columns`` every
``flush_every`` rows: row-by-row ``log`` calls are 30-400x slower in rerun 0.41.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr

TIMELINE = "sim_time"
EVENTS_ENTITY = "/events"
NETWORK_ENTITY = "/network"
_NODE_COLOUR = (0, 120, 255)
_ELEMENT_COLOUR = (0, 170, 150)  # not orange: orange marks a saturated mode (hitecc.record.blueprint)


def entity_path(variable: str) -> str:
    """Entity path of a dotted variable path: ``nodes.tank.p`` -> ``/nodes/tank/p`` (parts escaped)."""
    return "/" + "/".join(rr.escape_entity_path_part(part) for part in variable.split("."))


def to_nanos(times: np.ndarray) -> np.ndarray:
    """Seconds -> ``timedelta64[ns]``, rounded (rerun's own float conversion truncates)."""
    return np.rint(np.asarray(times, dtype=np.float64) * 1e9).astype(np.int64).astype("timedelta64[ns]")


class Recorder:
    """Buffered recorder of variable time series and text events to an ``.rrd`` file.

    Use as a context manager so that a failing run still writes what it recorded.
    """

    def __init__(
        self,
        path: str | Path,
        variables: list[str],
        units: dict[str, str],
        *,
        app_id: str = "hitecc",
        recording_name: str | None = None,
        flush_every: int = 2000,
        properties: dict | None = None,
        blueprint=None,
    ) -> None:
        self.path = Path(path)
        self.variables = list(variables)
        self.flush_every = max(1, int(flush_every))
        self._entities = [entity_path(v) for v in self.variables]
        n = len(self.variables)
        cap = min(self.flush_every, 256)
        self._times = np.empty(cap)
        self._values = np.empty((cap, n))
        self._rows = 0
        self._events: list[tuple[float, str, str]] = []
        self._closed = False
        self._t_first: float | None = None
        self._t_last: float | None = None
        self._constants: list[tuple[str, float]] = []
        self._colouring = None  # set by log_graph: graph colours from the mode columns
        self._mode_cols = np.zeros(0, dtype=int)
        self._last_modes: np.ndarray | None = None

        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._rec = rr.RecordingStream(app_id)
        # The blueprint goes in once, as the file's default (no send_blueprint: one blueprint store).
        self._rec.save(str(self.path), default_blueprint=blueprint)
        if recording_name:
            self._rec.send_recording_name(recording_name)
        if properties:  # flat values -> /__properties/run; a dict value -> its own property
            flat = {k: v for k, v in properties.items() if not isinstance(v, dict)}
            if flat:
                self._rec.send_property("run", rr.AnyValues(**flat))
            for key, group in properties.items():
                if isinstance(group, dict) and group:
                    self._rec.send_property(key, rr.AnyValues(**group))
        for var, ent in zip(self.variables, self._entities, strict=True):
            unit = units.get(var, "")
            # The full path: views group several components, and readers parse "<path> [<unit>]".
            self._rec.log(ent, rr.SeriesLines(names=f"{var} [{unit}]" if unit else var), static=True)

    # -- data ---------------------------------------------------------------
    def append(self, t: float, values: np.ndarray) -> None:
        """Buffer one output row; ``values`` is aligned with ``variables``."""
        if self._closed:
            raise RuntimeError("Recorder is closed")
        if len(values) != self._values.shape[1]:
            raise ValueError(f"expected {self._values.shape[1]} values, got {len(values)}")
        if self._rows == len(self._times):
            self._grow()
        self._times[self._rows] = t
        self._values[self._rows] = values
        self._rows += 1
        if self._rows >= self.flush_every:
            self.flush()

    def event(self, t: float, text: str, level: str = "INFO") -> None:
        """Buffer a text event (mode switch, located event, warning, failure)."""
        if self._closed:
            raise RuntimeError("Recorder is closed")
        self._events.append((float(t), str(level), str(text)))

    def add_constant(self, variable: str, value: float, unit: str = "", *, label: str | None = None,
                     colour=None) -> None:
        """A constant series (e.g. a monitor limit), sent at close over the recorded time span."""
        name = label or variable
        name = f"{name} [{unit}]" if unit else name
        self._rec.log(entity_path(variable), rr.SeriesLines(names=name, colors=colour), static=True)
        self._constants.append((variable, float(value)))

    def _grow(self) -> None:
        cap = 2 * len(self._times)
        times, values = np.empty(cap), np.empty((cap, self._values.shape[1]))
        times[: self._rows] = self._times[: self._rows]
        values[: self._rows] = self._values[: self._rows]
        self._times, self._values = times, values

    def flush(self) -> None:
        """Send buffered rows (one ``send_columns`` per variable) and events, then clear the buffers."""
        rows = self._rows
        if rows:
            index = [rr.TimeColumn(TIMELINE, duration=to_nanos(self._times[:rows]))]
            # A fresh transposed copy: arrow may alias numpy memory, and the buffer is reused.
            block = np.ascontiguousarray(self._values[:rows].T)
            for j, ent in enumerate(self._entities):
                self._rec.send_columns(ent, indexes=index, columns=rr.Scalars.columns(scalars=block[j]))
            if self._colouring is not None:
                self._send_colours(self._times[:rows], block[self._mode_cols].T)
            if self._t_first is None:
                self._t_first = float(self._times[0])
            self._t_last = float(self._times[rows - 1])
            self._rows = 0
        if self._events:
            t, level, text = zip(*self._events, strict=True)
            self._rec.send_columns(
                EVENTS_ENTITY,
                indexes=[rr.TimeColumn(TIMELINE, duration=to_nanos(np.array(t)))],
                columns=rr.TextLog.columns(text=list(text), level=list(level)),
            )
            self._events = []

    def _send_colours(self, times: np.ndarray, modes: np.ndarray) -> None:
        """Graph colours at the first row and at each row where a mode index changed."""
        same = (modes[1:] == modes[:-1]) | (np.isnan(modes[1:]) & np.isnan(modes[:-1]))
        change = np.concatenate([[True], ~same.all(axis=1)])
        if self._last_modes is not None:
            prev, first = self._last_modes, modes[0]
            change[0] = not np.all((prev == first) | (np.isnan(prev) & np.isnan(first)))
        self._last_modes = modes[-1].copy()
        rows = np.flatnonzero(change)
        if not len(rows):
            return
        colours = self._colouring.colours(modes[rows])  # (k, n_vertices, 3)
        n = colours.shape[1]
        self._rec.send_columns(
            NETWORK_ENTITY,
            indexes=[rr.TimeColumn(TIMELINE, duration=to_nanos(times[rows]))],
            columns=rr.GraphNodes.columns(colors=colours.reshape(-1, 3)).partition([n] * len(rows)),
        )

    # -- topology -----------------------------------------------------------
    def log_graph(self, nodes: list[tuple[str, str, str]], edges: list[tuple[str, str]], colouring=None) -> None:
        """Log the static network topology; ``nodes`` are (id, label, kind) with kind "node"/"element".

        With a `colouring` (hitecc.record.blueprint.ModeColouring over the same vertex ids, reading
        recorded mode variables) the vertex colours are temporal, sent at each mode change, and NOT
        static (static colours would shadow them); otherwise they are static by kind.
        """
        if not nodes:
            return
        ids, labels, kinds = zip(*nodes, strict=True)
        if colouring is not None:
            if list(colouring.vertex_ids) != list(ids):
                raise ValueError("colouring vertex ids differ from the graph's")
            missing = [v for v in colouring.variables if v not in self.variables]
            if missing:
                raise ValueError(f"colouring reads unrecorded variables {missing}")
            self._colouring = colouring
            self._mode_cols = np.array([self.variables.index(v) for v in colouring.variables], dtype=int)
            static = rr.GraphNodes(node_ids=list(ids), labels=list(labels), show_labels=True)
        else:
            colours = [_ELEMENT_COLOUR if k == "element" else _NODE_COLOUR for k in kinds]
            static = rr.GraphNodes(node_ids=list(ids), labels=list(labels), colors=colours, show_labels=True)
        self._rec.log(NETWORK_ENTITY, static, static=True)
        if edges:
            self._rec.log(NETWORK_ENTITY, rr.GraphEdges(list(edges), graph_type="undirected"), static=True)

    # -- lifetime -----------------------------------------------------------
    def close(self) -> None:
        """Flush everything to the file and disconnect; safe to call twice."""
        if self._closed:
            return
        self._closed = True
        try:
            self.flush()
            self._send_constants()
        finally:
            self._rec.flush()
            self._rec.disconnect()

    def _send_constants(self) -> None:
        if not self._constants:
            return
        t0 = 0.0 if self._t_first is None else self._t_first
        t1 = t0 if self._t_last is None else self._t_last
        times = np.array([t0, t1]) if t1 > t0 else np.array([t0])
        index = [rr.TimeColumn(TIMELINE, duration=to_nanos(times))]
        for var, value in self._constants:
            self._rec.send_columns(entity_path(var), indexes=index,
                                   columns=rr.Scalars.columns(scalars=np.full(len(times), value)))

    def __enter__(self) -> Recorder:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        self.close()

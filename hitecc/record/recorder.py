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
_ELEMENT_COLOUR = (255, 140, 0)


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

        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._rec = rr.RecordingStream(app_id)
        self._rec.save(str(self.path))
        if recording_name:
            self._rec.send_recording_name(recording_name)
        if properties:
            self._rec.send_property("run", rr.AnyValues(**properties))
        for var, ent in zip(self.variables, self._entities, strict=True):
            label = var.rsplit(".", 1)[-1]
            unit = units.get(var, "")
            name = f"{label} [{unit}]" if unit else label
            self._rec.log(ent, rr.SeriesLines(names=name), static=True)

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
            self._rows = 0
        if self._events:
            t, level, text = zip(*self._events, strict=True)
            self._rec.send_columns(
                EVENTS_ENTITY,
                indexes=[rr.TimeColumn(TIMELINE, duration=to_nanos(np.array(t)))],
                columns=rr.TextLog.columns(text=list(text), level=list(level)),
            )
            self._events = []

    # -- topology -----------------------------------------------------------
    def log_graph(self, nodes: list[tuple[str, str, str]], edges: list[tuple[str, str]]) -> None:
        """Log the static network topology; ``nodes`` are (id, label, kind) with kind "node"/"element"."""
        if not nodes:
            return
        ids, labels, kinds = zip(*nodes, strict=True)
        colours = [_ELEMENT_COLOUR if k == "element" else _NODE_COLOUR for k in kinds]
        self._rec.log(
            NETWORK_ENTITY,
            rr.GraphNodes(node_ids=list(ids), labels=list(labels), colors=colours, show_labels=True),
            static=True,
        )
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
        finally:
            self._rec.flush()
            self._rec.disconnect()

    def __enter__(self) -> Recorder:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        self.close()

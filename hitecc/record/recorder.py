"""Columnar recording of a transient run to a Rerun ``.rrd`` file.

Variables are grouped into entities: each entity holds a batch of series, one per variable, and a
static list of their variable paths (readers map series back to variables with it). Rerun pays
about 0.2 ms per entity and chunk whatever the row count, so one entity per variable made
recording 1e4 variables cost ten transients. The grouping (`hitecc.record.blueprint.entity_layout`)
is the caller's; without one every variable has its own entity (``entity_path``).

Values are buffered in a numpy block and sent with ``send_columns``: row-by-row ``log`` calls are
30-400x slower in rerun 0.41. Wide recordings are sent in blocks during the run, from a sender
thread, so that the copies and Rerun's encoding overlap the solver instead of all coming at close.
"""

from __future__ import annotations

from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pyarrow as pa
import rerun as rr

TIMELINE = "sim_time"
EVENTS_ENTITY = "/events"
NETWORK_ENTITY = "/network"
VARIABLES_FIELD = "hitecc_variables"  # static on each data entity: its series' variable paths, in order
_NODE_COLOUR = (0, 120, 255)
_ELEMENT_COLOUR = (0, 170, 150)  # not orange: orange marks a saturated mode (hitecc.record.blueprint)
# A block of rows is sent once it holds this many values and this many per entity: large enough
# that the fixed cost of a send per entity stays small beside the encoding it hands to Rerun.
_BLOCK_VALUES = 1_000_000
_BLOCK_VALUES_PER_ENTITY = 100_000
_SCALARS = rr.Scalars.descriptor_scalars()


def entity_path(variable: str) -> str:
    """Entity path of a dotted variable path: ``nodes.tank.p`` -> ``/nodes/tank/p`` (parts escaped)."""
    return "/" + "/".join(rr.escape_entity_path_part(part) for part in variable.split("."))


def to_nanos(times: np.ndarray) -> np.ndarray:
    """Seconds -> ``timedelta64[ns]``, rounded (rerun's own float conversion truncates)."""
    return np.rint(np.asarray(times, dtype=np.float64) * 1e9).astype(np.int64).astype("timedelta64[ns]")


def series_label(variable: str, unit: str) -> str:
    """Legend name of a series, ``"nodes.tank.p [Pa]"``: the full path (views mix components), and
    the unit, which readers parse back."""
    return f"{variable} [{unit}]" if unit else variable


def scalar_rows(block: np.ndarray) -> rr.ComponentColumn:
    """A (rows, k) float64 C-contiguous block as a Scalars column: one batch of k values per row.
    The arrow values alias `block`, so the caller must not reuse its memory."""
    rows, k = block.shape
    values = rr.components.ScalarBatch(pa.array(block.reshape(-1)))
    return rr.ComponentColumn(_SCALARS, values, offsets=np.arange(0, rows * k + 1, k, dtype=np.int32))


def group_variables(variables: list[str], entities: dict[str, str] | None) -> dict[str, list[int]]:
    """Entity path -> indices into `variables` of the series it holds, in order of first mention.
    A variable missing from `entities` gets its own ``entity_path``; equal paths share an entity."""
    groups: dict[str, list[int]] = {}
    entities = entities or {}
    for j, var in enumerate(variables):
        groups.setdefault(entities.get(var) or entity_path(var), []).append(j)
    return groups


class Recorder:
    """Buffered recorder of variable time series and text events to an ``.rrd`` file.

    `entities` maps a variable path to the entity that holds its series (several variables may
    share one). Rows are sent in blocks of `block_rows`: `flush_every`, or fewer when that many
    rows would hold more than about 1e6 values (and 1e5 per entity), so that wide recordings
    stream during the run. Use as a context manager so that a failing run still writes what it
    recorded.
    """

    background = True  # send full blocks from a sender thread (False: in the calling thread)

    def __init__(
        self,
        path: str | Path,
        variables: list[str],
        units: dict[str, str],
        *,
        entities: dict[str, str] | None = None,
        app_id: str = "hitecc",
        recording_name: str | None = None,
        flush_every: int = 2000,
        properties: dict | None = None,
        blueprint=None,
    ) -> None:
        self.path = Path(path)
        self.variables = list(variables)
        groups = group_variables(self.variables, entities)
        # Buffer columns are grouped by entity, so each entity's block is a slice of columns.
        self._order = np.array([j for members in groups.values() for j in members], dtype=int)
        self._column = np.empty(len(self.variables), dtype=int)  # variable index -> buffer column
        self._column[self._order] = np.arange(len(self._order))
        self._in_order = bool(np.all(self._order == np.arange(len(self._order))))
        self._groups: list[tuple[str, int, int]] = []
        self._spans: list[tuple[int | None, int | None]] = []  # an entity's variables as one range, if they are
        start = 0
        for ent, members in groups.items():
            self._groups.append((ent, start, start + len(members)))
            start += len(members)
            first, last = members[0], members[-1]
            adjacent = members == list(range(first, last + 1))
            self._spans.append((first, last + 1) if adjacent else (None, None))
        n = len(self.variables)
        self.flush_every = max(1, int(flush_every))
        budget = max(_BLOCK_VALUES, _BLOCK_VALUES_PER_ENTITY * len(self._groups))
        self.block_rows = min(self.flush_every, max(1, -(-budget // max(n, 1))))  # rows per send
        cap = min(self.block_rows, 256)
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
        self._sender: ThreadPoolExecutor | None = None  # sends full blocks while the run goes on
        self._pending: Future | None = None
        self._spare: np.ndarray | None = None  # the buffer the sender works on, reused after it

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
        for ent, members in groups.items():
            names = [self.variables[j] for j in members]
            self._log_series(ent, names, [series_label(v, units.get(v, "")) for v in names])

    @property
    def entities(self) -> dict[str, list[str]]:
        """Entity path -> the variables whose series it holds, in series order."""
        return {ent: [self.variables[j] for j in self._order[a:b]] for ent, a, b in self._groups}

    def _log_series(self, entity: str, variables: list[str], labels: list[str], colours=None) -> None:
        self._rec.log(entity, rr.SeriesLines(names=labels, colors=colours),
                      rr.AnyValues(**{VARIABLES_FIELD: variables}), static=True)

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
        if self._in_order:
            self._values[self._rows] = values
        else:
            np.take(np.asarray(values, dtype=np.float64), self._order, out=self._values[self._rows])
        self._rows += 1
        if self._rows >= self.block_rows:
            self._send_rows(background=True)

    def event(self, t: float, text: str, level: str = "INFO") -> None:
        """Buffer a text event (mode switch, located event, warning, failure)."""
        if self._closed:
            raise RuntimeError("Recorder is closed")
        self._events.append((float(t), str(level), str(text)))

    def add_constant(self, variable: str, value: float, unit: str = "", *, label: str | None = None,
                     colour=None) -> None:
        """A constant series (e.g. a monitor limit) on its own entity ``entity_path(variable)``,
        sent at close over the recorded time span."""
        ent = entity_path(variable)
        if any(ent == g for g, _, _ in self._groups) or variable in self.variables:
            raise ValueError(f"constant {variable!r} would share entity {ent} with recorded variables")
        self._log_series(ent, [variable], [series_label(label or variable, unit)], colour)
        self._constants.append((variable, float(value)))

    def _grow(self) -> None:
        cap = 2 * len(self._times)
        times, values = np.empty(cap), np.empty((cap, self._values.shape[1]))
        times[: self._rows] = self._times[: self._rows]
        values[: self._rows] = self._values[: self._rows]
        self._times, self._values = times, values

    def flush(self) -> None:
        """Send buffered rows and events, then clear the buffers; returns once all rows are sent."""
        self._send_rows(background=False)
        if self._events:
            t, level, text = zip(*self._events, strict=True)
            self._rec.send_columns(
                EVENTS_ENTITY,
                indexes=[rr.TimeColumn(TIMELINE, duration=to_nanos(np.array(t)))],
                columns=rr.TextLog.columns(text=list(text), level=list(level)),
            )
            self._events = []

    def _send_rows(self, *, background: bool) -> None:
        """Send the buffered rows: on the sender thread (the run goes on filling the spare buffer)
        or here, after the sender has finished."""
        self._wait_for_sender()
        rows = self._rows
        if not rows:
            return
        times = self._times[:rows].copy()
        self._note_rows(times, self._values[:rows][:, self._mode_cols] if self._colouring is not None else None)
        values, self._rows = self._values, 0
        if not (background and self.background):
            self._send_block(times, values)
            return
        if self._sender is None:
            self._sender = ThreadPoolExecutor(max_workers=1, thread_name_prefix="hitecc-recorder")
        self._pending = self._sender.submit(self._send_block, times, values)
        spare = self._spare
        self._values = spare if spare is not None and spare.shape == values.shape else np.empty_like(values)
        self._spare = values  # free again once the sender is done with it

    def append_rows(self, times: np.ndarray, values: np.ndarray) -> None:
        """Send a block of output rows at once, after any rows `append` buffered; ``values`` is
        (rows, variables), aligned with ``variables``, and is copied (the caller may reuse it)."""
        if self._closed:
            raise RuntimeError("Recorder is closed")
        values = np.asarray(values, dtype=np.float64)
        if values.ndim != 2 or values.shape[1] != self._values.shape[1] or len(values) != len(times):
            raise ValueError(f"expected ({len(times)}, {self._values.shape[1]}) values, got {values.shape}")
        if not len(times):
            return
        self._send_rows(background=False)
        times = np.array(times, dtype=np.float64)
        self._note_rows(times, values[:, self._order[self._mode_cols]] if self._colouring is not None else None)
        # one copy per entity, straight from `values`: a slice where the entity's variables are
        # adjacent (the usual case), else np.take (C-ordered; fancy indexing on columns is not)
        self._send_entities(times, (values[:, start:stop].copy() if start is not None
                                    else np.take(values, self._order[a:b], axis=1)
                                    for (_, a, b), (start, stop) in zip(self._groups, self._spans, strict=True)))

    def _note_rows(self, times: np.ndarray, modes: np.ndarray | None) -> None:
        """Before rows are sent: the graph colours of their mode changes (`modes`: the rows' values
        of the colouring's mode variables) and the recorded time span."""
        if self._colouring is not None:
            self._send_colours(times, modes)
        if self._t_first is None:
            self._t_first = float(times[0])
        self._t_last = float(times[-1])

    def _send_block(self, times: np.ndarray, values: np.ndarray) -> None:
        """One ``send_columns`` per entity for ``values[:len(times)]`` (the numpy copies release
        the GIL, so on the sender thread they overlap the solver)."""
        rows = len(times)
        # A fresh copy per send: arrow aliases numpy memory, Rerun encodes it later on its own
        # thread, and the buffer is reused.
        self._send_entities(times, (values[:rows, a:b].copy() for _, a, b in self._groups))

    def _send_entities(self, times: np.ndarray, blocks) -> None:
        """One ``send_columns`` per entity: `blocks` yields each entity's (rows, series) block, in
        the order of ``_groups``, C-contiguous and not to be reused by the caller."""
        index = [rr.TimeColumn(TIMELINE, duration=to_nanos(times))]
        for (ent, _, _), block in zip(self._groups, blocks, strict=True):
            self._rec.send_columns(ent, indexes=index, columns=[scalar_rows(block)])

    def _wait_for_sender(self) -> None:
        """Wait for the block on the sender thread (re-raising its error); its buffer is then free."""
        pending, self._pending = self._pending, None
        if pending is not None:
            pending.result()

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
        # Arrow arrays built here, not rerun's per-item converters: 1e4 vertices took 0.1-0.2 s.
        text = {"node_ids": pa.array(ids, pa.utf8()), "labels": pa.array(labels, pa.utf8())}
        if colouring is not None:
            if list(colouring.vertex_ids) != list(ids):
                raise ValueError("colouring vertex ids differ from the graph's")
            missing = [v for v in colouring.variables if v not in self.variables]
            if missing:
                raise ValueError(f"colouring reads unrecorded variables {missing}")
            self._colouring = colouring
            self._mode_cols = self._column[[self.variables.index(v) for v in colouring.variables]]
            static = rr.GraphNodes(**text, show_labels=True)
        else:
            element = np.array([k == "element" for k in kinds])
            colours = np.where(element[:, None], _ELEMENT_COLOUR, _NODE_COLOUR).astype(np.uint8)
            static = rr.GraphNodes(**text, colors=colours, show_labels=True)
        self._rec.log(NETWORK_ENTITY, static, static=True)
        if edges:
            first, second = zip(*edges, strict=True)
            pairs = pa.StructArray.from_arrays([pa.array(first, pa.utf8()), pa.array(second, pa.utf8())],
                                               fields=list(rr.components.GraphEdgeBatch._ARROW_DATATYPE))
            self._rec.log(NETWORK_ENTITY, rr.GraphEdges(pairs, graph_type="undirected"), static=True)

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
            if self._sender is not None:
                self._sender.shutdown(wait=True)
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
                                   columns=[scalar_rows(np.full((len(times), 1), value))])

    def __enter__(self) -> Recorder:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        self.close()

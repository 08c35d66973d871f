"""Read a recorded ``.rrd`` file back into numpy arrays (for tests and tools)."""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
from rerun.chunk import RrdReader

from hitecc.record.recorder import EVENTS_ENTITY, TIMELINE

_SCALARS = "Scalars:scalars"
_ESCAPES = {"t": "\t", "n": "\n", "r": "\r", "0": "\0"}


def split_entity_path(path: str) -> list[str]:
    r"""Unescaped parts of an entity path: ``/nodes/a\ b/p`` -> ``["nodes", "a b", "p"]``."""
    parts, cur, i = [], [], 0
    while i < len(path):
        ch = path[i]
        if ch == "\\" and i + 1 < len(path):
            nxt = path[i + 1]
            if nxt == "u" and path.startswith("{", i + 2):
                end = path.index("}", i + 3)
                cur.append(chr(int(path[i + 3 : end], 16)))
                i = end + 1
                continue
            cur.append(_ESCAPES.get(nxt, nxt))
            i += 2
            continue
        if ch == "/":
            parts.append("".join(cur))
            cur = []
        else:
            cur.append(ch)
        i += 1
    parts.append("".join(cur))
    return [p for p in parts if p] if path.startswith("/") else parts


def variable_path(entity: str) -> str:
    """Dotted variable path of an entity path (inverse of ``recorder.entity_path``)."""
    return ".".join(split_entity_path(entity))


def _seconds(column: pa.Array) -> np.ndarray:
    return column.cast(pa.int64()).to_numpy(zero_copy_only=False).astype(np.float64) / 1e9


def _temporal_batches(path: str | Path):
    for chunk in RrdReader(str(path)).stream():
        if chunk.is_static or chunk.entity_path.startswith("/__"):
            continue
        rb = chunk.to_record_batch()
        if TIMELINE in rb.schema.names:
            yield chunk.entity_path, rb


def read_rrd(path: str | Path) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Map variable path -> (times [s], values), sorted by time, gathered over all chunks."""
    times, values = defaultdict(list), defaultdict(list)
    for entity, rb in _temporal_batches(path):
        if _SCALARS not in rb.schema.names:
            continue
        col = rb.column(_SCALARS)
        # One scalar per row is what the recorder writes; anything else would misalign times.
        if len(pc.list_flatten(col)) != rb.num_rows:
            raise ValueError(f"{entity}: expected one scalar per row")
        times[entity].append(_seconds(rb.column(TIMELINE)))
        values[entity].append(pc.list_flatten(col).to_numpy(zero_copy_only=False).astype(np.float64))
    out = {}
    for entity in times:
        t, v = np.concatenate(times[entity]), np.concatenate(values[entity])
        order = np.argsort(t, kind="stable")
        out[variable_path(entity)] = (t[order], v[order])
    return out


def read_events(path: str | Path) -> list[tuple[float, str, str]]:
    """Recorded text events as (time [s], level, text), sorted by time."""
    events = []
    for entity, rb in _temporal_batches(path):
        if entity != EVENTS_ENTITY:
            continue
        t = _seconds(rb.column(TIMELINE))
        text = rb.column("TextLog:text").to_pylist()
        names = rb.schema.names
        level = rb.column("TextLog:level").to_pylist() if "TextLog:level" in names else [None] * len(t)
        for ti, lv, tx in zip(t, level, text, strict=True):
            events.append((float(ti), (lv or [""])[0], (tx or [""])[0]))
    events.sort(key=lambda e: e[0])
    return events

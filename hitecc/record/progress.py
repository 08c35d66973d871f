"""A tiny stderr progress bar for transient runs (no dependencies)."""

from __future__ import annotations

import sys
import time
from typing import TextIO

_MIN_INTERVAL_S = 0.1  # ~10 redraws/s: more only costs terminal time in the hot loop
_BAR_WIDTH = 30


class Progress:
    """Carriage-return progress bar showing percent, simulated time and wall time.

    Disabled unless ``stream`` is a TTY, or ``force`` is true.
    """

    def __init__(
        self,
        t0: float,
        t_end: float,
        enabled: bool = True,
        *,
        force: bool = False,
        stream: TextIO | None = None,
    ) -> None:
        self.t0, self.t_end = float(t0), float(t_end)
        self.stream = stream if stream is not None else sys.stderr
        is_tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.enabled = bool(enabled) and (is_tty or force)
        self._start = time.monotonic()
        self._last_draw = -float("inf")
        self._t = self.t0
        self._last_len = 0

    def _fraction(self, t: float) -> float:
        span = self.t_end - self.t0
        return 1.0 if span <= 0 else min(max((t - self.t0) / span, 0.0), 1.0)

    def _draw(self) -> None:
        frac = self._fraction(self._t)
        filled = int(round(frac * _BAR_WIDTH))
        wall = time.monotonic() - self._start
        line = (
            f"[{'#' * filled}{'.' * (_BAR_WIDTH - filled)}] {100 * frac:5.1f}%  "
            f"t={self._t:.6g}/{self.t_end:.6g} s  wall {wall:.1f} s"
        )
        # Pad over the previous, possibly longer, line instead of relying on ANSI erase codes.
        self.stream.write("\r" + line.ljust(self._last_len))
        self._last_len = len(line)
        self.stream.flush()

    def update(self, t: float) -> None:
        """Record progress to sim time ``t``; redraws at most ~10 times per second."""
        if not self.enabled:
            return
        self._t = float(t)
        now = time.monotonic()
        if now - self._last_draw >= _MIN_INTERVAL_S:
            self._last_draw = now
            self._draw()

    def close(self) -> None:
        """Draw the final state and end the line; safe to call twice."""
        if not self.enabled:
            return
        self._draw()
        self.stream.write("\n")
        self.stream.flush()
        self.enabled = False

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        self.close()

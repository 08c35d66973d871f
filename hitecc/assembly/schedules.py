"""Time functions from the `inputs:` section, evaluated in SI.

Each schedule reports its breakpoints (kinks and jumps) so the integrator
lands on them exactly instead of stepping across a discontinuity.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import PchipInterpolator

from hitecc.model.network import ScheduleSpec


class Schedule:
    """A callable time function built from a ScheduleSpec."""

    def __init__(self, spec: ScheduleSpec):
        self.spec = spec
        self.times = np.asarray(spec.times, dtype=float)
        self.values = np.asarray(spec.values, dtype=float)
        self._pchip = None
        if spec.kind == "table" and spec.interpolation == "pchip" and len(self.times) >= 2:
            self._pchip = PchipInterpolator(self.times, self.values, extrapolate=False)

    def __call__(self, t: float) -> float:
        kind = self.spec.kind
        if kind == "constant":
            return float(self.values[0])
        if kind == "step":
            # times = [t_step], values = [before, after]
            return float(self.values[1] if t >= self.times[0] else self.values[0])
        if kind == "ramp":
            # times = [start, end], values = [from, to]; constant outside
            t0, t1 = self.times
            if t <= t0:
                return float(self.values[0])
            if t >= t1:
                return float(self.values[1])
            return float(self.values[0] + (self.values[1] - self.values[0]) * (t - t0) / (t1 - t0))
        # table
        if t <= self.times[0]:
            return float(self.values[0])
        if t >= self.times[-1]:
            return float(self.values[-1])
        if self.spec.interpolation == "previous":
            k = int(np.searchsorted(self.times, t, side="right")) - 1
            return float(self.values[k])
        if self._pchip is not None:
            return float(self._pchip(t))
        return float(np.interp(t, self.times, self.values))

    def breakpoints(self) -> list[float]:
        if self.spec.kind in ("step", "ramp"):
            return [float(x) for x in self.times]
        if self.spec.kind == "table":
            if self.spec.interpolation == "pchip":
                return [float(self.times[0]), float(self.times[-1])]
            return [float(x) for x in self.times]
        return []

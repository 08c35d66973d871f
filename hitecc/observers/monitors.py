"""Limit monitors: observers between steps, never part of the Newton system.

Each monitor watches one variable against `max`, `min` or both and records
every exceedance interval (first time, duration, worst value). Samples are
the accepted steps and the output times, so an exceedance shorter than a
step is seen at the step ends only (documented limitation).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from hitecc.model.network import MonitorSpec


@dataclass
class Exceedance:
    first_time: float
    last_time: float
    worst: float

    def as_dict(self) -> dict:
        return {"first_time": self.first_time, "duration": self.last_time - self.first_time, "worst": self.worst}


@dataclass
class Monitor:
    spec: MonitorSpec
    exceedances: list[Exceedance] = field(default_factory=list)
    _open: Exceedance | None = None
    last_value: float = float("nan")

    def violation(self, value: float) -> float:
        """How far beyond the limit (positive when exceeded)."""
        over = []
        if self.spec.max is not None:
            over.append(value - self.spec.max)
        if self.spec.min is not None:
            over.append(self.spec.min - value)
        return max(over)

    def sample(self, t: float, value: float) -> None:
        self.last_value = value
        if self.violation(value) > 0:
            if self._open is None:
                self._open = Exceedance(t, t, value)
                self.exceedances.append(self._open)
            else:
                self._open.last_time = t
                if self.violation(value) > self.violation(self._open.worst):
                    self._open.worst = value
        else:
            if self._open is not None:
                self._open.last_time = t
            self._open = None

    @property
    def exceeded(self) -> bool:
        return bool(self.exceedances)

    def as_dict(self) -> dict:
        return {"name": self.spec.name, "variable": self.spec.variable, "max": self.spec.max,
                "min": self.spec.min, "exceeded": self.exceeded,
                "exceedances": [e.as_dict() for e in self.exceedances]}

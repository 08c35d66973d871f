"""An unscaled performance map: its axes, tables (SI) and their C1 evaluation.

Compressor (and fan) maps give corrected flow Wc [kg/s], pressure ratio PR and isentropic
efficiency eff as functions of relative corrected speed Nc and the R-line (an auxiliary coordinate,
1 at surge and increasing towards choke in the NPSS/pyCycle maps). Turbine maps give the flow
parameter Wp [kg/s] and eff as functions of relative corrected speed Np and the expansion ratio PR
used as the map parameter. Speeds are stored as fractions of the map's reference speed (a file in
percent is divided by 100 on loading).

Evaluation (`PerformanceMap.evaluate`) is the bicubic Hermite surface of `hermite.py`, extrapolated
linearly outside the table; every result says how far each point is off the map so that converged
points and accepted steps can be reported (which map, which coordinate, how far).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .hermite import HermiteGrid

TABLES = {"compressor": ("Wc", "PR", "eff"), "turbine": ("Wp", "eff")}
LINE_AXIS = {"compressor": "rline", "turbine": "pr"}


@dataclass(frozen=True)
class MapValues:
    """A map evaluated at points. values[name], d_speed[name] = d name/d speed and d_line[name] =
    d name/d line, with arrays of the points' shape; outside_speed / outside_line are the signed
    distances beyond the table (0 on the map, > 0 above the last value, < 0 below the first)."""

    map_name: str
    line_axis: str
    values: dict[str, np.ndarray]
    d_speed: dict[str, np.ndarray]
    d_line: dict[str, np.ndarray]
    outside_speed: np.ndarray
    outside_line: np.ndarray

    def __getitem__(self, name: str) -> np.ndarray:
        return self.values[name]

    @property
    def off_map(self) -> np.ndarray:
        """True where a point lies outside the table in either coordinate."""
        return (self.outside_speed != 0.0) | (self.outside_line != 0.0)

    def describe_off_map(self) -> list[str]:
        """One sentence per off-map point, for the run report (only for converged or accepted points)."""
        notes = []
        flat_s = np.atleast_1d(self.outside_speed).ravel()
        flat_l = np.atleast_1d(self.outside_line).ravel()
        for k, (ds, dl) in enumerate(zip(flat_s, flat_l, strict=True)):
            parts = []
            if ds:
                parts.append(f"corrected speed {abs(ds):.4g} {'above' if ds > 0 else 'below'} the table")
            if dl:
                parts.append(f"{self.line_axis} {abs(dl):.4g} {'above' if dl > 0 else 'below'} the table")
            if parts:
                where = f" (point {k})" if flat_s.size > 1 else ""
                notes.append(f"map {self.map_name}{where}: " + ", ".join(parts) + " (extrapolated linearly)")
        return notes


@dataclass(frozen=True)
class PerformanceMap:
    """Map data in SI: `tables[name]` has one row per speed line (shape len(speed) x len(line))."""

    kind: str  # "compressor" or "turbine"
    name: str
    file: str
    speed: np.ndarray  # relative corrected speed, strictly increasing
    line: np.ndarray  # R-line (compressor) or pressure-ratio parameter (turbine), strictly increasing
    tables: dict[str, np.ndarray]
    design_speed: float  # the map point the scaling is anchored at by default
    design_line: float
    surge_rline: float | None = None  # compressor: the R-line of the surge (stall) line
    meta: dict = field(default_factory=dict)  # source, licence, notes from the file header

    @property
    def line_axis(self) -> str:
        return LINE_AXIS[self.kind]

    @property
    def flow_name(self) -> str:
        return "Wc" if self.kind == "compressor" else "Wp"

    @cached_property
    def _grid(self) -> HermiteGrid:
        return HermiteGrid(self.speed, self.line, np.stack([self.tables[n] for n in TABLES[self.kind]]))

    def evaluate(self, speed, line) -> MapValues:
        """Tables and their partial derivatives at (relative corrected speed, line); arrays broadcast."""
        g = self._grid(speed, line)
        names = TABLES[self.kind]
        return MapValues(self.name, self.line_axis,
                         values=dict(zip(names, g.f, strict=True)),
                         d_speed=dict(zip(names, g.f_x, strict=True)),
                         d_line=dict(zip(names, g.f_y, strict=True)),
                         outside_speed=g.outside_x, outside_line=g.outside_y)

    def values(self, speed: np.ndarray, line: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(tables (one row per name of TABLES[kind]), outside_speed, outside_line) at 1-d float arrays
        of one shape: `evaluate` without the derivatives (HermiteGrid.values)."""
        return self._grid.values(speed, line)

    def point(self, speed: float, line: float) -> dict[str, float]:
        """The tables' values at one map point (the numbers of `evaluate`), cached: a design-point solve
        rescales the map at its design map point whenever it moves a design value."""
        found = self._points.get((speed, line))
        if found is None:
            if len(self._points) > 64:  # the map point itself may be a design unknown
                self._points.clear()
            at = self.evaluate(speed, line)
            found = self._points[(speed, line)] = {name: float(at[name]) for name in TABLES[self.kind]}
        return found

    @cached_property
    def _points(self) -> dict[tuple[float, float], dict[str, float]]:
        return {}

    def contains(self, speed: float, line: float) -> bool:
        return bool(self.speed[0] <= speed <= self.speed[-1] and self.line[0] <= line <= self.line[-1])

"""Map scaling to a design point, the scaled map, and the compressor surge line and margin.

Scaling (as pyCycle's MapScalars / ScaledMapValues, and NPSS): a design-mode solve fixes the
design corrected speed Nc_d, flow Wc_d, pressure ratio PR_d and efficiency eff_d, and the map point
(Nc_m, line_m) that represents it (the file's `design` entry unless the element chooses another).
With the unscaled map values Wc_m, PR_m, eff_m there,

    s_Nc = Nc_d / Nc_m,   s_Wc = Wc_d / Wc_m,   s_PR = (PR_d - 1) / (PR_m - 1),   s_eff = eff_d / eff_m,

and off-design the scaled map is, for a physical relative corrected speed Nc,

    Wc = s_Wc Wc_map(Nc / s_Nc, line),  PR = 1 + s_PR (PR_map(...) - 1),  eff = s_eff eff_map(...).

A turbine's map parameter is itself an expansion ratio PR_map; its scaled value is
PR = 1 + s_PR (PR_map - 1) and its flow parameter Wp scales with s_Wc.

Surge margin (compressor), at constant corrected speed, pyCycle's SMN (here as a fraction):

    SM = (PR_s / PR_op) (Wc_op / Wc_s) - 1,

with (Wc_s, PR_s) the scaled map at the operating speed on the surge R-line (`surge_rline` of the
file: pyCycle's RlineStall; without it the lowest R-line). SM > 0 is stable; SM = 0 on the line.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hitecc.errors import InputError, Location

from .performance import TABLES, MapValues, PerformanceMap


@dataclass(frozen=True)
class MapScalars:
    """Multipliers from the unscaled map to the engine: speed, flow, (PR - 1) and efficiency."""

    s_Nc: float = 1.0
    s_Wc: float = 1.0
    s_PR: float = 1.0
    s_eff: float = 1.0


def design_scalars(pmap: PerformanceMap, Nc: float, Wc: float, eff: float, PR: float | None = None,
                   speed_map: float | None = None, line_map: float | None = None,
                   element: str | None = None) -> MapScalars:
    """Scalars that make the scaled map pass exactly through the design point at the map point
    (speed_map, line_map), default the file's design point. For a turbine PR defaults to the scaled
    map's own parameter (PR = line_map, so s_PR = 1) when not given; for a compressor it is required.

    A map point outside the table or a degenerate map value (PR_map = 1, zero flow or efficiency)
    is an InputError naming the map file and the element.
    """
    speed_map = pmap.design_speed if speed_map is None else float(speed_map)
    line_map = pmap.design_line if line_map is None else float(line_map)
    who = f"element '{element}'" if element else "design point"

    def fail(message):
        return InputError(f"{who}: {message}", Location(pmap.file))

    if not pmap.contains(speed_map, line_map):
        raise fail(f"the design map point (speed {speed_map:g}, {pmap.line_axis} {line_map:g}) is outside map "
                   f"{pmap.name} (speed {pmap.speed[0]:g} to {pmap.speed[-1]:g}, {pmap.line_axis} "
                   f"{pmap.line[0]:g} to {pmap.line[-1]:g})")
    at = pmap.point(speed_map, line_map)
    flow_m = at[pmap.flow_name]
    eff_m = at["eff"]
    pr_m = at["PR"] if pmap.kind == "compressor" else line_map
    if PR is None:
        if pmap.kind == "compressor":
            raise fail("a compressor design needs its pressure ratio PR")
        PR = pr_m
    if abs(pr_m - 1.0) < 1e-9 or flow_m <= 0.0 or eff_m <= 0.0:
        raise fail(f"map {pmap.name} cannot be scaled at speed {speed_map:g}, {pmap.line_axis} {line_map:g} "
                   f"(PR {pr_m:g}, flow {flow_m:g}, eff {eff_m:g}): choose another design map point")
    if Nc <= 0.0 or Wc <= 0.0 or not 0.0 < eff <= 1.0 or PR <= 1.0:
        raise fail(f"design values out of range: Nc {Nc:g}, flow {Wc:g} kg/s, eff {eff:g}, PR {PR:g}")
    return MapScalars(s_Nc=Nc / speed_map, s_Wc=Wc / flow_m, s_PR=(PR - 1.0) / (pr_m - 1.0), s_eff=eff / eff_m)


class ScaledMap:
    """A map with its design scalars: evaluate in engine terms (physical relative corrected speed)."""

    def __init__(self, pmap: PerformanceMap, scalars: MapScalars | None = None):
        self.map = pmap
        self.scalars = s = scalars or MapScalars()
        self._factors = {pmap.flow_name: s.s_Wc, "PR": s.s_PR, "eff": s.s_eff}
        # `_scaled`'s factor and offset as columns, rows in TABLES order: `values` scales all tables at once
        names = TABLES[pmap.kind]
        self._factor = np.array([[self._factors[n]] for n in names])
        self._offset = np.array([[self._offset_of(n, self._factors[n])] for n in names])

    def evaluate(self, Nc, line) -> MapValues:
        """Scaled flow (Wc or Wp), PR and eff, and their derivatives with respect to the physical
        speed Nc and the (unscaled) map line coordinate. For a turbine, PR is the scaled expansion
        ratio of the line coordinate: PR = 1 + s_PR (line - 1), dPR/dline = s_PR."""
        s = self.scalars
        raw = self.map.evaluate(np.asarray(Nc, dtype=float) / s.s_Nc, line)
        flow = self.map.flow_name
        values, d_speed, d_line = {}, {}, {}
        for name, factor in self._factors.items():
            if name in raw.values:
                values[name] = self._scaled(name, factor, raw.values[name])
                d_speed[name] = factor * raw.d_speed[name] / s.s_Nc
                d_line[name] = factor * raw.d_line[name]
        if self.map.kind == "turbine":
            line = np.broadcast_to(np.asarray(line, dtype=float), values[flow].shape)
            values["PR"] = self._turbine_PR(line)
            d_speed["PR"] = np.zeros_like(line)
            d_line["PR"] = np.full_like(line, s.s_PR)
        return MapValues(raw.map_name, raw.line_axis, values, d_speed, d_line, raw.outside_speed * s.s_Nc,
                         raw.outside_line)

    def values(self, Nc: np.ndarray, line: np.ndarray) -> tuple[np.ndarray, ...]:
        """(flow, PR, eff, outside_speed, outside_line) of `evaluate`, the same numbers without the
        derivatives, for 1-d float arrays Nc and line of one shape (a kernel's map read)."""
        s = self.scalars
        tables, outside_speed, outside_line = self.map.values(Nc / s.s_Nc, line)
        scaled = self._factor * tables + self._offset  # every table at once, as `_scaled` does each
        if self.map.kind == "turbine":  # tables (Wp, eff); PR is the scaled line coordinate
            flow, eff = scaled
            PR = self._turbine_PR(line)
        else:  # (Wc, PR, eff)
            flow, PR, eff = scaled
        return flow, PR, eff, outside_speed * s.s_Nc, outside_line

    @staticmethod
    def _offset_of(name: str, factor: float) -> float:
        return 1.0 - factor if name == "PR" else 0.0

    @classmethod
    def _scaled(cls, name: str, factor: float, table: np.ndarray) -> np.ndarray:
        """A map table in engine terms: factor x table, and for PR its excess over 1 scaled (+ 1 - factor)."""
        return factor * table + cls._offset_of(name, factor)

    def _turbine_PR(self, line: np.ndarray) -> np.ndarray:
        """A turbine's PR: its line coordinate (the map's expansion ratio) with the excess over 1 scaled."""
        return 1.0 + self.scalars.s_PR * (line - 1.0)

    def surge_line(self, Nc=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(Nc, Wc, PR) on the surge R-line, scaled; by default at the map's speed lines."""
        if self.map.kind != "compressor":
            raise TypeError(f"map {self.map.name} is a {self.map.kind} map: no surge line")
        Nc = self.map.speed * self.scalars.s_Nc if Nc is None else np.asarray(Nc, dtype=float)
        at = self.evaluate(Nc, self.map.surge_rline)
        return Nc, at["Wc"], at["PR"]

    def surge_margin(self, Nc, Wc, PR) -> np.ndarray:
        """SM = (PR_s/PR) (Wc/Wc_s) - 1 at the operating point's corrected speed (see module doc)."""
        _, wc_s, pr_s = self.surge_line(Nc)
        return pr_s / np.asarray(PR, dtype=float) * np.asarray(Wc, dtype=float) / wc_s - 1.0

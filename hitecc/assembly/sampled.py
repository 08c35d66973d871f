"""Sampled (discrete-rate) control blocks: observers between steps.

A block marked `sampled: {rate: R}` takes part in the trim like a continuous
block. In the transient its unknowns are held between sample instants (its
residuals become `y - y_held = 0` for algebraic unknowns and `dy/dt = 0` for
its states), so the Newton system sees a zero-order hold. At each sample
instant t_k = k / R (a breakpoint the integrator lands on) the block advances
by one backward-Euler step of its own equations with its inputs frozen at
their current values: a discrete controller with sample time T = 1/R.
Saturation events of a sampled block are settled within the sample.
"""

from __future__ import annotations

import numpy as np

from hitecc.assembly.view import EvalContext, View
from hitecc.errors import SolverError


def group_unknowns(group) -> tuple[np.ndarray, np.ndarray]:
    """(unknown indices, residual rows) of a group, one row per unknown in declaration order."""
    idx = np.concatenate([group.unknown_idx[u] for u in group.cls.unknowns])
    rows = np.concatenate([group.eq_rows[e] for e in group.cls.equations])
    if len(idx) != len(rows):
        raise SolverError(f"{group.cls.type_name}: a sampled block needs as many equations as unknowns")
    return idx, rows


def is_due(t: float, rate: float) -> bool:
    k = round(t * rate)
    return k >= 1 and abs(t - k / rate) <= 1e-9 * max(1.0, abs(t))


def sample_times(rate: float, t0: float, t_end: float) -> list[float]:
    k0 = int(np.floor(t0 * rate)) + 1
    k1 = int(np.floor(t_end * rate + 1e-9))
    return [k / rate for k in range(k0, k1 + 1)]


def _group_residual(system, group, t, y, yd, rows, want_events=False):
    ctx = EvalContext(system.layout, t, y, yd, want_events=want_events, want_outputs=False)
    group.component.evaluate(View(ctx, group))
    return ctx.r[rows], ctx.events


def sample_update(system, group, t: float, y: np.ndarray, period: float, passes: int = 4) -> np.ndarray:
    """One backward-Euler step of a sampled group's equations; returns the updated y."""
    idx, rows = group_unknowns(group)
    diff = system.differential[idx]
    z_prev = y[idx].copy()
    scale = system.scale[idx]
    y = y.copy()
    yd = np.zeros_like(y)

    def residual(z):
        y[idx] = z
        yd[idx] = np.where(diff, (z - z_prev) / period, 0.0)
        return _group_residual(system, group, t, y, yd, rows)[0]

    z = z_prev.copy()
    for _ in range(passes):
        for _ in range(30):
            r = residual(z)
            if np.max(np.abs(r / system.residual_scale[rows]), initial=0.0) < 1e-12:
                break
            jac = np.empty((len(z), len(z)))
            for j in range(len(z)):
                dz = 1e-7 * max(abs(z[j]), scale[j])
                zp = z.copy()
                zp[j] += dz
                jac[:, j] = (residual(zp) - r) / dz
            z = z - np.linalg.solve(jac, r)
        residual(z)
        events = _group_residual(system, group, t, y, yd, rows, want_events=True)[1]
        fired = False
        for name, ids in group.event_ids.items():
            for i in np.flatnonzero(events[ids] > 0):
                group.component.event_action(name, int(i), _State(group, y))
                fired = True
        z = y[idx].copy()
        if not fired:
            break
    return y


class _State:
    """Event-action access for a sampled group (mode and unknowns in y)."""

    def __init__(self, group, y):
        self.group, self.y, self.mode = group, y, group.mode

    def get(self, unknown, index):
        return float(self.y[self.group.unknown_idx[unknown][index]])

    def set(self, unknown, index, value):
        self.y[self.group.unknown_idx[unknown][index]] = value

    def param(self, name, index):
        return self.group.params[name][index]

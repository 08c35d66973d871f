"""A group is every instance of one component class, with index arrays into
the flat unknown and residual vectors. Kernels run once per group."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hitecc.errors import InputError
from hitecc.model.component import Component
from hitecc.model.network import ComponentSpec


@dataclass
class InputSlot:
    """One declared input across a group: constants, schedules, variables or modes per instance."""

    base: np.ndarray
    var_inst: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    var_index: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    sched_inst: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    sched_id: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    mode_inst: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    mode_id: np.ndarray = field(default_factory=lambda: np.zeros(0, int))

    def __post_init__(self) -> None:
        self._constant = not (len(self.var_inst) or len(self.sched_inst) or len(self.mode_inst))

    @property
    def is_constant(self) -> bool:
        return self._constant

    def values(self, ctx) -> np.ndarray:
        if self._constant:
            return self.base
        out = self.base.copy()
        if len(self.var_inst):
            out[self.var_inst] = ctx.y[self.var_index]
        if len(self.sched_inst):
            out[self.sched_inst] = ctx.schedule_values[self.sched_id]
        if len(self.mode_inst):
            out[self.mode_inst] = ctx.mode_values[self.mode_id]
        return out


@dataclass
class Group:
    gid: int
    cls: type[Component]
    component: Component
    specs: list[ComponentSpec]
    n: int
    kind: str
    domain: str | None = None  # node groups
    domain_nodes: np.ndarray | None = None  # node groups: domain-local node index per instance
    params: dict[str, np.ndarray] = field(default_factory=dict)
    unknown_idx: dict[str, np.ndarray] = field(default_factory=dict)
    eq_rows: dict[str, np.ndarray] = field(default_factory=dict)
    port_nodes: dict[str, np.ndarray] = field(default_factory=dict)
    port_domain: dict[str, str] = field(default_factory=dict)
    inputs: dict[str, InputSlot] = field(default_factory=dict)
    mode: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    event_ids: dict[str, np.ndarray] = field(default_factory=dict)
    promoted_outputs: set = field(default_factory=set)  # outputs other blocks read
    sample_rate: float | None = None  # sampled control blocks: held between samples
    cache: dict = field(default_factory=dict)  # per-group constants a kernel derives once
    # evaluation helpers (hitecc.assembly.view), filled on first use: per port, whether every
    # instance is on a different node, and the unknown indices of its across variables
    port_unique: dict = field(default_factory=dict)
    port_single: dict = field(default_factory=dict)  # per port of a one-instance group: its node
    value_kind: dict = field(default_factory=dict)  # View[name]: 0 unknown, 1 input, 2 parameter
    port_gather: dict = field(default_factory=dict)

    @property
    def names(self) -> list[str]:
        return [s.name for s in self.specs]

    def error(self, index: int, message: str, param: str | None = None, allowed: str | None = None):
        """An InputError located at instance `index` (or one of its parameters)."""
        spec = self.specs[index]
        loc = spec.param_locations.get(param, spec.location) if param else spec.location
        return InputError(f"{spec.path} ({spec.type_name}): {message}", loc, allowed=allowed)

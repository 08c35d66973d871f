"""What a component's `evaluate` sees: numpy arrays over all its instances.

`EvalContext` holds one evaluation's state (time, unknowns, derivatives, the
residual being filled, accumulated port flows, node properties, outputs and
event values). `View` is the per-group window onto it that component code
uses; `PortView` reads a port's node variables and properties.
"""

from __future__ import annotations

import numpy as np


def outflow_domains(layout) -> frozenset:
    """Domains with a node model that reads View.outflow (a recording-only output), found once."""
    found = layout.__dict__.get("_outflow_domains")
    if found is None:
        found = layout._outflow_domains = frozenset(
            g.domain for g in layout.groups
            if g.kind == "node" and any(o.recorded_only for o in g.cls.outputs.values()))
    return found


class EvalContext:
    """State of one residual evaluation (shared by all groups)."""

    def __init__(self, layout, t: float, y: np.ndarray, yd: np.ndarray, want_events: bool = False,
                 want_outputs: bool = True, schedule_values: np.ndarray | None = None):
        """`schedule_values`: the inputs' values when they are not those of the layout's schedules at t
        (a batched evaluation of several times, hitecc.record.batched; t is then nan)."""
        self.layout = layout
        self.t = float(t)
        self.y = y
        self.yd = yd
        self.r = np.zeros(layout.n_equations)
        self.inflow = self._fresh_inflow()
        self.props: dict[str, dict[str, np.ndarray]] = {d: {} for d in layout.domain_sizes}
        self.outputs: dict[int, dict[str, np.ndarray]] = {}
        # schedules are functions of t alone: the evaluations at one time (a Jacobian's columns) share them
        memo = layout.__dict__.get("_schedule_memo")
        if schedule_values is not None:
            self.schedule_values = schedule_values
        elif memo is not None and memo[0] == self.t:
            self.schedule_values = memo[1]
        else:
            self.schedule_values = layout.evaluate_schedules(self.t)
            self.schedule_values.flags.writeable = False
            layout._schedule_memo = (self.t, self.schedule_values)
        self.mode_values = layout.global_mode_values()
        self.events = np.full(layout.n_events, -1.0) if want_events else None
        # an evaluation for the event functions alone (System._component_events): see Component.event_ports
        self.events_only = False
        # Inside Newton only promoted outputs are needed; the rest are for recording.
        self.want_outputs = want_outputs
        # recording evaluations also sum the port flows leaving each node (positive parts) in the
        # domains whose node models have throughflow outputs (Output.recorded_only)
        self.outflow: dict[str, dict[str, np.ndarray]] | None = None
        if want_outputs and outflow_domains(layout):
            self.outflow = {}
        # gid -> that group's port-flow contributions in call order (when a partial evaluation will
        # be derived from this one: hitecc.assembly.partial)
        self.flow_log: dict[int, list] | None = None

    def _fresh_inflow(self) -> dict[str, dict[str, np.ndarray]]:
        layout = self.layout
        spec = layout.__dict__.get("_inflow_spec")  # (domain, through names, size), fixed with the layout
        if spec is None:
            spec = layout._inflow_spec = [(d, tuple(layout.domains[d].through_names()), n)
                                          for d, n in layout.domain_sizes.items()]
        return {d: {name: np.zeros(n) for name in names} for d, names, n in spec}

    @classmethod
    def derived(cls, base: EvalContext, y: np.ndarray, yd: np.ndarray, fresh_props, fresh_outputs) -> EvalContext:
        """A context at (base.t, y, yd) that starts from `base`'s results: its residual, the node
        properties of every domain not in `fresh_props` and the outputs of every group not in
        `fresh_outputs` (gids; those start as copies). No events, no recording outputs."""
        ctx = cls.__new__(cls)
        ctx.layout = base.layout
        ctx.t = base.t
        ctx.y = y
        ctx.yd = yd
        ctx.r = base.r.copy()
        ctx.inflow = base._fresh_inflow()
        ctx.props = {d: ({} if d in fresh_props else props) for d, props in base.props.items()}
        outputs = dict(base.outputs)
        for gid in fresh_outputs:
            if gid in outputs:
                outputs[gid] = dict(outputs[gid])
        ctx.outputs = outputs
        ctx.schedule_values = base.schedule_values
        ctx.mode_values = base.mode_values
        ctx.events = None
        ctx.events_only = False
        ctx.want_outputs = False
        ctx.outflow = None
        ctx.flow_log = {}
        return ctx


class PortView:
    """A port's node quantities, gathered for every instance of the group."""

    __slots__ = ("_ctx", "_domain", "_nodes", "_across_idx", "_gathered")

    def __init__(self, ctx: EvalContext, domain: str, nodes: np.ndarray, gathered: dict | None = None):
        self._ctx = ctx
        self._domain = domain
        self._nodes = nodes
        self._across_idx = ctx.layout.across_idx[domain]
        # unknown indices of this port's across variables, by name (the group keeps them across calls)
        self._gathered = {} if gathered is None else gathered

    def __getattr__(self, name: str) -> np.ndarray:
        idx = self._gathered.get(name)
        if idx is not None:
            return self._ctx.y[idx]
        across = self._across_idx.get(name)
        if across is not None:
            idx = self._gathered[name] = across[self._nodes]
            return self._ctx.y[idx]
        props = self._ctx.props[self._domain]
        if name in props:
            return props[name][self._nodes]
        raise AttributeError(f"port has no variable or property {name!r} in domain {self._domain!r}")

    def der(self, name: str) -> np.ndarray:
        """Time derivative of a node across variable (e.g. a piston port's pressure)."""
        return self._ctx.yd[self._across_idx[name][self._nodes]]

    @property
    def node_index(self) -> np.ndarray:
        return self._nodes


class View:
    """One group's window onto an evaluation: values in, residuals/flows/outputs out."""

    __slots__ = ("ctx", "group", "n", "t", "_ports")

    def __init__(self, ctx: EvalContext, group):
        self.ctx = ctx
        self.group = group
        self.n = group.n
        self.t = ctx.t
        self._ports = None

    # -- values -----------------------------------------------------------
    def __getitem__(self, name: str) -> np.ndarray:
        g = self.group
        kind = g.value_kind.get(name)
        if kind is None:  # first use of the name: unknown (0), input (1) or parameter (2)
            if name in g.unknown_idx:
                kind = 0
            elif name in g.inputs:
                kind = 1
            elif name in g.params:
                kind = 2
            else:
                raise KeyError(f"{g.cls.__name__} has no unknown, input or parameter {name!r}")
            g.value_kind[name] = kind
        if kind == 2:
            return g.params[name]
        if kind == 0:
            return self.ctx.y[g.unknown_idx[name]]
        slot = g.inputs[name]
        return slot.base if slot._constant else slot.values(self.ctx)

    def der(self, name: str) -> np.ndarray:
        """Time derivative of one of the group's own differential unknowns."""
        return self.ctx.yd[self.group.unknown_idx[name]]

    def port(self, name: str) -> PortView:
        ports = self._ports
        if ports is None:
            ports = self._ports = {}
        else:
            view = ports.get(name)
            if view is not None:
                return view
        g = self.group
        gathered = g.port_gather.get(name)
        if gathered is None:
            gathered = g.port_gather[name] = {}
        view = ports[name] = PortView(self.ctx, g.port_domain[name], g.port_nodes[name], gathered)
        return view

    @property
    def mode(self) -> np.ndarray:
        return self.group.mode

    # node models only ------------------------------------------------------
    def inflow(self, through: str) -> np.ndarray:
        """Net flow leaving this node into the connected elements (node models)."""
        return self.ctx.inflow[self.group.domain][through][self.group.domain_nodes]

    def set_prop(self, name: str, values) -> None:
        """Publish a node property (density, temperature, ...) for elements to read."""
        g = self.group
        props = self.ctx.props[g.domain]
        arr = props.get(name)
        if arr is None:
            arr = np.full(self.ctx.layout.domain_sizes[g.domain], np.nan)
            props[name] = arr
        arr[g.domain_nodes] = values

    def prop(self, name: str) -> np.ndarray:
        return self.ctx.props[self.group.domain][name][self.group.domain_nodes]

    # -- results ----------------------------------------------------------
    def residual(self, equation: str, values) -> None:
        self.ctx.r[self.group.eq_rows[equation]] = values

    def flow(self, port: str, **through) -> None:
        g = self.group
        nodes = g.port_nodes[port]
        inflow = self.ctx.inflow[g.port_domain[port]]
        unique = g.port_unique.get(port)
        if unique is None:
            unique = g.port_unique[port] = len(np.unique(nodes)) == len(nodes)
            if len(nodes) == 1:
                g.port_single[port] = int(nodes[0])
        if self.ctx.outflow is not None and g.port_domain[port] in outflow_domains(self.ctx.layout):
            self._add_outflow(g.port_domain[port], nodes, through)
        log = self.ctx.flow_log
        if log is not None:
            log = log.setdefault(g.gid, [])
        node = g.port_single.get(port)
        if node is not None:  # one instance: a scalar add (a one-element fancy index costs 3 us, this
            for name, values in through.items():  # 0.5 us; the same sum)
                inflow[name][node] += values.item() if hasattr(values, "item") else values
                if log is not None:
                    log.append((g.port_domain[port], name, nodes, values))
            return
        if unique:  # each node once: a scatter-add, the same sums as the bincount below
            for name, values in through.items():
                inflow[name][nodes] += values
                if log is not None:
                    log.append((g.port_domain[port], name, nodes, values))
            return
        size = self.ctx.layout.domain_sizes[g.port_domain[port]]
        for name, values in through.items():
            values = np.asarray(values, dtype=float)
            if values.ndim == 0:
                values = np.full(self.n, float(values))
            summed = np.bincount(nodes, weights=values, minlength=size)
            inflow[name] += summed
            if log is not None:
                log.append((g.port_domain[port], name, None, summed))

    def _add_outflow(self, domain: str, nodes: np.ndarray, through: dict) -> None:
        sums = self.ctx.outflow.setdefault(domain, {})
        size = self.ctx.layout.domain_sizes[domain]
        for name, values in through.items():
            positive = np.maximum(np.broadcast_to(np.asarray(values, dtype=float), (self.n,)), 0.0)
            acc = sums.get(name)
            if acc is None:
                acc = sums[name] = np.zeros(size)
            acc += np.bincount(nodes, weights=positive, minlength=size)

    def outflow(self, through: str) -> np.ndarray:
        """Sum of the port flows leaving this node into elements (positive parts only; node models, in
        recording evaluations: zeros elsewhere)."""
        sums = (self.ctx.outflow or {}).get(self.group.domain, {})
        acc = sums.get(through)
        return np.zeros(self.n) if acc is None else acc[self.group.domain_nodes]

    def inflow_total(self, through: str) -> np.ndarray:
        """Sum of the port flows arriving at this node from elements (magnitudes of the negative parts;
        recording evaluations only): outflow - inflow."""
        return self.outflow(through) - self.inflow(through)

    @property
    def params_fixed(self) -> bool:
        """Whether the group's parameters stay as loaded for the whole run (no design point varies one
        of them, hitecc.assembly.design): only then may a kernel cache values derived from them."""
        g = self.group
        fixed = g.cache.get("params_fixed")
        if fixed is None:
            varied = getattr(self.ctx.layout, "design_unknowns", None) or ()
            fixed = g.cache["params_fixed"] = not any(d.gid == g.gid for d in varied)
        return fixed

    @property
    def outputs_wanted(self) -> bool:
        """Whether `output` keeps anything in this evaluation (recording, or outputs other blocks
        read): a kernel may skip computing outputs nobody will see."""
        return self.ctx.want_outputs or bool(self.group.promoted_outputs)

    def output(self, name: str, values) -> None:
        g = self.group
        if not (self.ctx.want_outputs or name in g.promoted_outputs):
            return
        values = np.asarray(values, dtype=float)
        if values.ndim == 0:
            values = np.full(self.n, float(values))
        self.ctx.outputs.setdefault(g.gid, {})[name] = values

    def event(self, name: str, values) -> None:
        if self.ctx.events is not None:
            self.ctx.events[self.group.event_ids[name]] = values

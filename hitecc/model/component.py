"""Base class of every element, node model and control block.

A component class declares, as class attributes, its ports, parameters,
inputs, unknowns, equations, outputs, modes and events (see
`hitecc.model.declarations`) and implements `evaluate(v)`, which computes the
residuals, port flows and outputs of ALL instances of the class at once from
the numpy arrays of the view `v` (no per-instance Python loop).

Optional hooks:
- `initial_values(v, init)`: turn user `init:` entries into unknown values;
- `event_action(name, index, state)`: what happens when an event fires
  (switch `state.mode[index]`, reset unknowns);
- `validate(group)`: cross-parameter checks at build time;
- `jacobian(v)` with `jacobian_entries`: exact local derivatives, so the assembler needs no finite
  differences for the entries they cover (hitecc.assembly.analytic; docs/engine.md).
"""

from __future__ import annotations

from typing import ClassVar

from hitecc.model.declarations import Equation, Event, Input, Output, Param, Port, Unknown


class Component:
    """Declarations plus a vectorised `evaluate`; one class serves all instances of a type."""

    type_name: ClassVar[str] = ""
    kind: ClassVar[str] = "element"  # "element", "node" or "control"
    domain: ClassVar[str | None] = None  # node models: the domain they serve

    ports: ClassVar[dict[str, Port]] = {}
    params: ClassVar[dict[str, Param]] = {}
    inputs: ClassVar[dict[str, Input]] = {}
    unknowns: ClassVar[dict[str, Unknown]] = {}
    equations: ClassVar[dict[str, Equation]] = {}
    outputs: ClassVar[dict[str, Output]] = {}
    modes: ClassVar[tuple[str, ...]] = ("normal",)
    events: ClassVar[dict[str, Event]] = {}
    # The ports whose node properties the event functions read (None: all ports). An evaluation for
    # the event functions alone (`v.ctx.events_only`) runs the properties of those nodes only, and a
    # kernel may then skip whatever its events do not need (its residuals, flows and outputs are
    # discarded there).
    event_ports: ClassVar[tuple[str, ...] | None] = None
    # True if the event functions read the inputs alone (no unknown, no port), as a linear table's
    # interval events: where every input of an instance is a schedule or a constant, their values at
    # the start of a trim are those at its solution, so a trim settles those events before it solves.
    events_read_inputs: ClassVar[bool] = False
    # True if the kernel reads the evaluation's time (`v.t`) itself, not only through schedule inputs:
    # a batched evaluation of several output times (hitecc.record.batched) has no single time then.
    reads_time: ClassVar[bool] = False
    # The input a `control:` annotation on this element writes to.
    actuated: ClassVar[str | None] = None

    # node models: YAML `boundary:` keys -> input names
    boundary_keys: ClassVar[dict[str, str]] = {}
    # elements: what each port flow (through variable) depends on, as own unknown names and
    # "<port>.<across>" names (inputs are always included); None: on everything the element
    # sees. A finer declaration means fewer Jacobian colours; the Jacobian check test verifies it.
    flow_sources: ClassVar[dict[str, tuple[str, ...]] | None] = None
    # node models: which through variables each balance equation sums (None: all of them)
    balance_sources: ClassVar[dict[str, tuple[str, ...]] | None] = None
    # node models: the equations that sum port flows (None: all of them). A boundary's
    # equations fix its state and see no flow, so elements on it do not couple through it.
    balance_equations: ClassVar[tuple[str, ...] | None] = None
    # node models: quantities carried by the flow (unknown -> its balance equation), which a
    # trim may hold while it finds the flows first
    carried: ClassVar[dict[str, str]] = {}

    # Optional analytic Jacobian: the (row, column) pairs `jacobian(v)` returns values for, in order.
    # Rows: an own equation, or "<port>.<through>" (a port flow, which node balances sum). Columns: an
    # own unknown "x" or its derivative "der(x)", a port's node variable "<port>.<across>" or
    # "<port>.der(<across>)", an input name (used where the input reads a variable), and for node
    # models "inflow(<through>)": the equation's derivative with respect to the sum of that flow.
    # Pairs not listed are zero. None: the assembler differentiates this type by finite differences.
    jacobian_entries: ClassVar[tuple[tuple[str, str], ...] | None] = None

    def evaluate(self, v) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    def jacobian(self, v) -> list:  # pragma: no cover - abstract
        """The derivatives of `jacobian_entries` at the evaluation `v` views (after its `evaluate`, so
        node properties and flow sums are those of the point), one array over the instances (or a
        scalar) per entry, differentiating exactly what `evaluate` computes."""
        raise NotImplementedError

    def properties(self, v) -> None:
        """Node models: publish properties before the elements run (default: none)."""

    def initial_values(self, v, init: dict) -> None:
        """Set one instance's initial unknowns from its `init:` mapping (default: by name).

        `v` is an InitView: `v.instance`, `v.group`, `v.param(name)`, `v.set_initial(name, value)`.
        """
        for name, value in init.items():
            v.set_initial(name, value)

    def event_action(self, name: str, index: int, state) -> None:
        """React to event `name` of instance `index` (default: nothing)."""

    # Sizing table rows of the run summary: label -> (statistic, variable), statistic one of
    # hitecc.record.sizing.STATISTICS. Flow and pressure rows are added for every element
    # with an m_dot unknown and every node with a pressure (see hitecc.record.sizing).
    sizing: dict[str, tuple[str, str]] = {}

    checks_state = False  # True if state_violations is implemented

    @classmethod
    def needs_state_check(cls, group) -> bool:
        """Whether this group's instances need state_violations called (default: checks_state)."""
        return cls.checks_state

    def state_violations(self, v) -> list[tuple[int, str]]:
        """(instance, what is wrong) for every instance whose accepted state leaves the validity
        range of its model (a fuel that would boil, say). Called on converged states only
        (after trim and each accepted step), never on Newton iterates."""
        return []

    @classmethod
    def unknown_bounds(cls, group) -> dict:
        """Per-instance bounds that depend on parameters: {unknown: (lower array, upper array)}."""
        return {}

    @classmethod
    def validate(cls, group) -> None:
        """Cross-parameter checks at build time; raise via group.error(...)."""

    @classmethod
    def check_declarations(cls) -> None:
        """Catch authoring mistakes early: one name used for two different things."""
        seen: dict[str, str] = {}
        for what, table in (("unknown", cls.unknowns), ("input", cls.inputs), ("param", cls.params),
                            ("output", cls.outputs)):
            for name in table:
                if name in seen:
                    raise TypeError(f"{cls.__name__}: {name!r} is both a {seen[name]} and a {what}")
                seen[name] = what
        if not cls.modes:
            raise TypeError(f"{cls.__name__}: at least one mode is required")

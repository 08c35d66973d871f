"""What a recording holds besides the samples: the entity layout (which entity holds
each variable's series), the default viewer layout (blueprint), run metadata
(recording properties), monitor limit series and the mode colouring of the network
graph. Everything here is built once per run from the network and the list of
recorded variables; nothing runs per step.

    entities = entity_layout(network, variables)  # variable -> entity path (variables grouped)
    bp = build_blueprint(network, variables)      # rrb.Blueprint, saved as the .rrd's default
    rec = start_recording("out.rrd", network, names, units, vertices, edges, t_end=10.0)
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from hitecc.model.domains import DOMAINS
from hitecc.record.outline import run_properties
from hitecc.record.recorder import EVENTS_ENTITY, NETWORK_ENTITY, entity_path

DOMAIN_TITLES = {"gaspath": "Gas path", "liquid": "Liquid / fuel", "gas": "Gas", "thermal": "Thermal",
                 "rotational": "Rotational", "hydraulic": "Hydraulic", "hinge": "Hinges / kinematics",
                 "electrical": "Electrical", "mechanical": "Mechanical", "other": "Other"}
DOMAIN_ORDER = ("gaspath", "liquid", "gas", "thermal", "hydraulic", "hinge", "rotational", "electrical",
                "mechanical", "other")
_OWN_VIEWS = ("controls", "inputs", "modes", "monitors")  # kinds with their own views (or none), not domains
LIMIT_COLOUR = (220, 30, 30)
_HEADS = {"node": "nodes", "element": "elements", "control": "controls"}  # component kind -> path head

# Graph vertex colours by mode state (RGB).
MODE_NORMAL = (120, 144, 176)  # grey-blue: free / normal
MODE_OFF = (150, 150, 150)  # grey: off / unstarted
MODE_SATURATED = (255, 150, 0)  # orange: saturated high / low
MODE_STOP = (220, 30, 30)  # red: at a stop
MODE_UNKNOWN = (170, 90, 200)  # violet: a mode name with no known meaning
_OFF_NAMES = {"off", "unstarted", "stopped", "idle", "standby", "inactive", "disabled", "shutdown"}
_NORMAL_NAMES = {"free", "normal", "on", "run", "running", "active", "nominal", "open", "closed", "auto"}
_SEVERITY = {MODE_NORMAL: 0, MODE_OFF: 1, MODE_UNKNOWN: 2, MODE_SATURATED: 3, MODE_STOP: 4}


# -- variables -> domains ------------------------------------------------------
def _components(network) -> dict[str, object]:
    """Component path (``spec.path``, spelt out here: this runs over every component) -> spec."""
    out = {"nodes." + spec.name: spec for spec in network.nodes}
    out.update({"elements." + spec.name: spec for spec in network.elements})
    out.update({"controls." + spec.name: spec for spec in network.controls})
    return out


def owner(variable: str, components: dict[str, object]):
    """The component (node, element, control spec) a variable path belongs to, or None."""
    parts = variable.split(".")
    for k in range(len(parts) - 1, 1, -1):  # longest prefix first: component names may contain dots
        spec = components.get(".".join(parts[:k]))
        if spec is not None:
            return spec
    return None


def _port_domains(spec, node_domains: dict[str, str]) -> list[str]:
    domains = [node_domains.get(node) for node in spec.ports.values()]
    if not domains:  # nothing connected: the class may still declare its ports
        try:
            from hitecc.model import registry

            domains = [p.domain for p in registry.lookup("element", spec.type_name).ports.values()]
        except Exception:  # an unregistered type is no reason to fail a recording
            domains = []
    return list(dict.fromkeys(d for d in domains if d))


def variable_domain(variable: str, network, components: dict | None = None,
                    node_domains: dict[str, str] | None = None) -> str:
    """Domain of a recorded variable: its node's domain, its element's port domain(s); elements
    without ports are "mechanical"; controls/inputs/modes/monitors are their own kind; else "other"."""
    head = variable.split(".", 1)[0]
    if head in ("controls", "inputs", "modes", "monitors"):
        return head
    components = _components(network) if components is None else components
    if node_domains is None:
        node_domains = {n.name: n.domain for n in network.nodes}
    spec = owner(variable, components)
    if spec is None:
        return "other"
    if spec.kind == "node":
        return spec.domain if spec.domain in DOMAINS else "other"
    if spec.kind != "element":
        return "other"
    domains = _port_domains(spec, node_domains)
    if not domains:
        return "mechanical"
    if len(domains) > 1:  # a multi-domain element: the domain whose variables carry this name
        leaf = variable.rsplit(".", 1)[-1]
        for d in domains:
            dom = DOMAINS.get(d)
            if dom is not None and leaf in dom.across_names() + dom.through_names():
                return d
    return domains[0] if domains[0] in DOMAINS else "other"


def domains_of(network, variables: list[str]) -> dict[str, str]:
    """Variable path -> domain (see `variable_domain`), for every variable."""
    components = _components(network)
    node_domains = {n.name: n.domain for n in network.nodes}
    return {v: variable_domain(v, network, components, node_domains) for v in variables}


# -- monitors ------------------------------------------------------------------
def limit_variable(monitor: str, bound: str) -> str:
    """Path of a monitor's limit series: ``monitors.<name>.limit_max`` (bound "max" or "min")."""
    return f"monitors.{monitor}.limit_{bound}"


def monitor_limits(network, units: dict[str, str] | None = None) -> list[tuple[str, float, str, str]]:
    """(limit series path, value, unit, monitored variable) for each monitor bound."""
    units = units or {}
    out = []
    for m in network.monitors:
        for bound in ("max", "min"):
            value = getattr(m, bound)
            if value is not None:
                out.append((limit_variable(m.name, bound), float(value), units.get(m.variable, ""), m.variable))
    return out


# -- entity layout ---------------------------------------------------------------
def entity_layout(network, variables: list[str]) -> dict[str, str]:
    """Entity path of each recorded variable: one entity per quantity across instances, holding one
    series per instance (Rerun's cost is per entity, not per value).

    - node variables: ``/nodes/<domain>/<name>`` (``nodes.c12.T`` -> ``/nodes/thermal/T``);
    - element and control variables: ``/elements/<type>/<name>``, ``/controls/<type>/<name>``
      (``elements.g3.Q_dot`` -> ``/elements/conductor/Q_dot``);
    - a monitored variable: its own entity under its group, ``<group>/<component>``
      (``/nodes/thermal/T/mass``), so the monitor's view shows it alone with its limits;
    - inputs, modes, monitor flags and anything with no known owner: ``entity_path`` (one each).

    All series of an entity are one quantity of one kind of component, so they share a unit.
    """
    components = _components(network)
    groups: dict[tuple[str, str], str] = {}  # (kind, domain or type) -> escaped "/<head>/<group>"
    prefix: dict[str, str] = {}  # component path -> its group's path
    for path, spec in components.items():
        key = (spec.kind, spec.domain if spec.kind == "node" and spec.domain else spec.type_name)
        if key not in groups:
            groups[key] = f"/{_HEADS[key[0]]}/{rr.escape_entity_path_part(key[1])}"
        prefix[path] = groups[key]
    leaves: dict[str, str] = {}  # variable name in its component -> escaped "/<name>[/<part>...]"
    layout = {}
    for var in variables:  # the hot loop (1e4 variables and more): one-part names first
        comp, _, leaf = var.rpartition(".")
        group = prefix.get(comp)
        if group is None:
            spec = owner(var, components) if var.partition(".")[0] in _HEADS.values() else None
            if spec is None:
                layout[var] = entity_path(var)
                continue
            group, leaf = prefix[spec.path], var[len(spec.path) + 1:]
        part = leaves.get(leaf)
        if part is None:
            part = leaves[leaf] = "".join("/" + rr.escape_entity_path_part(p) for p in leaf.split("."))
        layout[var] = group + part
    for var in {m.variable for m in network.monitors}:  # monitored: a child entity named by its component
        spec = owner(var, components) if var in layout else None
        if spec is not None:
            layout[var] += "/" + rr.escape_entity_path_part(spec.name)
    return layout


# -- blueprint -----------------------------------------------------------------
def build_blueprint(network, variables: list[str], entities: dict[str, str] | None = None) -> rrb.Blueprint:
    """Default viewer layout: the network graph, one time-series view per domain with variables,
    one for control signals, one for inputs and modes, one per monitor (value and limits), events.
    `entities` is the variable -> entity map of the recording (default `entity_layout`)."""
    entities = entity_layout(network, variables) if entities is None else entities
    first: dict[str, str] = {}  # entity -> its first variable, whose domain is the entity's
    for var in variables:
        first.setdefault(entities[var], var)
    domains = domains_of(network, list(first.values()))
    groups: dict[str, list[str]] = {}
    for ent, var in first.items():
        groups.setdefault(domains[var], []).append(ent)
    shown = [d for d in DOMAIN_ORDER if d in groups]  # then any domain the table does not know yet
    shown += [d for d in groups if d not in DOMAIN_ORDER and d not in _OWN_VIEWS]
    series = [rrb.TimeSeriesView(origin="/", contents=groups[d], name=DOMAIN_TITLES.get(d, d)) for d in shown]
    if "controls" in groups:
        series.append(rrb.TimeSeriesView(origin="/controls", name="Controls"))
    inputs = groups.get("inputs", []) + groups.get("modes", [])
    if inputs:
        series.append(rrb.TimeSeriesView(origin="/", contents=inputs, name="Inputs & modes"))
    recorded = set(variables)
    monitor_views = []
    for m in network.monitors:
        contents = [entities[m.variable]] if m.variable in recorded else []
        contents += [entity_path(limit_variable(m.name, b)) for b in ("max", "min") if getattr(m, b) is not None]
        monitor_views.append(rrb.TimeSeriesView(origin="/", contents=contents, name=f"Monitor {m.name}"))
    left = rrb.Vertical(rrb.GraphView(origin=NETWORK_ENTITY, name="Network"),
                        rrb.TextLogView(origin=EVENTS_ENTITY, name="Events"), row_shares=[3, 2])
    columns = [left]
    if series:
        columns.append(rrb.Grid(*series, grid_columns=2 if len(series) > 3 else 1, name="Signals"))
    if monitor_views:
        columns.append(rrb.Vertical(*monitor_views, name="Monitors") if len(monitor_views) <= 3
                       else rrb.Tabs(*monitor_views, name="Monitors"))
    shares = [2, 3, 2][: len(columns)]
    return rrb.Blueprint(rrb.Horizontal(*columns, column_shares=shares), rrb.TimePanel(state="expanded"),
                         collapse_panels=False)


# -- graph colours by mode ---------------------------------------------------------
def mode_colour(name: str, index: int = 0) -> tuple[int, int, int]:
    """Colour of a mode state by its name (free/normal, off/unstarted, saturated, at a stop)."""
    n = name.strip().lower()
    if n in _OFF_NAMES:
        return MODE_OFF
    if n in _NORMAL_NAMES:
        return MODE_NORMAL
    if n.startswith("at_") or "stop" in n or n in ("stall", "stalled", "locked", "blocked"):
        return MODE_STOP
    if any(w in n for w in ("sat", "high", "low", "max", "min", "limit", "clamp")):
        return MODE_SATURATED
    return MODE_NORMAL if index == 0 else MODE_UNKNOWN


def mode_names(unit: str) -> list[str]:
    """Mode names from a mode variable's unit, ``"index: free, high, low"`` -> ``["free", "high", "low"]``."""
    if ":" not in unit:
        return []
    return [s.strip() for s in unit.split(":", 1)[1].split(",") if s.strip()]


@dataclass
class ModeColouring:
    """Per-row graph vertex colours from the recorded mode indices of switched components."""

    vertex_ids: list[str]
    base: np.ndarray  # (n_vertices, 3) uint8: colour of a vertex no mode speaks for
    variables: list[str]  # mode variables, in column order
    targets: list[np.ndarray] = field(default_factory=list)  # vertex indices each variable colours
    palettes: list[np.ndarray] = field(default_factory=list)  # (n_modes, 3) uint8
    severities: list[np.ndarray] = field(default_factory=list)  # (n_modes,) the worst state wins

    def colours(self, modes: np.ndarray) -> np.ndarray:
        """(n_rows, n_vertices, 3) uint8 colours for (n_rows, n_variables) mode indices (NaN: base)."""
        modes = np.atleast_2d(np.asarray(modes, dtype=np.float64))
        rows = modes.shape[0]
        out = np.broadcast_to(self.base, (rows, *self.base.shape)).copy()
        worst = np.full((rows, len(self.vertex_ids)), -1)
        for j, (targets, palette, severity) in enumerate(zip(self.targets, self.palettes, self.severities,
                                                              strict=True)):
            col = modes[:, j]
            ok = np.isfinite(col)
            idx = np.clip(np.where(ok, np.rint(col), 0).astype(int), 0, len(palette) - 1)
            sev = np.where(ok, severity[idx], -1)
            for v in targets:
                take = sev > worst[:, v]
                out[take, v] = palette[idx[take]]
                worst[take, v] = sev[take]
        return out


def mode_colouring(network, variables: list[str], units: dict[str, str], vertices: list[tuple[str, str, str]],
                   base_colours: dict[str, tuple[int, int, int]] | None = None) -> ModeColouring | None:
    """Colouring of the graph vertices (id, label, kind) by the ``<path>.mode`` variables among
    `variables`: an element or node with modes takes its own; a control colours the vertices whose
    inputs it actuates. None when no vertex has a recorded mode."""
    from hitecc.record.recorder import _ELEMENT_COLOUR, _NODE_COLOUR

    modes = [var for var in variables if var.endswith(".mode")]
    if not modes:  # nothing to colour by: skip the walk over every component's inputs
        return None
    base_colours = base_colours or {"node": _NODE_COLOUR, "element": _ELEMENT_COLOUR}
    ids = [v[0] for v in vertices]
    position = {vid: k for k, vid in enumerate(ids)}
    actuated: dict[str, list[int]] = {}  # control path -> vertex indices it drives
    for spec in network.nodes + network.elements:
        for ref in spec.inputs.values():
            if ref.kind == "variable" and ref.name.startswith("controls.") and spec.path in position:
                ctl = ref.name.rsplit(".", 1)[0]
                actuated.setdefault(ctl, []).append(position[spec.path])
    colouring = ModeColouring(ids, np.array([base_colours.get(v[2], (128, 128, 128)) for v in vertices],
                                            dtype=np.uint8).reshape(-1, 3), [])
    for var in modes:
        path = var[: -len(".mode")]
        targets = [position[path]] if path in position else actuated.get(path, [])
        names = mode_names(units.get(var, ""))
        if not targets or not names:
            continue
        palette = [mode_colour(n, k) for k, n in enumerate(names)]
        colouring.variables.append(var)
        colouring.targets.append(np.array(sorted(set(targets)), dtype=int))
        colouring.palettes.append(np.array(palette, dtype=np.uint8))
        colouring.severities.append(np.array([_SEVERITY[c] for c in palette], dtype=int))
    return colouring if colouring.variables else None


# -- one call for the simulation ---------------------------------------------------
def start_recording(path, network, variables: list[str], units: dict[str, str], vertices, edges, *,
                    t_end: float | None = None, recording_name: str | None = None, properties: dict | None = None,
                    **recorder_options):
    """Open a Recorder with the default blueprint and run properties (`properties`, default
    `run_properties(network, t_end)`), log the graph (mode colours) and the monitor limit series."""
    from hitecc.record.recorder import Recorder

    entities = entity_layout(network, variables)
    recorder = Recorder(path, variables, units, entities=entities, recording_name=recording_name,
                        properties=run_properties(network, t_end) if properties is None else properties,
                        blueprint=build_blueprint(network, variables, entities), **recorder_options)
    try:
        recorder.log_graph(vertices, edges, colouring=mode_colouring(network, variables, units, vertices))
        for var, value, unit, watched in monitor_limits(network, units):
            bound = var.rsplit("_", 1)[-1]
            recorder.add_constant(var, value, unit, label=f"{watched} {bound} {value:g}", colour=LIMIT_COLOUR)
    except BaseException:
        recorder.close()
        raise
    return recorder

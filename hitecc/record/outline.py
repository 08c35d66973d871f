"""What a recording needs to know about the network, in a form that is cheap to build and to send.

The recording's entity layout, blueprint, graph and run properties (hitecc.record.blueprint) read
only the components' names, kinds, types, domains and port nodes, the control inputs that actuate
them, the monitors and the solver settings. `outline(network)` gathers exactly those as columns
(lists of strings: a 1e4-component network pickles in a few milliseconds, where the full `Network`
with its source locations takes 80 ms), and `OutlinedNetwork` rebuilds a network-like object from
them in the recorder process (hitecc.record.remote). Nothing here imports rerun, so a solver process
that records through the recorder process never pays rerun's import or threads.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from pathlib import Path

from hitecc.model.network import InputRef, MonitorSpec


@dataclass
class NetworkOutline:
    """Columns of the network's components (node, element and control specs, in network order)."""

    name: str
    file: str
    node_names: list[str]
    node_domains: list[str | None]
    node_types: list[str]
    element_names: list[str]
    element_types: list[str]
    element_ports: list[dict[str, str]]  # port -> node name
    control_names: list[str]
    control_types: list[str]
    # (component path, input name, variable path) of every input read from a control's variable
    actuations: list[tuple[str, str, str]]
    monitors: list[tuple[str, str, float | None, float | None]]  # (name, variable, max, min)


def outline(network) -> NetworkOutline:
    """The recording's view of `network` (see the module docstring)."""
    actuations = [(spec.path, key, ref.name) for spec in network.nodes + network.elements
                  for key, ref in spec.inputs.items()
                  if ref.kind == "variable" and ref.name.startswith("controls.")]
    return NetworkOutline(
        name=network.name, file=str(network.file),
        node_names=[n.name for n in network.nodes], node_domains=[n.domain for n in network.nodes],
        node_types=[n.type_name for n in network.nodes],
        element_names=[e.name for e in network.elements], element_types=[e.type_name for e in network.elements],
        element_ports=[e.ports for e in network.elements],
        control_names=[c.name for c in network.controls], control_types=[c.type_name for c in network.controls],
        actuations=actuations,
        monitors=[(m.name, m.variable, m.max, m.min) for m in network.monitors])


class OutlinedSpec:
    """A component spec as the recording functions read it (ComponentSpec's fields they use: its
    construction, with every default field, would be half the cost of rebuilding a large network)."""

    __slots__ = ("name", "kind", "type_name", "domain", "ports", "inputs")

    def __init__(self, name: str, kind: str, type_name: str, domain: str | None = None,
                 ports: dict[str, str] | None = None) -> None:
        self.name, self.kind, self.type_name, self.domain = name, kind, type_name, domain
        self.ports = ports if ports is not None else {}
        self.inputs: dict[str, InputRef] = {}

    @property
    def path(self) -> str:
        return f"{_PLURAL[self.kind]}.{self.name}"


_PLURAL = {"node": "nodes", "element": "elements", "control": "controls"}


@dataclass
class OutlinedNetwork:
    """A network rebuilt from its outline: the attributes the recording functions read (component
    specs with names, kinds, types, domains, ports and control-variable inputs; monitors)."""

    name: str
    file: str
    nodes: list[OutlinedSpec] = field(default_factory=list)
    elements: list[OutlinedSpec] = field(default_factory=list)
    controls: list[OutlinedSpec] = field(default_factory=list)
    monitors: list[MonitorSpec] = field(default_factory=list)

    @classmethod
    def from_outline(cls, o: NetworkOutline) -> OutlinedNetwork:
        net = cls(o.name, o.file)
        net.nodes = [OutlinedSpec(n, "node", t, d)
                     for n, d, t in zip(o.node_names, o.node_domains, o.node_types, strict=True)]
        net.elements = [OutlinedSpec(n, "element", t, None, p)
                        for n, t, p in zip(o.element_names, o.element_types, o.element_ports, strict=True)]
        net.controls = [OutlinedSpec(n, "control", t) for n, t in zip(o.control_names, o.control_types, strict=True)]
        by_path = {spec.path: spec for spec in net.nodes + net.elements}
        for path, key, variable in o.actuations:
            by_path[path].inputs[key] = InputRef("variable", name=variable)
        net.monitors = [MonitorSpec(name, variable, max=hi, min=lo) for name, variable, hi, lo in o.monitors]
        return net


def network_topology(network) -> tuple[list[tuple[str, str, str]], list[tuple[str, str]]]:
    """Graph vertices (id, label, kind) of the nodes and elements, and the port edges."""
    vertices = [(f"nodes.{n.name}", n.name, "node") for n in network.nodes]
    vertices += [(f"elements.{e.name}", e.name, "element") for e in network.elements]
    edges = [(f"elements.{e.name}", f"nodes.{node}") for e in network.elements for node in e.ports.values()]
    return vertices, edges


# -- run metadata ----------------------------------------------------------------
def file_sha256(path: str | Path) -> str | None:
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return None


def run_properties(network, t_end: float | None = None) -> dict:
    """Recording properties: flat values go to ``/__properties/run``; dict values become their own
    property (``/__properties/solver``, ``/__properties/monitors``)."""
    import hitecc

    s = network.solver
    run = {"network": str(network.file), "network_name": network.name, "hitecc_version": hitecc.__version__}
    digest = file_sha256(network.file)
    if digest is not None:
        run["network_sha256"] = digest
        run["network_file_resolved"] = str(Path(network.file).resolve())
    solver = {"rtol": float(s.rtol), "atol": float(s.atol), "dt_min": float(s.dt_min), "dt_max": float(s.dt_max),
              "t_end": float(s.t_end if t_end is None else t_end), "max_order": int(s.max_order)}
    if s.output_interval is not None:
        solver["output_interval"] = float(s.output_interval)
    props = {**run, "solver": solver}
    if network.monitors:
        props["monitors"] = {m.name: m.variable for m in network.monitors}
    return props

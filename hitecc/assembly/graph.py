"""The network as a bipartite networkx graph.

Vertices are `("node", name)` and `("element", name)`; one edge per port,
carrying the port name and its domain. Control blocks and monitors are
annotations on the vertices they act on or read (`controls`, `monitors`
attributes holding names), so tools can ask "what acts on this valve" or
"what watches this node" from the graph alone.
"""

from __future__ import annotations

import networkx as nx

from hitecc.model.network import Network


def _vertex_of_path(path: str):
    parts = path.split(".")
    if len(parts) >= 3 and parts[0] in ("nodes", "elements"):
        return ("node" if parts[0] == "nodes" else "element", ".".join(parts[1:-1]))
    return None


def network_graph(network: Network) -> nx.MultiGraph:
    domain = node_domains(network)
    graph = nx.MultiGraph()
    for n in network.nodes:
        graph.add_node(("node", n.name), kind="node", domain=n.domain, type=n.type_name,
                       controls=[], monitors=[])
    for e in network.elements:
        graph.add_node(("element", e.name), kind="element", type=e.type_name, controls=[], monitors=[])
        for port, node in e.ports.items():
            graph.add_edge(("element", e.name), ("node", node), port=port, domain=domain[node])
    for c in network.controls:
        for ref in c.inputs.values():
            vertex = _vertex_of_path(ref.name) if ref.kind == "variable" else None
            if vertex in graph:
                graph.nodes[vertex]["controls"].append(("reads", c.name))
    for e in network.elements:
        for iname, ref in e.inputs.items():
            if ref.kind == "variable" and ref.name.startswith("controls."):
                graph.nodes[("element", e.name)]["controls"].append(("actuated", iname, ref.name))
    for m in network.monitors:
        vertex = _vertex_of_path(m.variable)
        if vertex in graph:
            graph.nodes[vertex]["monitors"].append(m.name)
    return graph


def node_domains(network: Network) -> dict[str, str]:
    return {n.name: n.domain for n in network.nodes}


def domain_subgraphs(network: Network) -> list[set[str]]:
    """Groups of node names joined through elements within one domain (ports of the same domain)."""
    domain = node_domains(network)
    graph = nx.Graph()
    graph.add_nodes_from(n.name for n in network.nodes)
    for e in network.elements:
        by_domain: dict[str, list[str]] = {}
        for node in e.ports.values():
            by_domain.setdefault(domain[node], []).append(node)
        for nodes in by_domain.values():
            for a, b in zip(nodes, nodes[1:], strict=False):
                graph.add_edge(a, b)
    return [set(c) for c in nx.connected_components(graph)]

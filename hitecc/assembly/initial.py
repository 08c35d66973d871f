"""Initial values of the unknowns (the trim's starting guess, the transient's
initial state for frozen inventories).

Order: declared defaults (domain guesses, Unknown.init), then each node's
boundary values and the user's `init:` entries through the component's
`initial_values` hook (so a liquid node turns T into h), then nodes with no
information copy the across values of the nearest node that has some
(breadth-first over the network graph), so a first Newton iterate is sane.
"""

from __future__ import annotations

import numpy as np

from hitecc.assembly import design
from hitecc.assembly.graph import network_graph


class InitView:
    """One instance's view for `Component.initial_values`."""

    def __init__(self, layout, group, instance: int, y0: np.ndarray, given: set):
        self.layout = layout
        self.group = group
        self.instance = instance
        self.y0 = y0
        self.given = given

    def param(self, name: str):
        return self.group.params[name][self.instance]

    def get(self, name: str) -> float:
        return float(self.y0[self.group.unknown_idx[name][self.instance]])

    def set_initial(self, name: str, value: float) -> None:
        idx = self.group.unknown_idx[name][self.instance]
        self.y0[idx] = float(value)
        self.given.add(int(idx))


def initial_state(layout) -> np.ndarray:
    y0 = np.zeros(layout.n_unknowns)
    given: set[int] = set()
    for group in layout.groups:
        for uname, decl in group.cls.unknowns.items():
            idx = group.unknown_idx[uname]
            if group.kind == "node":
                var = next(v for v in layout.domains[group.domain].across if v.name == uname)
                y0[idx] = var.guess
            elif callable(decl.init):
                y0[idx] = decl.init(group.params)
            elif isinstance(decl.init, str):
                y0[idx] = group.params[decl.init]
            elif decl.init is not None:
                y0[idx] = decl.init
    for group in layout.groups:
        for i, spec in enumerate(group.specs):
            view = InitView(layout, group, i, y0, given)
            init = dict(spec.init)
            if group.kind == "node":
                for key, iname in group.cls.boundary_keys.items():
                    ref = spec.inputs.get(iname)
                    if ref is not None and ref.kind == "const" and key not in init and key in group.unknown_idx:
                        init[key] = ref.value
                # the across variables first, so derived keys (T -> h) see the right pressure
                init = dict(sorted(init.items(), key=lambda kv: kv[0] not in group.unknown_idx))
            group.component.initial_values(view, init)
    _propagate_node_guesses(layout, y0, given)
    for p in layout.promotions:
        y0[p.unknown] = 0.0
    design.initial_values(layout, y0)
    return y0


def _propagate_node_guesses(layout, y0: np.ndarray, given: set) -> None:
    graph = network_graph(layout.network)
    for domain, names in layout.domain_node_names.items():
        for idx in layout.across_idx[domain].values():
            known = [n for k, n in enumerate(names) if int(idx[k]) in given]
            if not known or len(known) == len(names):
                continue
            local = {n: k for k, n in enumerate(names)}
            sources = [("node", n) for n in known if ("node", n) in graph]
            if not sources:
                continue
            # multi-source BFS: each node takes the value of the nearest informed node
            owner = {s: s for s in sources}
            frontier = list(sources)
            while frontier:
                nxt = []
                for u in frontier:
                    for w in graph.neighbors(u):
                        if w not in owner:
                            owner[w] = owner[u]
                            nxt.append(w)
                frontier = nxt
            for n in names:
                k = local[n]
                if int(idx[k]) in given or ("node", n) not in owner:
                    continue
                src = owner[("node", n)][1]
                if layout.node_domain[src] == domain:
                    y0[idx[k]] = y0[idx[local[src]]]

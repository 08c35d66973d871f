"""The fuel a burner takes from its liquid port: its enthalpy on the gas model's datum, its heating value.

A burner's fuel port is a node of the fuel network (liquid domain: pressure, specific enthalpy on
the fluid model's own datum). On the NASA (absolute) datum of the frozen gas models the fuel
brings

    h_fuel(T) = h_f(298.15 K) + integral_298.15^T cp dT = h_f(298.15) + (h_node - h_fluid(p_node, 298.15 K))

with h_f(298.15) the NASA enthalpy of the fuel at 298.15 K in the phase the fuel is delivered in
(Jet-A(L) for jet-a, gaseous H2, whose heat of formation is zero, for h2; the fluid tables take the
hydrogen through its boiling and heating). The lower heating value of the gas model's fuel,

    LHV = [h_air(298.15) + f h_f(298.15) - (1 + f) h_products(298.15, f)] / f   (lean f, water as vapour),

is exact for the frozen model at any lean f (products are linear in the fuel burnt). The perfect and
two-gas models have no heat of formation: their burners add the `lhv` parameter (Mattingly's h_PR).
Which liquid fluids a fuel may arrive as: FUEL_FLUIDS.
"""

from __future__ import annotations

import functools

import numpy as np

from hitecc.library.gas.thermo.memo import Memo, key_of
from hitecc.library.gas.thermo.mixture import resolve_fuel
from hitecc.library.gas.thermo.species import get_species

T_REF = 298.15
# the liquid-domain fluids (hitecc.library.liquid.fluids) that carry each gas-model fuel
FUEL_FLUIDS = {"jet-a": ("n-dodecane",), "h2": ("hydrogen", "parahydrogen")}


@functools.cache
def formation_enthalpy(fuel: str) -> float:
    """h_f(298.15 K) [J/kg] of the fuel as delivered (liquid Jet-A, gaseous H2) on the NASA datum."""
    spec = resolve_fuel(fuel)
    species = get_species(spec.liquid or spec.species)
    return float(species.h_RT(T_REF) * T_REF * species.R)


@functools.cache
def lower_heating_value(model_name: str, fuel: str) -> float:
    """LHV [J/kg] of the frozen gas model's fuel at 298.15 K (see the module docstring)."""
    from hitecc.library.gas.thermo import get_gas_model

    gas = get_gas_model(model_name, fuel=fuel)
    f = 0.01
    return float((gas.h(T_REF, 0.0) + f * formation_enthalpy(fuel) - (1.0 + f) * gas.h(T_REF, f)) / f)


def port_fluids(layout, nodes: np.ndarray) -> list[tuple[object, np.ndarray]]:
    """(liquid fluid model, positions in `nodes`) for liquid-domain node indices `nodes` (computed once
    per layout and set of nodes: a burner asks in every evaluation)."""
    from hitecc.library.liquid.nodes import _LiquidNode

    nodes = np.asarray(nodes)
    known = layout.__dict__.setdefault("_fuel_port_fluids", {})
    key = (nodes.tobytes(), nodes.dtype.str)
    found = known.get(key)
    if found is None:
        found = []
        for model, domain_nodes in _LiquidNode.domain_fluids(layout):
            pos = np.flatnonzero(np.isin(nodes, domain_nodes))
            if len(pos):
                found.append((model, pos))
        known[key] = found
    return found


# h_fluid(p, 298.15 K) per (fluid, exact bytes of p): a Jacobian column that does not move the fuel
# node's pressure reuses it (the same numbers as a fresh table call: library/gas/thermo/memo.py). The
# entry holds the fluid model, so its id in the key cannot be reused by another object.
_reference_memo = Memo(64)


def sensible_reference(layout, nodes: np.ndarray, p: np.ndarray) -> np.ndarray:
    """h_fluid(p, 298.15 K) of each fuel node's fluid (the datum shift of the integral of cp dT)."""
    out = np.empty(len(nodes))
    for model, pos in port_fluids(layout, nodes):
        p_pos = p[pos]
        key = (id(model), key_of(p_pos))
        h = _reference_memo.get(key)
        if h is None:
            h = _reference_memo.put(key, (model, np.asarray(model.h_from_T(p_pos, T_REF), dtype=float)))
        out[pos] = h[1]
    return out


def fuel_port_nodes(layout, port: str = "fuel") -> np.ndarray | None:
    """The liquid nodes on the `port` ports of every group of the layout (sorted, unique), or None if
    one of them has no pressure unknown (computed once per layout)."""
    known = layout.__dict__.setdefault("_fuel_port_nodes", {})
    if port not in known:
        nodes = np.unique(np.concatenate([g.port_nodes[port] for g in layout.groups
                                          if g.port_domain.get(port) == "liquid"]).astype(int))
        p_idx = layout.across_idx["liquid"].get("p")
        known[port] = nodes if p_idx is not None and (p_idx[nodes] >= 0).all() else None
    return known[port]


def fuel_port_reference(v, port: str = "fuel") -> np.ndarray:
    """sensible_reference at the nodes on the group's `port`, from one table call for the fuel nodes of
    every burner-type group of the network at once. The afterburner stages and the main burner are
    separate groups, each with its own fuel node; in a full evaluation the second group finds the
    first one's result in the memo (all the pressures are the same bytes), so the evaluation pays
    one table call, whose cost is per call, not per point. A point's value does not depend on the
    other points of the call (h_from_T is elementwise), so the numbers are those of the group alone."""
    layout = v.ctx.layout
    fp = v.port(port)
    nodes = fuel_port_nodes(layout, port)
    if nodes is None:
        return sensible_reference(layout, fp.node_index, fp.p)
    pos = v.group.cache.get(("fuel_port_pos", port))
    if pos is None:
        pos = v.group.cache[("fuel_port_pos", port)] = np.searchsorted(nodes, fp.node_index)
    p = v.ctx.y[layout.across_idx["liquid"]["p"][nodes]]
    return sensible_reference(layout, nodes, p)[pos]

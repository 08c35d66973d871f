"""The gas-path thermodynamics a network selected (`gas_model:`) and the node properties built on it.

Every gas-path node and element of a network uses one gas model (docs/gas-thermo.md): nasa-frozen
(the default, fuel jet-a), perfect, two-gas (a cold and a hot section) or equilibrium. The model
is built once per layout from the loader's settings (`network.gas_model`).

Node properties are evaluated for the whole gas-path domain at once (one polynomial call per
section, whatever the node count), because a gas model call costs far more per call than per point:

    h     total specific enthalpy h(Tt, far) [J/kg] on the model's datum
    cp, R, gamma at (Tt, far)
    x     fuel mass fraction far / (1 + far) (the conserved composition variable)

Sections only matter for the two-gas model: a node's `section` parameter (cold or hot) picks the
gas of its stream (Mattingly's cp_c/gamma_c before the burner, cp_t/gamma_t after it).
"""

from __future__ import annotations

import numpy as np

from hitecc.library.gas.thermo import get_gas_model

P_STD = 101325.0  # Pa: reference pressure of corrected flow and speed (sea-level standard day)
T_STD = 288.15  # K
SECTION_CODES = ("cold", "hot")


def network_gas(layout):
    """The gas model of the layout's network (built once)."""
    model = layout.__dict__.get("_gas_model")
    if model is None:
        spec = dict(layout.network.gas_model)
        model = get_gas_model(spec.pop("model"), **spec)
        layout._gas_model = model
    return model


def is_sensible(model) -> bool:
    """True for the constant-property models, whose enthalpy is cp T (no heat of formation): a burner
    then adds the fuel's heating value explicitly."""
    return model.name in ("perfect", "two-gas")


def domain_sections(layout) -> list[tuple[str, np.ndarray]]:
    """(section, gas-path node indices) over every gas-path node group (computed once)."""
    found = layout.__dict__.get("_gaspath_sections")
    if found is None:
        found = layout._gaspath_sections = list(layout.domain_nodes_by("gaspath", "section").items())
    return found


def section_array(layout) -> np.ndarray:
    """0 (cold) / 1 (hot) per gas-path node."""
    codes = layout.__dict__.get("_gaspath_section_codes")
    if codes is None:
        codes = np.zeros(layout.domain_sizes["gaspath"], dtype=int)
        for name, nodes in domain_sections(layout):
            codes[nodes] = SECTION_CODES.index(name)
        layout._gaspath_section_codes = codes
    return codes


def gaspath_properties(ctx) -> dict[str, np.ndarray]:
    """h, cp, R, gamma, x of every gas-path node of this evaluation (computed once per evaluation,
    and reused while the node states have not moved: most finite-difference columns do not move them)."""
    props = ctx.props["gaspath"]
    if "h" in props:
        return props
    layout = ctx.layout
    idx = layout.across_idx["gaspath"]
    Pt, Tt, far = ctx.y[idx["Pt"]], ctx.y[idx["Tt"]], ctx.y[idx["far"]]
    key = Tt.tobytes() + far.tobytes() + Pt.tobytes()
    memo = layout.__dict__.get("_gaspath_props_memo")
    if memo is not None and memo[0] == key:
        props.update({k: v.copy() for k, v in memo[1].items()})
        return props
    model = network_gas(layout)
    size = layout.domain_sizes["gaspath"]
    out = {k: np.full(size, np.nan) for k in ("h", "cp", "R")}
    # a NaN or negative iterate is clipped for the property call only (Newton's line search rejects it)
    far_c = np.maximum(far, 0.0)
    Tt_c = np.minimum(np.maximum(Tt, 50.0), 6000.0)
    for name, nodes in domain_sections(layout):
        gas = model.section(name)
        p = Pt[nodes] if model.needs_pressure else None
        out["h"][nodes], out["cp"][nodes], out["R"][nodes] = gas.h_cp_R(Tt_c[nodes], far_c[nodes], p)
    out["gamma"] = out["cp"] / (out["cp"] - out["R"])
    out["x"] = far / (1.0 + far)
    props.update(out)
    layout._gaspath_props_memo = (key, {k: v.copy() for k, v in out.items()})
    return props


def port_gas(v, port: str):
    """The gas model section of the node on `port`, per instance: a list of (gas, instance indices)."""
    layout = v.ctx.layout
    model = network_gas(layout)
    if model.name != "two-gas":
        return [(model, slice(None))]
    codes = section_array(layout)[v.group.port_nodes[port]]
    return [(model.section(name), np.flatnonzero(codes == k)) for k, name in enumerate(SECTION_CODES)
            if (codes == k).any()]


def by_section(v, port: str, fn, n: int, *arrays) -> np.ndarray:
    """fn(gas, *arrays[sel]) evaluated per section of `port`'s node and gathered into one array (with one
    section, fn's own array: read-only if fn memoises it)."""
    groups = port_gas(v, port)
    if len(groups) == 1:
        value = np.asarray(fn(groups[0][0], *arrays), dtype=float)
        return value if value.shape == (n,) else value * np.ones(n)
    out = np.empty(n)
    for gas, sel in groups:
        out[sel] = fn(gas, *(np.broadcast_to(a, (n,))[sel] for a in arrays))
    return out

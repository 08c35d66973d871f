"""Liquid node models: junction, rigid volume (storage), boundary.

All carry pressure p and specific enthalpy h and publish the fluid's
properties (T, rho, cp, mu, k) for the elements on their ports.
"""

from __future__ import annotations

import numpy as np

from hitecc.errors import DomainError
from hitecc.library.liquid.fluids import FLUIDS, ConstantLiquid, fluid
from hitecc.model.component import Component
from hitecc.model.declarations import Equation, Input, Param, Unknown
from hitecc.model.registry import register


def enthalpy_scale(params) -> np.ndarray:
    """Nominal enthalpy of a node: 1e5 J/kg, or a twentieth of a real fluid's table span where that is
    larger (hydrogen's enthalpy spans about 14 MJ/kg; Newton and error control need that scale)."""
    names = [str(n) for n in np.atleast_1d(params["fluid"])]
    spans = {n: np.ptp(getattr(FLUIDS[n], "h_range", (0.0, 0.0))) if n in FLUIDS else 0.0 for n in set(names)}
    return np.array([max(1e5, spans[n] / 20.0) for n in names])


SLOPE_STEP = 1e-6  # relative step of the tables' central differences (`property_slopes`)


def property_slopes(ctx, name: str) -> tuple[np.ndarray, np.ndarray]:
    """(d name/dp at constant h, d name/dh at constant p) at every liquid node of evaluation `ctx`, for
    the analytic Jacobians. Density's are the published drho_dp, drho_dh; the linearised liquid's
    others are exact (constants; T = T_ref + h/cp); a table's come from central differences of the
    table itself (its interpolant is C1), one call for every property and node of the evaluation, as
    the tables publish no others."""
    if name == "rho":
        props = ctx.props["liquid"]
        return props["drho_dp"], props["drho_dh"]
    slopes = ctx.__dict__.get("_liquid_slopes")
    if slopes is None:
        slopes = ctx._liquid_slopes = _table_slopes(ctx)
    return slopes[name]


def _table_slopes(ctx) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    layout = ctx.layout
    size = layout.domain_sizes["liquid"]
    names = {key for key in ctx.props["liquid"] if key != "p_vap"}  # (the fluid model's, as published)
    slopes = {key: (np.zeros(size), np.zeros(size)) for key in names}
    p_all = ctx.y[layout.across_idx["liquid"]["p"]]
    h_all = ctx.y[layout.across_idx["liquid"]["h"]]
    for model, nodes in _LiquidNode.domain_fluids(layout):
        if isinstance(model, ConstantLiquid):
            slopes["T"][1][nodes] = 1.0 / model.cp
            continue
        p, h = p_all[nodes], h_all[nodes]
        dp, dh = SLOPE_STEP * np.maximum(np.abs(p), 1e5), SLOPE_STEP * np.maximum(np.abs(h), 1e5)
        k = len(nodes)
        try:
            q = model.properties(np.concatenate([p + dp, p - dp, p, p]), np.concatenate([h, h, h + dh, h - dh]))
            for key in names & q.keys():
                slopes[key][0][nodes] = (q[key][:k] - q[key][k:2 * k]) / (2.0 * dp)
                slopes[key][1][nodes] = (q[key][2 * k:3 * k] - q[key][3 * k:]) / (2.0 * dh)
        except DomainError:  # at a table edge: one-sided, into the table
            q = model.properties(np.concatenate([p, p - dp, p]), np.concatenate([h, h, h - dh]))
            for key in names & q.keys():
                slopes[key][0][nodes] = (q[key][:k] - q[key][k:2 * k]) / dp
                slopes[key][1][nodes] = (q[key][:k] - q[key][2 * k:]) / dh
    return slopes


class _LiquidNode(Component):
    kind = "node"
    domain = "liquid"
    params = {"fluid": Param(choices=tuple(FLUIDS), default="water", doc="fluid name")}

    @staticmethod
    def fluid_groups(group) -> list[tuple[object, np.ndarray]]:
        """(fluid model, instance indices) per fluid used by the group, computed once."""
        groups = group.cache.get("fluids")
        if groups is None:
            names = group.params["fluid"]
            groups = []
            for name in np.unique(names):
                sel = np.flatnonzero(names == name)
                try:
                    groups.append((fluid(name), sel))
                except ModuleNotFoundError as exc:  # a real fluid without its optional dependency: the user's to fix
                    raise group.error(int(sel[0]), str(exc), param="fluid",
                                      allowed="a fluid this installation has (water needs nothing), or the "
                                              "package the message names") from None
            group.cache["fluids"] = groups
        return groups

    @classmethod
    def validate(cls, group) -> None:
        """The fluid models load (a real fluid's table needs CoolProp the first time): a missing optional
        dependency is the user's to fix, located at the node's `fluid`."""
        cls.fluid_groups(group)

    @classmethod
    def unknown_bounds(cls, group) -> dict:
        """Enthalpy stays within the fluid model's temperature range (keeps Newton in it)."""
        lo, hi = np.empty(group.n), np.empty(group.n)
        for model, sel in cls.fluid_groups(group):
            h_range = getattr(model, "h_range", None)  # over the model's whole pressure range
            lo[sel], hi[sel] = h_range if h_range is not None else (model.h_from_T(1e5, model.T_min),
                                                                     model.h_from_T(1e5, model.T_max))
        return {"h": (lo, hi)}

    @staticmethod
    def domain_fluids(layout) -> list[tuple[object, np.ndarray]]:
        """(fluid model, liquid-domain node indices) over every liquid node group, computed once."""
        found = layout.__dict__.get("_liquid_fluids")
        if found is None:
            found = [(fluid(name), nodes) for name, nodes in layout.domain_nodes_by("liquid", "fluid").items()]
            layout._liquid_fluids = found
        return found

    @classmethod
    def _one_fluid_in_order(cls, layout) -> bool:
        """Whether the liquid domain has one fluid and its nodes are the domain's in order (computed once)."""
        whole = layout.__dict__.get("_liquid_one_fluid")
        if whole is None:
            fluids = cls.domain_fluids(layout)
            whole = layout._liquid_one_fluid = len(fluids) == 1 and np.array_equal(
                fluids[0][1], np.arange(layout.domain_sizes["liquid"]))
        return whole

    def properties(self, v) -> None:
        """Fluid properties of every liquid node, one table call per fluid for the whole domain (the
        first liquid group of an evaluation computes them; a table call costs far more per call than
        per point)."""
        props = v.ctx.props["liquid"]
        if "T" not in props:
            layout = v.ctx.layout
            p_all = v.ctx.y[layout.across_idx["liquid"]["p"]]
            h_all = v.ctx.y[layout.across_idx["liquid"]["h"]]
            # The properties are a function of (p, h) alone: a finite-difference column that moves no
            # liquid state (about half of a Jacobian's columns, every d/dyd one) reuses the last evaluation's.
            # The arrays are shared read-only (by the memo, and by partial evaluations built on this one:
            # hitecc.assembly.partial); every reader takes a gathered copy.
            # States are compared bit for bit (bytes: cheaper than np.array_equal; equal bits, equal properties).
            memo = layout.__dict__.get("_liquid_props_memo")
            batch = layout.__dict__.get("_liquid_props_batch")
            state = (p_all.tobytes(), h_all.tobytes())
            found = batch.get(state) if batch else None
            if found is not None:  # computed with the other columns of a Jacobian (`prefetch_properties`)
                props.update(found)
            elif memo is not None and memo[0] == state:
                props.update(memo[1])
            else:
                size = layout.domain_sizes["liquid"]
                fluids = self.domain_fluids(layout)
                whole = self._one_fluid_in_order(layout)
                for model, nodes in fluids:
                    values_of = model.properties(p_all[nodes], h_all[nodes]) if not whole else \
                        model.properties(p_all, h_all)  # one fluid, nodes in order: no scatter
                    for key, values in values_of.items():
                        if whole:
                            props[key] = values
                        else:
                            props.setdefault(key, np.full(size, np.nan))[nodes] = values
                    saturation = getattr(model, "saturation_pressure", None)
                    if saturation is not None:  # for pump NPSH (NaN above the critical temperature)
                        if whole:
                            props["p_vap"] = np.asarray(saturation(props["T"]), dtype=float)
                        else:
                            props.setdefault("p_vap", np.full(size, np.nan))[nodes] = saturation(props["T"][nodes])
                for values in props.values():
                    values.flags.writeable = False
                layout._liquid_props_memo = (state, dict(props))
        v.output("T", v.prop("T"))
        v.output("rho", v.prop("rho"))

    @classmethod
    def prefetch_properties(cls, layout, base, states: list[np.ndarray]) -> None:
        """The liquid properties at each of `states` (unknown vectors of a Jacobian's columns, differing
        from the evaluation `base` in a few nodes) with one table call per fluid for the changed nodes
        of all of them; `properties` finds them by the states' (p, h). A node's properties depend on
        its own (p, h) alone and the tables compute each point independently of the others in the call
        (library/liquid/real_fluids.py), so these are the numbers a call per state gives, to the last
        bit (tests/unit/assembly/test_partial_evaluation.py)."""
        p_idx, h_idx = layout.across_idx["liquid"]["p"], layout.across_idx["liquid"]["h"]
        p0, h0 = base.y[p_idx], base.y[h_idx]
        base_props = base.props["liquid"]
        keys, changed, p_parts, h_parts = [], [], [], []
        for y in states:
            p_all, h_all = y[p_idx], y[h_idx]
            nodes = np.flatnonzero((p_all != p0) | (h_all != h0))
            keys.append((p_all.tobytes(), h_all.tobytes()))
            changed.append(nodes)
            p_parts.append(p_all[nodes])
            h_parts.append(h_all[nodes])
        which = np.concatenate(changed)  # the domain node of each point of the batch
        p_b, h_b = np.concatenate(p_parts), np.concatenate(h_parts)
        values: dict[str, np.ndarray] = {key: np.full(len(which), np.nan) for key in base_props}
        for model, nodes in cls.domain_fluids(layout):
            sel = np.flatnonzero(np.isin(which, nodes))
            if not len(sel):
                continue
            for key, v in model.properties(p_b[sel], h_b[sel]).items():
                values[key][sel] = v
            saturation = getattr(model, "saturation_pressure", None)
            if saturation is not None:
                values["p_vap"][sel] = saturation(values["T"][sel])
        found, start = {}, 0
        for key, nodes in zip(keys, changed, strict=True):
            props = {}
            for name, arr in base_props.items():
                arr = arr.copy()
                arr[nodes] = values[name][start:start + len(nodes)]
                arr.flags.writeable = False
                props[name] = arr
            found[key] = props
            start += len(nodes)
        layout._liquid_props_batch = found

    checks_state = True

    @classmethod
    def needs_state_check(cls, group) -> bool:
        return any(model.limited for model, _ in cls.fluid_groups(group))

    def state_violations(self, v) -> list[tuple[int, str]]:
        """Nodes whose fluid would boil or whose state left the fluid model's tables."""
        boils, outside, any_flagged = self._state_flags(v.ctx)
        if not any_flagged:  # the usual case: no liquid node of the domain is flagged
            return []
        p, h = v["p"], v["h"]
        nodes = v.group.domain_nodes
        found = []
        for model, sel in self.fluid_groups(v.group):
            if not model.limited:
                continue
            for label, mask in (("would boil", boils[nodes[sel]]),
                                ("is outside the fluid model's range", outside[nodes[sel]])):
                for k in np.flatnonzero(mask):
                    i = int(sel[k])
                    found.append((i, f"fluid {model.name} {label}: {model.describe(p[i:i + 1], h[i:i + 1])}"))
        return found

    def _state_flags(self, ctx) -> tuple[np.ndarray, np.ndarray, bool]:
        """(would boil, outside the tables, whether any node is either) for every liquid-domain node of
        this evaluation, one table call per fluid for the whole domain (computed by the first liquid
        group checked)."""
        flags = ctx.__dict__.get("_liquid_state_flags")
        if flags is None:
            layout = ctx.layout
            p_all = ctx.y[layout.across_idx["liquid"]["p"]]
            h_all = ctx.y[layout.across_idx["liquid"]["h"]]
            size = layout.domain_sizes["liquid"]
            boils, outside = np.zeros(size, dtype=bool), np.zeros(size, dtype=bool)
            for model, nodes in self.domain_fluids(layout):
                if model.limited:
                    boils[nodes] = model.boiling(p_all[nodes], h_all[nodes])
                    outside[nodes] = model.out_of_range(p_all[nodes], h_all[nodes])
            flags = ctx._liquid_state_flags = (boils, outside, bool(boils.any() or outside.any()))
        return flags

    def initial_values(self, v, init: dict) -> None:
        # Users give temperature; the unknown is enthalpy.
        for key, value in init.items():
            if key == "T":
                i = v.instance
                v.set_initial("h", fluid(v.group.params["fluid"][i]).h_from_T(init.get("p", v.get("p")), value))
            else:
                v.set_initial(key, value)


def _liquid_outputs():
    from hitecc.model.declarations import Output
    return {"T": Output("K", 300.0, "temperature"), "rho": Output("kg/m^3", 1000.0, "density")}


@register("liquid-junction")
class LiquidJunction(_LiquidNode):
    """Liquid junction: no storage. It is also the splitter and the mixer.

    Ports: any number of liquid element ports.
    Mixing: each element carries its upstream enthalpy (smoothed upwinding), so the energy balance
    gives the mass-weighted mixed enthalpy h = sum(m_i h_i) / sum(m_i) over the inflows, and every
    outflow leaves at that h (a splitter); tests/validation/test_liquid_fuel_parts.py checks it.
    Unknowns: p [Pa], h [J/kg] (algebraic).
    Equations: mass  sum(m_dot into elements) = 0;
               energy sum(H_dot into elements) = 0.
    Parameters: fluid.
    """

    carried = {"h": "energy"}
    balance_sources = {"mass": ("m_dot",), "energy": ("H_dot",)}
    unknowns = {"p": Unknown("Pa", 1e5), "h": Unknown("J/kg", enthalpy_scale)}
    equations = {"mass": Equation("kg/s", 1.0), "energy": Equation("W", 1e5)}
    outputs = _liquid_outputs()

    def evaluate(self, v) -> None:
        v.residual("mass", v.inflow("m_dot"))
        v.residual("energy", v.inflow("H_dot"))

    jacobian_entries = (("mass", "inflow(m_dot)"), ("energy", "inflow(H_dot)"))

    def jacobian(self, v) -> list:
        return [1.0, 1.0]


@register("liquid-volume")
class LiquidVolume(_LiquidNode):
    """Rigid liquid-filled volume (a tank, a manifold): mass and energy storage.

    Unknowns: p [Pa], h [J/kg] (differential; `trim: freeze` holds both).
    Equations: mass   V (drho/dp dp/dt + drho/dh dh/dt) + sum(m_dot out) = 0;
               energy rho V dh/dt - V dp/dt + sum(H_dot out) - h sum(m_dot out) = 0
               (from d(m u)/dt with u = h - p/rho and the mass balance).
    Parameters: volume [m^3] (> 0), fluid.
    """

    params = {**_LiquidNode.params, "volume": Param("m^3", bounds=(0.0, None), strictly_positive=True,
                                                     doc="liquid volume")}
    carried = {"h": "energy"}
    balance_sources = {"mass": ("m_dot",), "energy": ("H_dot", "m_dot")}
    unknowns = {"p": Unknown("Pa", 1e5, differential=True),
                "h": Unknown("J/kg", enthalpy_scale, differential=True)}
    equations = {"mass": Equation("kg/s", 1.0), "energy": Equation("W", 1e5)}
    outputs = _liquid_outputs()

    def evaluate(self, v) -> None:
        vol = v["volume"]
        m_out = v.inflow("m_dot")
        v.residual("mass", vol * (v.prop("drho_dp") * v.der("p") + v.prop("drho_dh") * v.der("h")) + m_out)
        v.residual("energy", v.prop("rho") * vol * v.der("h") - vol * v.der("p")
                   + v.inflow("H_dot") - v["h"] * m_out)

    jacobian_entries = (("mass", "der(p)"), ("mass", "der(h)"), ("mass", "p"), ("mass", "h"),
                        ("mass", "inflow(m_dot)"),
                        ("energy", "der(p)"), ("energy", "der(h)"), ("energy", "p"), ("energy", "h"),
                        ("energy", "inflow(H_dot)"), ("energy", "inflow(m_dot)"))

    def jacobian(self, v) -> list:
        """The balances above differentiated; the density slopes' own slopes (d drho_dp/dp, ...) from
        `property_slopes` (zero for the linearised liquid)."""
        vol, nodes = v["volume"], v.group.domain_nodes
        dp_dt, dh_dt = v.der("p"), v.der("h")
        rho_p, rho_h = v.prop("drho_dp"), v.prop("drho_dh")
        rho_pp, rho_ph = (s[nodes] for s in property_slopes(v.ctx, "drho_dp"))
        rho_hp, rho_hh = (s[nodes] for s in property_slopes(v.ctx, "drho_dh"))
        return [vol * rho_p, vol * rho_h, vol * (rho_pp * dp_dt + rho_hp * dh_dt),
                vol * (rho_ph * dp_dt + rho_hh * dh_dt), 1.0,
                -vol, v.prop("rho") * vol, rho_p * vol * dh_dt, rho_h * vol * dh_dt - v.inflow("m_dot"),
                1.0, -v["h"]]


@register("liquid-boundary")
class LiquidBoundary(_LiquidNode):
    """Liquid pressure and temperature boundary (a reservoir of fixed state).

    Unknowns: p, h. Equations: p = p_set; h = h(p_set, T_set). It absorbs any flow.
    Inputs: p [Pa], T [K] (constants or schedules).
    """

    inputs = {"p_set": Input("Pa", bounds=(0.0, None), doc="boundary pressure (absolute)"),
              "T_set": Input("K", bounds=(0.0, None), doc="boundary temperature")}
    boundary_keys = {"p": "p_set", "T": "T_set"}
    actuated = "p_set"
    carried = {"h": "h_fixed"}
    balance_equations = ()
    unknowns = {"p": Unknown("Pa", 1e5), "h": Unknown("J/kg", enthalpy_scale)}
    equations = {"p_fixed": Equation("Pa", 1e5), "h_fixed": Equation("J/kg", 1e5)}
    outputs = _liquid_outputs()

    def evaluate(self, v) -> None:
        T_set, p_set = v["T_set"], v["p_set"]
        # boundary states are mostly constant or piecewise-constant schedules: h_set from the last call
        # when they have not changed (a table call costs far more than the comparison)
        memo = v.group.cache.get("h_set")
        if memo is not None and np.array_equal(memo[0], p_set) and np.array_equal(memo[1], T_set):
            h_set = memo[2].copy()
        else:
            h_set = np.empty(v.n)
            for model, sel in self.fluid_groups(v.group):
                h_set[sel] = model.h_from_T(p_set[sel], T_set[sel])
            v.group.cache["h_set"] = (np.array(p_set, dtype=float), np.array(T_set, dtype=float), h_set.copy())
        v.residual("p_fixed", v["p"] - v["p_set"])
        v.residual("h_fixed", v["h"] - h_set)

    # p_set and T_set set h_set through the fluid model: a boundary whose inputs read variables is
    # left to finite differences (those inputs are not listed here)
    jacobian_entries = (("p_fixed", "p"), ("h_fixed", "h"))

    def jacobian(self, v) -> list:
        return [1.0, 1.0]

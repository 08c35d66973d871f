"""The flat differential-algebraic system F(t, y, yd) = 0 the solvers see.

It evaluates every group's kernel once per residual call (nodes' properties,
then elements and control blocks, then node balances, then promoted
outputs), gives coloured finite-difference Jacobians on the declared
pattern, and exposes event functions and actions. Solvers use only this
object's methods and arrays; they never see a component.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from hitecc.assembly import analytic as analytic_blocks
from hitecc.assembly import design
from hitecc.assembly.fdjac import ColouredFD, restrict
from hitecc.assembly.layout import Layout
from hitecc.assembly.partial import PartialEvaluator
from hitecc.assembly.pattern import build_pattern
from hitecc.assembly.sampled import group_unknowns, is_due, sample_times, sample_update
from hitecc.assembly.view import EvalContext, View
from hitecc.errors import DomainError, InputError, WorstResidual


class EventState:
    """What an event action may touch: the instance's mode and unknowns."""

    def __init__(self, group, y: np.ndarray):
        self.group = group
        self.y = y
        self.mode = group.mode

    def get(self, unknown: str, index: int) -> float:
        return float(self.y[self.group.unknown_idx[unknown][index]])

    def set(self, unknown: str, index: int, value: float) -> None:
        self.y[self.group.unknown_idx[unknown][index]] = value

    def param(self, name: str, index: int):
        return self.group.params[name][index]


class System:
    def __init__(self, layout: Layout, analytic: bool = True, jacobians: bool = True):
        """`analytic`: use the element types' analytic Jacobian blocks (False: finite differences for
        every entry, the reference the hybrid Jacobian is tested against). Without `jacobians` the
        system only evaluates (a batched Jacobian's replica: hitecc.assembly.replica): no pattern, no
        colourings."""
        self.layout = layout
        self.n = layout.n_unknowns
        self.unknown_names = layout.unknown_names
        self.scale = layout.scale
        self.residual_scale = layout.residual_scale
        self.differential = np.zeros(self.n, dtype=bool)
        self.freeze = np.zeros(self.n, dtype=bool)
        self.lower = np.full(self.n, -np.inf)
        self.upper = np.full(self.n, np.inf)
        self._set_unknown_attributes()
        design.set_bounds(self)
        self.carried_unknowns = np.zeros(self.n, dtype=bool)
        self.carried_rows = np.zeros(layout.n_equations, dtype=bool)
        self.carried_pairs: list[tuple[np.ndarray, np.ndarray]] = []  # (unknowns, their balance rows)
        for g in layout.groups:
            for uname, ename in g.cls.carried.items():
                self.carried_unknowns[g.unknown_idx[uname]] = True
                self.carried_rows[g.eq_rows[ename]] = True
                self.carried_pairs.append((np.asarray(g.unknown_idx[uname]), np.asarray(g.eq_rows[ename])))
        self.pattern = build_pattern(layout) if jacobians else None
        if jacobians:
            self._set_jacobian_blocks(analytic)
        self.n_colours = self.fd_full.n_colours if jacobians else 0
        self.residual_evaluations = 0
        self.jacobian_evaluations = 0
        self.node_groups = [g for g in layout.groups if g.kind == "node"]
        self.other_groups = [g for g in layout.groups if g.kind != "node"]
        self.sampled_groups = [g for g in layout.groups if g.sample_rate]
        self._sampled_rows = [group_unknowns(g) for g in self.sampled_groups]
        self.state_checked = [g for g in layout.groups if g.cls.needs_state_check(g)]
        self.hold = False  # True in the transient: sampled blocks held between samples
        self.held = np.zeros(self.n)
        # Event functions come from the groups that declare events; node groups' kernels need every
        # element's flows, so an event on a node group means evaluating everything.
        self._event_groups = [g for g in self.other_groups if g.event_ids]
        self._events_need_all = any(g.event_ids for g in self.node_groups)
        # ... and those node groups' properties that the event groups' ports read
        event_domains = {domain for g in self._event_groups for port, domain in g.port_domain.items()
                         if g.cls.event_ports is None or port in g.cls.event_ports}
        self._event_property_groups = [g for g in self.node_groups if g.domain in event_domains]
        self._last_residual = None  # (t, y, yd, discrete state, F) of the last `residual` call
        self._switched_groups = [g for g in layout.groups if len(g.cls.modes) > 1]
        # finite-difference columns re-evaluate only what they reach (hitecc.assembly.partial), or all of
        # a Jacobian's columns are one evaluation of a replica of the network (hitecc.assembly.replica)
        self.partial_jacobians = True
        self.batched_jacobians = True
        self._partial_evaluator = None
        self._batched_fd = None  # BatchedFD once built; False where it is not available
        self.batched_unavailable = ""  # why not, if so

    def _set_unknown_attributes(self) -> None:
        for group in self.layout.groups:
            for uname, decl in group.cls.unknowns.items():
                idx = group.unknown_idx[uname]
                lo, hi = decl.bounds
                if group.kind == "node":
                    var = next(v for v in self.layout.domains[group.domain].across if v.name == uname)
                    lo, hi = var.bounds
                self.lower[idx] = -np.inf if lo is None else lo
                self.upper[idx] = np.inf if hi is None else hi
                extra = group.cls.unknown_bounds(group).get(uname)
                if extra is not None:
                    self.lower[idx] = np.maximum(self.lower[idx], extra[0])
                    self.upper[idx] = np.minimum(self.upper[idx], extra[1])
                if decl.differential:
                    self.differential[idx] = True
                    for i, spec in enumerate(group.specs):
                        mode = spec.trim.get(uname, spec.trim.get("*", decl.trim))
                        self.freeze[idx[i]] = mode == "freeze"

    # -- evaluation ---------------------------------------------------------
    def evaluate(self, t: float, y: np.ndarray, yd: np.ndarray, want_events: bool = False,
                 want_outputs: bool = True, log_flows: bool = False,
                 schedule_values: np.ndarray | None = None) -> EvalContext:
        """One full evaluation; `log_flows` keeps each group's port flows (a base for partial ones);
        `schedule_values` stand in for the schedules at t (EvalContext)."""
        self.residual_evaluations += 1
        ctx = self._context(t, y, yd, want_events, want_outputs, schedule_values=schedule_values)
        if log_flows:
            ctx.flow_log = {}
        for g in self.node_groups:
            g.component.properties(View(ctx, g))
        for g in self.other_groups:
            g.component.evaluate(View(ctx, g))
        for g in self.node_groups:
            g.component.evaluate(View(ctx, g))
        self.finish(ctx, y)
        return ctx

    def _context(self, t: float, y: np.ndarray, yd: np.ndarray, want_events: bool, want_outputs: bool,
                 events_only: bool = False, schedule_values: np.ndarray | None = None) -> EvalContext:
        """An evaluation's context, the design point's varied parameters written into their groups first
        and, during the design trim, its input conditions held (design.hold_conditions)."""
        if self.layout.design_unknowns:
            design.apply(self.layout, y)
        ctx = EvalContext(self.layout, t, y, yd, want_events, want_outputs, schedule_values)
        if self.layout.design_unknowns:
            ctx.schedule_values = design.hold_conditions(self.layout, ctx.schedule_values)
        ctx.events_only = events_only
        return ctx

    def finish(self, ctx: EvalContext, y: np.ndarray) -> None:
        """The rows no component writes: held sampled blocks, promoted outputs, design-point rows (shared
        by full and partial evaluations)."""
        if self.hold:
            self._hold_sampled(ctx)
        for p in self.layout.promotions:
            ctx.r[p.row] = y[p.unknown] - ctx.outputs[p.gid][p.name][p.instance]
        if self.layout.design_unknowns:
            design.residuals(self.layout, y, ctx.r)

    def check_states(self, t: float, y: np.ndarray, yd: np.ndarray, ctx: EvalContext | None = None) -> None:
        """Raise a located InputError if an accepted state is outside a model's validity range
        (`ctx`: an evaluation at that state, if the caller has one)."""
        if not self.state_checked:
            return
        ctx = ctx if ctx is not None else self.evaluate(t, y, yd, want_outputs=False)
        for g in self.state_checked:
            violations = g.component.state_violations(View(ctx, g))
            if violations:
                raise self.state_error(t, g, *violations[0])

    @staticmethod
    def state_error(t: float, group, index: int, what: str) -> InputError:
        """The located error of instance `index` of `group` whose state at t is outside its model's range."""
        return group.error(index, f"at t = {t:.6g} s: {what}")

    def _hold_sampled(self, ctx: EvalContext) -> None:
        for g, (idx, rows) in zip(self.sampled_groups, self._sampled_rows, strict=True):
            diff = self.differential[idx]
            ctx.r[rows] = np.where(diff, ctx.yd[idx] * self.scale[idx], ctx.y[idx] - self.held[idx])
            if ctx.events is not None:
                for ids in g.event_ids.values():
                    ctx.events[ids] = -1.0

    def start_hold(self, y: np.ndarray) -> None:
        """Enter the transient: sampled blocks hold their trimmed values until their first sample."""
        self.held = y.copy()
        self.hold = bool(self.sampled_groups)

    def sample_breakpoints(self, t0: float, t_end: float) -> list[float]:
        return sorted({t for g in self.sampled_groups for t in sample_times(g.sample_rate, t0, t_end)})

    def at_breakpoint(self, t: float, y: np.ndarray, yd: np.ndarray) -> np.ndarray:
        """Advance every sampled block due at t by one sample; returns the updated y."""
        for g, (idx, _rows) in zip(self.sampled_groups, self._sampled_rows, strict=True):
            if is_due(t, g.sample_rate):
                self.hold = False
                y = sample_update(self, g, t, y, 1.0 / g.sample_rate)
                self.hold = True
                self.held[idx] = y[idx]
        return y

    def residual(self, t: float, y: np.ndarray, yd: np.ndarray) -> np.ndarray:
        """F(t, y, yd), without the event functions: a Newton iterate is hardly ever the point the
        integrator asks them at (the accepted state is the last iterate plus its correction: 31 of
        562 asks on the turbojet's transient), and they cost ~9 % of an evaluation there."""
        ctx = self.evaluate(t, y, yd, want_outputs=False)
        self._last_residual = (ctx.t, y.copy(), yd.copy(), self._discrete_state(), ctx.r.copy())
        return ctx.r

    def last_residual_at(self, t: float, y: np.ndarray, yd: np.ndarray) -> np.ndarray | None:
        """F of the last `residual` call if it was at this very point (and discrete state), else None:
        a trim's rate check starts at the point its Newton iteration has just evaluated."""
        last = self._last_residual
        if (last is not None and last[0] == float(t) and np.array_equal(last[1], y) and np.array_equal(last[2], yd)
                and last[3] == self._discrete_state()):
            return last[4].copy()
        return None

    def _discrete_state(self) -> tuple:
        """What besides (t, y, yd) the equations depend on: modes and the sampled blocks' holds."""
        return (self.layout.mode_state.tobytes(), *(g.mode.tobytes() for g in self._switched_groups),
                self.hold, self.held.tobytes() if self.hold else b"", getattr(self.layout, "design_active", False))

    def _component_events(self, t: float, y: np.ndarray, yd: np.ndarray) -> np.ndarray:
        """The component event functions at (t, y, yd), from the groups with events only (and the
        properties of the nodes on their ports). Kernels read unknowns, inputs (unknowns, schedules,
        modes) and the node properties of their ports, never another element's results, so the values
        are the same as a full evaluation's (tests/unit/assembly/test_partial_evaluation.py)."""
        layout = self.layout
        if self._events_need_all or layout.design_active or layout.design_conditions_held:
            # a design solve in progress holds input values (design.hold_conditions): the full path
            return self.evaluate(t, y, yd, want_events=True, want_outputs=False).events
        self.residual_evaluations += 1
        ctx = self._context(t, y, yd, True, False, events_only=True)
        for g in self._event_property_groups:
            g.component.properties(View(ctx, g))
        for g in self._event_groups:
            g.component.evaluate(View(ctx, g))
        if self.hold:
            self._hold_sampled(ctx)
        return ctx.events

    def _set_jacobian_blocks(self, analytic: bool) -> None:
        """The Jacobians' finite-difference colourings and, where element types provide them, the
        analytic blocks (hitecc.assembly.analytic): the differences then measure only the rest."""
        self.analytic = analytic_blocks.build(self.layout, restrict(self.pattern, None),
                                              restrict(self.pattern, self.differential),
                                              self.differential) if analytic else None
        self._frozen = frozenset() if self.analytic is None else self.analytic.frozen
        measured = None if self.analytic is None else self.analytic.fd_pattern
        full = ColouredFD(self.pattern, measured=measured)
        diff = ColouredFD(self.pattern, self.differential, measured=measured)
        self.fd_full, self.fd_diff = full, diff
        self._diff_entries = np.flatnonzero(self.differential[full.cols])  # full data of the diff pattern

    def _batched(self):
        """The BatchedFD of this system, or None (turned off, the reference path of `partial_jacobians`
        = False, too large to pay, or a network the replica cannot map: `batched_unavailable` says)."""
        if not (self.batched_jacobians and self.partial_jacobians) or self._batched_fd is False:
            return None
        if self._batched_fd is None:
            from hitecc.assembly.replica import BatchedFD
            try:
                self._batched_fd = BatchedFD(self)
            except (ValueError, InputError) as exc:
                self._batched_fd, self.batched_unavailable = False, str(exc)
                return None
        return self._batched_fd

    def cheap_jacobians(self) -> bool:
        """Whether a Jacobian costs about one evaluation here (its columns in one replica evaluation)."""
        return self._batched() is not None

    def _try_batched(self, compute):
        """compute(BatchedFD) if there is one (counted as one evaluation), else None; None too if a
        column's point is out of domain (the colour by colour path then steps the other way there)."""
        batched = self._batched()
        if batched is None:
            return None
        self.residual_evaluations += 1
        try:
            return compute(batched)
        except DomainError:
            return None

    def _partial(self):
        if self._partial_evaluator is None:
            self._partial_evaluator = PartialEvaluator(self)
        return self._partial_evaluator

    def _column_plans(self, kind, fd, moves: np.ndarray):
        """colour -> what that colour's evaluation re-runs: the groups its columns reach, or (with
        `partial_jacobians` off) every group; the analytic element groups never (they are frozen)."""
        pe = self._partial()
        if not self.partial_jacobians:
            return lambda c: pe.full_plan(self._frozen)
        return lambda c: pe.plan((kind, c), fd.columns[c], moves, self._frozen)

    def _with_analytic(self, jac: sp.csc_matrix, analytic_data: np.ndarray | None) -> sp.csc_matrix:
        if analytic_data is not None:
            jac.data += analytic_data
        return jac

    def jacobians(self, t: float, y: np.ndarray, yd: np.ndarray) -> tuple[sp.csc_matrix, sp.csc_matrix]:
        """(dF/dy, dF/dyd): the analytic blocks plus coloured finite differences for the rest (each
        colour re-evaluating only the groups its columns reach, unless `partial_jacobians` is off:
        hitecc.assembly.partial)."""
        self.jacobian_evaluations += 1
        pair = self._try_batched(lambda b: b.jacobians(t, y, yd))
        if pair is not None:
            return pair
        if not self.partial_jacobians and self.analytic is None:
            r0 = self.residual(t, y, yd)
            jy = self.fd_full.compute(lambda x: self.residual(t, x, yd), y, r0, self.scale)
            jyd = self.fd_diff.compute(lambda x: self.residual(t, y, x), yd, r0, self.scale)
            return jy, jyd
        pe = self._partial()
        base = self.evaluate(t, y, yd, want_outputs=False, log_flows=True)
        moved, still = np.ones(self.n, bool), np.zeros(self.n, bool)
        fy, fyd = self.fd_full, self.fd_diff
        plan_y = self._column_plans("y", fy, moved)
        plan_yd = self._column_plans("yd", fyd, still)
        pe.prefetch(base, fy, y, self.scale, plan_y, lambda x: x)  # (the d/dyd columns move no state)
        jy = fy.compute(lambda x, c: pe.evaluate(base, plan_y(c), x, yd), y, base.r, self.scale, by_colour=True)
        jyd = fyd.compute(lambda x, c: pe.evaluate(base, plan_yd(c), y, x), yd, base.r, self.scale, by_colour=True)
        if self.analytic is not None:
            ay, ayd = self.analytic.values(base)
            jy, jyd = self._with_analytic(jy, ay), self._with_analytic(jyd, ayd)
        return jy, jyd

    def mixed_jacobian(self, t: float, y: np.ndarray, yd: np.ndarray, use_yd: np.ndarray) -> sp.csc_matrix:
        """Jacobian w.r.t. z where z_j = yd_j if use_yd[j] else y_j (trim and re-initialisation)."""
        self.jacobian_evaluations += 1
        z0 = np.where(use_yd, yd, y)
        jz = self._try_batched(lambda b: b.mixed(t, y, yd, use_yd))
        if jz is not None:
            self._last_mixed = (float(t), self._discrete_state(), np.array(use_yd, dtype=bool), jz)
            return jz

        if not self.partial_jacobians and self.analytic is None:
            def f(z):
                return self.residual(t, np.where(use_yd, y, z), np.where(use_yd, z, yd))

            return self.fd_full.compute(f, z0, f(z0), self.scale)
        pe = self._partial()
        y0, yd0 = np.where(use_yd, y, z0), np.where(use_yd, z0, yd)
        base = self.evaluate(t, y0, yd0, want_outputs=False, log_flows=True)
        moves = ~np.asarray(use_yd, dtype=bool)
        fd = self.fd_full
        plan_z = self._column_plans(moves.tobytes(), fd, moves)

        def fc(z, c):
            return pe.evaluate(base, plan_z(c), np.where(use_yd, y0, z), np.where(use_yd, z, yd0))

        pe.prefetch(base, fd, z0, self.scale, plan_z, lambda z: np.where(use_yd, y0, z))
        jz = fd.compute(fc, z0, base.r, self.scale, by_colour=True)
        if self.analytic is not None:
            ay, ayd = self.analytic.values(base)
            az = np.where(np.asarray(use_yd, dtype=bool)[fd.cols], 0.0, ay)  # the y columns' entries
            in_yd = np.asarray(use_yd, dtype=bool)[fd.cols[self._diff_entries]]
            az[self._diff_entries[in_yd]] = ayd[in_yd]
            jz = self._with_analytic(jz, az)
        self._last_mixed = (float(t), self._discrete_state(), np.array(use_yd, dtype=bool), jz)
        return jz

    def restart_jacobians(self, t: float, y: np.ndarray, yd: np.ndarray):
        """(dF/dy, dF/dyd) for the integrator's restart after an event, from the mixed Jacobian of the
        consistent initialisation just made at t (None if it made none there, in these modes).

        That Jacobian holds dF/dyd in the differential columns and dF/dy in the algebraic ones, at an
        iterate of the solve; only the differential columns of dF/dy are new (a colouring of those
        columns alone: 5 colours instead of 16 + 5 in the fuel networks). The pair is on the usual
        patterns, and the integrator treats it as a kept (possibly stale) one."""
        last = self.__dict__.get("_last_mixed")
        if (last is None or last[0] != float(t) or last[1] != self._discrete_state()
                or not np.array_equal(last[2], self.differential)):
            return None
        mixed = last[3]
        self.jacobian_evaluations += 1
        fd = self.fd_diff
        diff_entries = self._diff_entries  # mixed's entries in differential columns
        jy_diff = self._try_batched(lambda b: b.differential_columns(t, y, yd))
        if jy_diff is None and (self.partial_jacobians or self.analytic is not None):
            pe = self._partial()
            base = self.evaluate(t, y, yd, want_outputs=False, log_flows=True)
            plan_d = self._column_plans("y-differential", fd, np.ones(self.n, bool))
            pe.prefetch(base, fd, y, self.scale, plan_d, lambda x: x)
            jy_diff = fd.compute(lambda x, c: pe.evaluate(base, plan_d(c), x, yd), y, base.r, self.scale,
                                 by_colour=True)
            if self.analytic is not None:
                jy_diff = self._with_analytic(jy_diff, self.analytic.values(base)[0][diff_entries])
        elif jy_diff is None:
            jy_diff = fd.compute(lambda x: self.residual(t, x, yd), y, self.residual(t, y, yd), self.scale)
        jy = self.fd_full.template.copy()
        jy.data = mixed.data.copy()
        jy.data[diff_entries] = jy_diff.data
        jyd = fd.template.copy()
        jyd.data = mixed.data[diff_entries]
        return jy, jyd

    # -- events -------------------------------------------------------------
    def event_values(self, t: float, y: np.ndarray, yd: np.ndarray) -> np.ndarray:
        layout = self.layout
        if layout.n_events == 0:
            return np.zeros(0)
        g = self._component_events(t, y, yd)
        for k, (m, spec, switch) in enumerate(layout.mode_switches):
            current = spec.values[int(layout.mode_state[m])]
            applicable = current != switch.to and (not switch.from_values or current in switch.from_values)
            if not applicable:
                g[layout.n_component_events + k] = -1.0
                continue
            cond = switch.when
            lhs = t if cond.lhs == "time" else y[layout.variables[cond.lhs].index]
            g[layout.n_component_events + k] = (lhs - cond.rhs) if cond.op in (">", ">=") else (cond.rhs - lhs)
        return g

    def apply_events(self, t: float, y: np.ndarray, yd: np.ndarray, fired) -> np.ndarray:
        y = y.copy()
        for k in fired:
            gid, name, inst = self.layout.event_owner[k]
            if gid >= 0:
                group = self.layout.groups[gid]
                group.component.event_action(name, inst, EventState(group, y))
            else:
                m, spec, switch = self.layout.mode_switches[inst]
                self.layout.mode_state[m] = spec.values.index(switch.to)
        return y

    def input_events(self) -> np.ndarray:
        """The component events that a trim may settle before it solves: those of instances whose type
        declares `events_read_inputs` and whose every input is a schedule or a constant (no variable)."""
        found = self.__dict__.get("_input_events")
        if found is None:
            ids = []
            for g in self._input_event_groups():
                reads_variable = np.zeros(g.n, dtype=bool)
                for slot in g.inputs.values():
                    reads_variable[slot.var_inst] = True
                ids += [k[~reads_variable] for k in g.event_ids.values()]
            found = self._input_events = np.sort(np.concatenate(ids)) if ids else np.zeros(0, dtype=int)
        return found

    def _input_event_groups(self) -> list:
        return [g for g in self.other_groups if g.cls.events_read_inputs and g.event_ids]

    def input_event_values(self, t: float, y: np.ndarray) -> np.ndarray:
        """The event functions of the `events_read_inputs` groups at (t, y) (-1 for every other event):
        those groups alone run, with no node properties (their events read no port); during the design
        trim at the design's input conditions."""
        ctx = self._context(t, y, np.zeros_like(y), True, False, events_only=True)
        for g in self._input_event_groups():
            g.component.evaluate(View(ctx, g))
        return ctx.events

    def event_description(self, k: int) -> str:
        gid, name, inst = self.layout.event_owner[k]
        if gid < 0:
            m, spec, switch = self.layout.mode_switches[inst]
            return f"modes.{spec.name} -> {switch.to}"
        group = self.layout.groups[gid]
        return f"{group.specs[inst].path}: {name}"

    def consistent_init(self, t: float, y: np.ndarray, yd: np.ndarray | None = None, jacobians=None):
        """Consistent (y, yd) at t with differential values held, including the rates of the
        algebraic unknowns (the integrator's first predictor needs them).

        `jacobians`: a (dF/dy, dF/dyd) pair of the same equations near this point (the integrator's
        at a breakpoint, where only inputs jump). The consistent solve's Jacobian is made of their
        columns (dF/dyd of the differential, dF/dy of the algebraic unknowns), so Newton and the
        linear rates start from it instead of a new finite-difference one; as any stale
        factorisation it is replaced when Newton does not converge fast with it."""
        from hitecc.solve.steady import algebraic_rates, solve_consistent

        lu_cache: dict = {}  # the solves (state, and rates if the linear rates fail) share a factorisation
        if jacobians is not None and jacobians[0] is not None:
            lu = self._mixed_from(*jacobians)
            if lu is not None:
                lu_cache["lu"] = lu
        y, yd = solve_consistent(self, t, y, yd, lu_cache=lu_cache)
        rates = self._linear_rates(t, y, yd, lu_cache)
        if rates is None and jacobians is not None:  # the given Jacobians too far off: one of this point
            lu_cache.pop("lu", None)
            rates = self._linear_rates(t, y, yd, lu_cache)
        if rates is None:  # the difference of two tightly converged consistent states (slower)
            rates = algebraic_rates(self, t, y, yd, lu_cache=lu_cache)
        return y, rates

    def _mixed_from(self, jy: sp.csc_matrix, jyd: sp.csc_matrix):
        """The factorised consistent-solve Jacobian assembled from a (dF/dy, dF/dyd) pair (None if
        singular)."""
        from hitecc.solve.linear import factorize

        diff = self.differential.astype(float)
        mixed = (jy @ sp.diags(1.0 - diff) + jyd @ sp.diags(diff)).tocsc()
        try:
            return factorize(mixed)
        except (np.linalg.LinAlgError, ValueError):
            return None

    def _linear_rates(self, t: float, y: np.ndarray, yd: np.ndarray, lu_cache: dict,
                      refinements: int = 2, tol: float = 1e-4) -> np.ndarray | None:
        """yd with the algebraic entries replaced by their time derivatives along the consistent
        manifold, from the linearised consistency condition (None if that fails).

        With z the consistent solve's unknowns (yd of the differential, y of the algebraic unknowns)
        and the differential values moving along yd, d/dt F(t, y(t), yd(t)) = 0 gives
            J_z dz/dt = -(dF/dt + dF/dy_diff yd_diff) =: -b,
        and dz/dt holds the algebraic rates. b is one forward difference over dt (the step the
        nonlinear difference of `hitecc.solve.steady.algebraic_rates` takes); J_z is the consistent
        solve's last factorisation (possibly from an earlier iterate), so the solution is refined
        with directional differences of F (one evaluation each) until the correction is below `tol`
        relative to the largest scaled rate (the differences' own noise is about 1e-5 of it). Three to
        four evaluations instead of two Newton solves to 1e-13 (up to 900 evaluations when those
        stall); the two agree to 1e-4..1e-3 of the largest rate (the nonlinear one is a secant over dt,
        this the tangent; tests/unit/integrate/test_linear_rates.py).
        """
        algebraic = ~self.differential
        if not algebraic.any():
            return yd
        from hitecc.errors import DomainError
        from hitecc.solve.linear import factorize

        use_yd = self.differential
        dt = 1e-5 * max(1.0, abs(t))
        scale = self.scale
        z0 = np.where(use_yd, yd, y)

        def f(z):
            return self.residual(t, np.where(use_yd, y, z), np.where(use_yd, z, yd))

        try:
            r0 = self.last_residual_at(t, y, yd)  # the consistent solve's last evaluation, usually
            if r0 is None:
                r0 = self.residual(t, y, yd)
            r1 = self.residual(t + dt, np.where(use_yd, y + dt * yd, y), yd)
            b = (r1 - r0) / dt
            lu = lu_cache.get("lu")
            if lu is None:
                lu = lu_cache["lu"] = factorize(self.mixed_jacobian(t, y, yd, use_yd))
            w = -lu.solve(b)
            for _ in range(refinements):
                if not np.all(np.isfinite(w)):
                    return None
                size = float(np.max(np.abs(w) / scale, initial=0.0))
                if size == 0.0:
                    break
                eps = 1e-7 / size  # a perturbation of 1e-7 nominal scales at most
                jw = (f(z0 + eps * w) - r0) / eps
                dw = -lu.solve(jw + b)
                w = w + dw
                change = float(np.max(np.abs(dw) / scale, initial=0.0)) / max(size, 1.0)
                if change <= tol:
                    break
            else:
                if change > 1e2 * tol:  # not converging: a stale factorisation too far off
                    return None
        except (DomainError, np.linalg.LinAlgError, FloatingPointError, ZeroDivisionError, ValueError):
            return None
        if not np.all(np.isfinite(w)):
            return None
        return np.where(algebraic, w, yd)

    # -- reporting ----------------------------------------------------------
    def describe_worst(self, r: np.ndarray, count: int = 5) -> list[WorstResidual]:
        scaled = np.abs(r / self.residual_scale)
        scaled = np.where(np.isfinite(scaled), scaled, np.inf)
        order = np.argsort(-scaled)[:count]
        return [WorstResidual(self.layout.equation_owner[i], self.layout.equation_name[i], float(r[i]),
                              float(self.residual_scale[i])) for i in order]

    def values(self, ctx: EvalContext) -> dict[str, float]:
        """Every unknown and every output of one evaluation, by variable path."""
        out = {name: float(ctx.y[i]) for i, name in enumerate(self.layout.unknown_names)}
        for path, ref in self.layout.variables.items():
            if ref.kind == "output":
                arr = ctx.outputs.get(ref.gid, {}).get(ref.name)
                if arr is not None:
                    out[path] = float(arr[ref.instance])
        return out

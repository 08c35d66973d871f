"""Python API: load a network, trim it, run a transient, read results by path.

    sim = Simulation.from_file("networks/liquid_loop.yaml", overrides=["solver.t_end=5"])
    result = sim.run(rrd="results/liquid_loop.rrd")
    result["nodes.tank.p"]          # numpy array over result.times

`Simulation` wires the pieces together (layout, system, checks, trim,
integrator, monitors, recorder); it holds no physics and no numerics itself.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from hitecc.assembly import design
from hitecc.assembly.checks import check_references, check_structure
from hitecc.assembly.initial import initial_state
from hitecc.assembly.layout import Layout
from hitecc.assembly.system import System
from hitecc.errors import InputError, SolverError
from hitecc.integrate.driver import IntegratorOptions, integrate
from hitecc.loader.network import load_network
from hitecc.model import registry
from hitecc.model.network import Network
from hitecc.observers.monitors import Monitor
from hitecc.record.sizing import sizing_table
from hitecc.record.summary import Timing
from hitecc.solve.newton import NewtonOptions, NewtonStats
from hitecc.solve.steady import trim as trim_system


class Sampler:
    """Gathers every recorded variable of one evaluation into one vector (vectorised)."""

    def __init__(self, sim: Simulation, variables: list[str] | None):
        layout = sim.layout
        names, units = [], []
        self.unknown_idx = []
        for i, name in enumerate(layout.unknown_names):
            names.append(name)
            units.append(layout.unknown_units[i])
            self.unknown_idx.append(i)
        self.unknown_idx = np.array(self.unknown_idx, dtype=int)
        self.output_slices = []  # (gid, output name, instance indices, positions)
        by_key: dict[tuple[int, str], tuple[list, list]] = {}
        for path, ref in layout.variables.items():
            if ref.kind == "output":
                inst, pos = by_key.setdefault((ref.gid, ref.name), ([], []))
                inst.append(ref.instance)
                pos.append(len(names))
                names.append(path)
                units.append(ref.unit)
        self.output_slices = [(gid, oname, np.array(i), np.array(p)) for (gid, oname), (i, p) in by_key.items()]
        self.schedule_pos = len(names)
        for sname in layout.network.schedules:
            names.append(f"inputs.{sname}")
            units.append("SI")
        self.mode_pos = len(names)
        for mname in layout.mode_names:
            names.append(f"modes.{mname}")
            units.append("index")
        self.group_modes = []  # (group, positions): switched components record their mode index
        for group in layout.groups:
            if len(group.cls.modes) > 1:
                self.group_modes.append((group, np.arange(len(names), len(names) + group.n)))
                for spec in group.specs:
                    names.append(f"{spec.path}.mode")
                    units.append("index: " + ", ".join(group.cls.modes))
        self.monitor_pos = len(names)
        for m in sim.monitors:
            names.append(f"monitors.{m.spec.name}")
            units.append("exceeded")
        self.names = names
        self.units = dict(zip(names, units, strict=True))
        self.select = None
        if variables is not None:
            wanted = set(variables)
            self.select = np.array([k for k, n in enumerate(names) if n in wanted or not
                                    (n.startswith("nodes.") or n.startswith("elements.") or
                                     n.startswith("controls."))], dtype=int)
        self.index = {n: k for k, n in enumerate(names)}

    def sample(self, ctx, monitor_flags: np.ndarray, group_modes: dict | None = None) -> np.ndarray:
        """The recorded vector of the evaluation `ctx`; `group_modes` (gid -> instance modes) stand in
        for the switched groups' modes now (a batched output's modes when it was emitted)."""
        out = np.empty(len(self.names))
        out[: len(self.unknown_idx)] = ctx.y[self.unknown_idx]
        for gid, oname, inst, pos in self.output_slices:
            values = ctx.outputs.get(gid, {}).get(oname)
            out[pos] = values[inst] if values is not None else np.nan
        n_s = len(ctx.schedule_values)
        out[self.schedule_pos:self.schedule_pos + n_s] = ctx.schedule_values
        n_m = len(ctx.mode_values)
        out[self.mode_pos:self.mode_pos + n_m] = ctx.mode_values
        for group, pos in self.group_modes:
            out[pos] = group.mode if group_modes is None else group_modes[group.gid]
        out[self.monitor_pos:] = monitor_flags
        return out

    @property
    def recorded_names(self) -> list[str]:
        return self.names if self.select is None else [self.names[k] for k in self.select]


@dataclass
class Result:
    """Outputs of one run: sampled values by variable path, verdicts, statistics."""

    network: str
    times: np.ndarray
    data: np.ndarray  # (n_times, n_variables)
    names: list[str]
    units: dict[str, str]
    monitors: list[dict]
    solver: dict
    timing: Timing
    status: str = "ok"
    error: str | None = None
    events: list[tuple[float, str]] = field(default_factory=list)
    final: dict[str, float] = field(default_factory=dict)
    step_sizes: list[float] = field(default_factory=list)  # accepted transient steps, in order
    sizing: dict = field(default_factory=dict)  # hitecc.record.sizing.sizing_table of the run
    design: dict = field(default_factory=dict)  # the design point's varied parameters and their values
    reports: dict = field(default_factory=dict)  # library reports (registry.register_report): name -> section

    def __getitem__(self, path: str) -> np.ndarray:
        try:
            return self.data[:, self.names.index(path)]
        except ValueError:
            raise KeyError(f"no recorded variable {path!r}") from None

    @property
    def sim_time_s(self) -> float:
        return float(self.times[-1] - self.times[0]) if len(self.times) else 0.0


class Simulation:
    def __init__(self, network: Network, load_s: float = 0.0):
        start = time.perf_counter()
        self.network = network
        self.layout = Layout(network)
        self.system = System(self.layout)
        self.system.initial_y = initial_state(self.layout)
        check_references(network, network.file)
        check_structure(self.system, network.file)
        self.monitors = [Monitor(m) for m in network.monitors]
        self.monitor_values = [self.layout.variables[m.variable] for m in network.monitors]
        self.load_s = load_s + (time.perf_counter() - start)
        self.newton_stats = NewtonStats()
        # output times evaluated several at a time in a replica (hitecc.record.batched)
        self.batched_outputs = True
        self.batched_outputs_unavailable: str | None = None
        # discrete state at load time, restored at the start of every run
        self._initial_modes = (self.layout.mode_state.copy(), [g.mode.copy() for g in self.layout.groups])

    def reset_modes(self) -> None:
        """Back to the modes the network starts in (runs and trims switch them)."""
        self.layout.mode_state[:] = self._initial_modes[0]
        for group, modes in zip(self.layout.groups, self._initial_modes[1], strict=True):
            group.mode[:] = modes

    @classmethod
    def from_file(cls, path: str | Path, overrides: list[str] | None = None) -> Simulation:
        start = time.perf_counter()
        network = load_network(path, overrides)
        return cls(network, load_s=time.perf_counter() - start)

    # -- steady -------------------------------------------------------------
    def newton_options(self) -> NewtonOptions:
        s = self.network.solver
        if self.system.cheap_jacobians():
            # a Jacobian costs about one evaluation (all its columns in one replica evaluation): a slow
            # quasi-Newton step is not worth a second one before the factorisation is replaced. (The
            # chord rule for a solve's own factorisation stays: refreshing it at ||F|| ratios above 0.05
            # saved the turbojet's design trim 4 of 28 evaluations but stalled a convergent nozzle's trim
            # from zero flow, tests/unit/library/engine/test_reports.py.)
            return NewtonOptions(tol=s.newton_tol, max_iter=s.newton_max_iter, inherited_reuse_ratio=0.1,
                                 slow_steps_to_refresh=1)
        return NewtonOptions(tol=s.newton_tol, max_iter=s.newton_max_iter)

    def trim(self, t: float = 0.0, lu_cache: dict | None = None):
        """Steady state from the initial guess; returns (y, yd). With a `design:` section the first trim is
        the design point; its parameters are frozen at the solved values afterwards (off-design).
        `lu_cache` (a dict, see hitecc.solve.steady.trim) receives the last off-design trim's
        factorisation, so that a sweep of trims from this one starts from it."""
        layout, options = self.layout, self.newton_options()
        y = self.system.initial_y
        if layout.design_active:
            # first off-design at the design conditions with the file's values, then the design point from there
            layout.design_active = False
            try:
                y, _ = trim_system(self.system, t, y, options, self.newton_stats)
            finally:
                layout.design_active = True
        try:
            y_design_start = y
            y, yd = trim_system(self.system, t, y, options, self.newton_stats,
                                lu_cache=None if layout.design_active else lu_cache)
        except SolverError as exc:
            if layout.design_active:  # say whether the design set itself is singular there
                self._explain_design_failure(exc, t, y_design_start)
            raise
        if layout.design_active:
            design.freeze(layout, y)
            if self.network.design.conditions:  # off-design at the run's own inputs, from the design point
                y, yd = trim_system(self.system, t, y, options, self.newton_stats, lu_cache=lu_cache)
        return y, yd

    def _explain_design_failure(self, exc: SolverError, t: float, y: np.ndarray) -> None:
        """Append design.dependence's diagnosis (a dependent varied pair, targets nothing moves) to a
        failed design-point solve's message, evaluated where the design solve started."""
        try:
            note = design.dependence(self.system, t, y)
        except (np.linalg.LinAlgError, SolverError, FloatingPointError):
            return  # the diagnosis is a courtesy: the solver's own failure is the error
        if note:
            exc.message += f"; {note}"

    # -- transient ------------------------------------------------------------
    def _monitor_flags(self, ctx, t: float, sample: np.ndarray | None, sampler: Sampler) -> np.ndarray:
        flags = np.zeros(len(self.monitors))
        for k, monitor in enumerate(self.monitors):
            value = sample[sampler.index[monitor.spec.variable]]
            monitor.sample(t, float(value))
            flags[k] = 1.0 if monitor.violation(float(value)) > 0 else 0.0
        return flags

    def _batched_outputs(self, sampler: Sampler, n_outputs: int):
        """The BatchedOutputs that evaluates this run's output times, or None (`batched_outputs` off,
        or unavailable: `batched_outputs_unavailable` says why)."""
        from hitecc.record.batched import BatchedOutputs, unavailable

        self.batched_outputs_unavailable = "turned off" if not self.batched_outputs else unavailable(
            self.system, n_outputs)
        if self.batched_outputs_unavailable is not None:
            return None
        try:
            return BatchedOutputs(self.system, sampler.output_slices)
        except (ValueError, InputError) as exc:
            self.batched_outputs_unavailable = str(exc)
            return None

    def run(self, *, steady: bool = False, t_end: float | None = None, rrd: str | Path | None = None,
            progress: bool = False, output_interval: float | None = None) -> Result:
        """Trim, then (unless `steady`) integrate to t_end; record if `rrd` is given."""
        from hitecc.record.progress import Progress
        from hitecc.record.remote import open_recording

        self.reset_modes()
        solver = self.network.solver
        t_end = solver.t_end if t_end is None else t_end
        transient = solver.transient and not steady and t_end > 0
        timing = Timing(load_s=self.load_s)
        sampler = Sampler(self, self.network.log_variables)
        times: list[float] = []
        rows: list[np.ndarray] = []
        events: list[tuple[float, str]] = []
        recorder = None
        record_s = 0.0
        status, error = "ok", None
        istats = None
        last_iterate: dict[str, float] = {}
        start = time.perf_counter()

        def store(t, ctx, group_modes=None):
            nonlocal record_s
            sample = sampler.sample(ctx, np.zeros(len(self.monitors)), group_modes)
            sample[sampler.monitor_pos:] = self._monitor_flags(ctx, t, sample, sampler)
            times.append(t)
            rows.append(sample)
            if recorder is not None:
                r0 = time.perf_counter()
                recorder.append(t, sample if sampler.select is None else sample[sampler.select])
                record_s += time.perf_counter() - r0

        def record(t, y, yd):
            ctx = self.system.evaluate(t, y, yd)
            store(t, ctx)
            # validity of the accepted state, checked at the output times (no extra evaluation; the
            # offending state is recorded before the run stops)
            self.system.check_states(t, y, yd, ctx)

        def store_batch(outputs):
            for out in outputs:
                store(out.t, out.ctx, out.group_modes)
                if out.violation is not None:
                    batch.discard()  # outputs buffered after this one are past the run's end
                    raise self.system.state_error(out.t, *out.violation)

        try:
            if rrd is not None:
                r0 = time.perf_counter()
                names = sampler.recorded_names
                # default blueprint, run properties, graph mode colours and monitor limit series
                recorder = open_recording(rrd, self.network, names, {n: sampler.units[n] for n in names},
                                          t_end=t_end, recording_name=self.network.name)
                record_s += time.perf_counter() - r0
            t0 = 0.0
            y, yd = self.trim(t0)
            timing.trim_s = time.perf_counter() - start
            record(t0, y, yd)
            if transient:
                t_tr = time.perf_counter()
                bar = Progress(t0, t_end, enabled=progress)
                interval = output_interval or solver.output_interval or t_end / 500.0
                n_out = int(np.floor((t_end - t0) / interval + 1e-9))
                output_times = t0 + interval * np.arange(1, n_out + 1)
                if len(output_times) == 0 or output_times[-1] < t_end - 1e-12:
                    output_times = np.append(output_times, t_end)
                breakpoints = {b for s in self.layout.schedules for b in s.breakpoints() if t0 < b < t_end}
                breakpoints = sorted(breakpoints | set(self.system.sample_breakpoints(t0, t_end)))
                self.system.start_hold(y)
                batch = self._batched_outputs(sampler, len(output_times))

                def on_output(t, yy, yyd):
                    if t > t0:
                        if batch is None:
                            record(t, yy, yyd)
                        else:
                            store_batch(batch.add(t, yy, yyd))
                    bar.update(t)

                def on_step(t, yy, yyd):
                    bar.update(t)

                def on_event(t, kind, fired):
                    for k in fired:
                        text = self.system.event_description(k)
                        events.append((t, text))
                        if recorder is not None:
                            recorder.event(t, f"t = {t:.9g} s: {text}")

                options = IntegratorOptions(rtol=solver.rtol, atol=solver.atol, dt_min=solver.dt_min,
                                            dt_max=solver.dt_max, dt_initial=solver.dt_initial,
                                            max_order=solver.max_order, event_tol=solver.event_tol)
                try:
                    istats = integrate(self.system, t0, y, yd, t_end, options, output_times=output_times,
                                       breakpoints=breakpoints, on_output=on_output, on_step=on_step,
                                       on_event=on_event)
                finally:
                    try:
                        if batch is not None:  # what the run computed is recorded, also when it failed
                            store_batch(batch.flush())
                    finally:
                        self.system.hold = False
                        bar.close()
                        timing.transient_s = time.perf_counter() - t_tr
        except InputError as exc:  # a state outside a model's validity range (the input is at fault)
            status, error = "invalid-state", exc.format()
            if recorder is not None:
                recorder.event(times[-1] if times else 0.0, error, "ERROR")
        except SolverError as exc:
            status, error = "failed", exc.format()
            if exc.y is not None and len(exc.y) == self.system.n:
                last_iterate = dict(zip(self.layout.unknown_names, map(float, exc.y), strict=True))
            if recorder is not None:
                recorder.event(times[-1] if times else 0.0, error, "ERROR")
        finally:
            if recorder is not None:
                r0 = time.perf_counter()
                recorder.close()
                record_s += time.perf_counter() - r0
        timing.record_s = record_s
        timing.total_s = timing.load_s + (time.perf_counter() - start)
        data = np.array(rows) if rows else np.zeros((0, len(sampler.names)))
        final = {n: float(data[-1, k]) for k, n in enumerate(sampler.names)} if len(rows) else {}
        if last_iterate:  # the failed solve's last iterate says more than the last good output
            final = {**final, **last_iterate}
        sizing = sizing_table(self.network, np.array(times), data, sampler.names, sampler.units)
        reports = {}
        for name, (build, _) in registry.reports().items():
            section = build(self.network, np.array(times), data, sampler.names, sampler.units)
            if section:
                reports[name] = section
        return Result(self.network.name, np.array(times), data, sampler.names, sampler.units,
                      [m.as_dict() for m in self.monitors], self._solver_stats(istats), timing, status, error,
                      events, final, list(istats.step_sizes) if istats is not None else [], sizing,
                      design.summary(self.layout), reports)

    def _solver_stats(self, istats) -> dict:
        ns = self.newton_stats
        stats = {
            "steps": 0, "newton_iterations": ns.iterations, "jacobians": ns.jacobians,
            "factorisations": ns.factorisations, "colours": self.system.fd_full.n_colours
            + self.system.fd_diff.n_colours, "rejected_steps": 0, "events": 0,
            "unknowns": self.system.n, "nonzeros": int(self.system.pattern.nnz),
            "residual_evaluations": self.system.residual_evaluations,
        }
        if istats is not None:
            stats["steps"] = istats.steps
            stats["rejected_steps"] = istats.rejected_steps
            stats["events"] = istats.events
            stats["newton_iterations"] += istats.newton_iterations
            stats["jacobians"] += istats.jacobians
            stats["factorisations"] += istats.factorisations
        return stats

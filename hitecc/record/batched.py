"""The recording evaluations of several output times in one evaluation of a replica.

A run records every variable at each output time, which costs one full evaluation there (the derived
outputs: thrust, station tables, flap loads). On the small networks that run in real time numpy's per-call
cost is that evaluation's cost whatever its arrays' length (hitecc.assembly.replica), so the output states
are buffered and evaluated CAPACITY at a time in a replica of the network whose copies read their own
schedules (`own_schedules`): copy c at output time t_c, with the inputs' values at t_c. The equations'
discrete state (modes, sampled holds) is taken when an output is buffered; an output in another discrete
state first flushes the buffer, which is evaluated in the state its outputs were emitted in.

Recording is an observer: nothing the buffer holds feeds back into the integration. A state outside a
model's validity range (System.check_states) is reported at its own output time, after the outputs
before it are recorded, as the unbatched path does; the integration has then run on a few outputs
further, which costs time only. Where a replica is unavailable (a kernel that reads the time itself,
Component.reads_time; too many unknowns; names the replica cannot map) or a batch leaves a model's
domain, the outputs are evaluated one by one (the latter in the replica, in the buffer's discrete state).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hitecc.assembly.replica import MAX_REPLICA_UNKNOWNS, Replica
from hitecc.assembly.view import View
from hitecc.errors import DomainError

CAPACITY = 16  # outputs per replica evaluation (16 copies of the turbojet: 7 ms against 4.2 ms for one)
MIN_OUTPUTS = 4 * CAPACITY  # fewer output times than this do not pay for building the replica


@dataclass
class CopyContext:
    """What the Sampler reads from an evaluation, for one copy of a batched one."""

    y: np.ndarray
    outputs: dict[int, dict[str, np.ndarray]]
    schedule_values: np.ndarray
    mode_values: np.ndarray


@dataclass
class Output:
    """One evaluated output time: the sampler's context and the first invalid state found there."""

    t: float
    y: np.ndarray
    yd: np.ndarray
    ctx: CopyContext
    group_modes: dict[int, np.ndarray] | None  # gid -> instance modes when the output was emitted
    violation: tuple | None  # (group, instance, what): a state outside a model's validity range


def unavailable(system, n_outputs: int) -> str | None:
    """Why the outputs of this run are evaluated one by one, or None."""
    if n_outputs < MIN_OUTPUTS:
        return f"{n_outputs} output times (batches pay from {MIN_OUTPUTS})"
    readers = [g.cls.type_name for g in system.layout.groups if g.cls.reads_time]
    if readers:
        return f"{', '.join(sorted(set(readers)))} read(s) the time itself"
    if CAPACITY * system.n > MAX_REPLICA_UNKNOWNS:
        return f"{CAPACITY} copies of {system.n} unknowns: more than {MAX_REPLICA_UNKNOWNS}"
    return None


class BatchedOutputs:
    """Buffers output states and evaluates them CAPACITY at a time (see the module docstring)."""

    def __init__(self, system, output_slices):
        """`output_slices`: the Sampler's (gid, output name, instances, positions). Raises ValueError
        where the replica cannot be built or mapped."""
        self.system = system
        self.replica = Replica(system, CAPACITY, own_schedules=True)
        # network gid -> (replica gid, the replica instance of each (copy, instance): CAPACITY x n)
        self._instances: dict[int, tuple[int, np.ndarray]] = {}
        for rep_gid, at in self.replica.instances.items():
            where = np.full((CAPACITY, at.base.n), -1)
            where[at.copy, at.base_instance] = np.arange(len(at.copy))
            self._instances[at.base.gid] = (rep_gid, where)
        self._slices = sorted({(gid, name) for gid, name, _, _ in output_slices})
        # the state-checked groups: (network group, replica group, its instances)
        self._checked = [(g, self.replica.layout.groups[self._instances[g.gid][0]],
                          self.replica.instances[self._instances[g.gid][0]]) for g in system.state_checked]
        self._buffer: list[tuple[float, np.ndarray, np.ndarray]] = []
        self._key = None  # the network's discrete state (System._discrete_state) of the buffered outputs
        self._state = None  # ... and its copy for the replica (Replica.snapshot)

    def add(self, t: float, y: np.ndarray, yd: np.ndarray) -> list[Output]:
        """Buffer the output (t, y, yd); returns the outputs a flush has evaluated (in time order)."""
        key = self.system._discrete_state()
        done = self.flush() if self._buffer and key != self._key else []
        if not self._buffer:
            self._key, self._state = key, self.replica.snapshot()
        self._buffer.append((t, y, yd))
        if len(self._buffer) == CAPACITY:
            done += self.flush()
        return done

    def discard(self) -> None:
        """Drop the buffered outputs (the run stops at an earlier output's invalid state)."""
        self._buffer = []

    def flush(self) -> list[Output]:
        """Evaluate the buffered outputs; returns them in time order."""
        buffer, self._buffer = self._buffer, []
        if not buffer:
            return []
        try:
            return self._evaluate(buffer)
        except DomainError:  # a copy out of domain: each on its own, so the others are recorded first
            return [self._evaluate([entry])[0] for entry in buffer]

    def _evaluate(self, buffer) -> list[Output]:
        n = len(buffer)
        # the unused copies repeat the last output (a replica has CAPACITY copies)
        padded = buffer + [buffer[-1]] * (CAPACITY - n)
        base_layout = self.system.layout
        schedules = np.concatenate([base_layout.evaluate_schedules(t) for t, _, _ in padded])
        Y = np.array([y for _, y, _ in padded])
        YD = np.array([yd for _, _, yd in padded])
        self.replica.sync(self._state)
        rctx = self.replica.system.evaluate(np.nan, self.replica.stack(Y), self.replica.stack(YD),
                                            schedule_values=schedules)
        gathered = {}
        for gid, name in self._slices:
            rep_gid, instances = self._instances[gid]
            values = rctx.outputs.get(rep_gid, {}).get(name)
            if values is not None:
                gathered[(gid, name)] = values[instances]
        violations = self._violations(rctx)
        n_s = len(schedules) // CAPACITY
        out = []
        for c, (t, y, yd) in enumerate(buffer):
            outputs: dict[int, dict[str, np.ndarray]] = {}
            for (gid, name), values in gathered.items():
                outputs.setdefault(gid, {})[name] = values[c]
            ctx = CopyContext(y, outputs, schedules[c * n_s:(c + 1) * n_s], self._state.mode_state)
            out.append(Output(t, y, yd, ctx, self._state.group_modes, violations.get(c)))
        return out

    def _violations(self, rctx) -> dict[int, tuple]:
        """copy -> (base group, base instance, what) of its first invalid state (System.check_states' order)."""
        found: dict[int, tuple] = {}
        for g, rep_group, at in self._checked:
            for index, what in rep_group.component.state_violations(View(rctx, rep_group)):
                c = int(at.copy[index])
                if c not in found:
                    found[c] = (g, int(at.base_instance[index]), what)
        return found

"""Batched evaluation: K copies of a network evaluated as one, for the columns of a Jacobian.

A coloured finite-difference Jacobian evaluates the residual at one perturbed point per colour. On the
small networks that run in real time (tens to a few hundred unknowns, one or two instances per element
type) an evaluation costs what its numpy calls cost, whatever their array length: 25 colours cost about
25 evaluations although they are one vectorised evaluation's worth of arithmetic. Here the network is
replicated K times (copy c of component `x` is `x~c`, its ports and variable references renamed the
same way; inputs, modes and the solver settings are shared) and built into its own Layout and System.
Each element type's kernel then sees K times as many instances, and the K points of a Jacobian are
one evaluation of the replica: the stacked unknowns in, the stacked residuals out.

The copies are independent by construction (no port or reference crosses from one copy to another), so
copy c's residual is the network's residual at copy c's point; kernels compute instance by instance, so
to rounding (an element's inner iteration may run an extra step for a point that converged, and moves
that point's last bits). What the equations depend on besides (t, y, yd) is copied from the network's
system before each evaluation (`sync`): the global modes, each switched group's instance modes, the
sampled blocks' holds and the design point's state. The mapping between the replica's unknowns and rows
and the network's is by name, so it does not depend on how the layout orders them.
"""

from __future__ import annotations

import copy
import dataclasses
import re

import numpy as np
import scipy.sparse as sp

from hitecc.assembly.fdjac import ColouredFD
from hitecc.model.network import ComponentSpec, InputRef, Network

SUFFIX = "~"
_COPY = re.compile(rf"{SUFFIX}(\d+)(?=[.|]|$)")


def _renamed_path(path: str, names: set[str], c: int) -> str:
    """A variable path `<section>.<component>.<variable>` (or a component path) in copy c."""
    section, _, rest = path.partition(".")
    if section not in ("nodes", "elements", "controls"):
        return path
    for name in (rest, rest.rpartition(".")[0]):  # a component path, or a variable of one
        if name in names:
            return f"{section}.{name}{SUFFIX}{c}{rest[len(name):]}"
    return path


def _renamed_input(ref: InputRef, names: set[str], c: int, own_schedules: bool) -> InputRef:
    if ref.kind == "variable":
        return InputRef(ref.kind, ref.value, _renamed_path(ref.name, names, c), ref.location)
    if ref.kind == "schedule" and own_schedules:
        return InputRef(ref.kind, ref.value, f"{ref.name}{SUFFIX}{c}", ref.location)
    return ref


def replicate(network: Network, copies: int, own_schedules: bool = False) -> Network:
    """`copies` independent copies of `network` in one (no stations, monitors or recording). With
    `own_schedules` every copy reads its own copy of the `inputs:` schedules (`name~c`, copy-major in
    the replica's schedule order), so the copies may be evaluated at different times."""
    names = {s.name for s in network.components()}

    def copy_spec(spec: ComponentSpec, c: int) -> ComponentSpec:
        new = copy.copy(spec)
        new.name = f"{spec.name}{SUFFIX}{c}"
        new.ports = {port: f"{node}{SUFFIX}{c}" for port, node in spec.ports.items()}
        new.inputs = {key: _renamed_input(ref, names, c, own_schedules) for key, ref in spec.inputs.items()}
        return new

    out = copy.copy(network)
    out.nodes = [copy_spec(s, c) for c in range(copies) for s in network.nodes]
    out.elements = [copy_spec(s, c) for c in range(copies) for s in network.elements]
    out.controls = [copy_spec(s, c) for c in range(copies) for s in network.controls]
    out.monitors, out.stations, out.log_variables = [], [], []
    # the modes stay shared (the replica's mode state is the network's: Replica.sync); a switch condition
    # on a variable is repeated for every copy, so that each copy promotes the same outputs
    out.modes = {name: dataclasses.replace(mode, switches=[
        dataclasses.replace(sw, when=dataclasses.replace(sw.when, lhs=_renamed_path(sw.when.lhs, names, c)))
        for c in range(copies) for sw in mode.switches]) for name, mode in network.modes.items()}
    if network.design is not None:
        design = copy.copy(network.design)
        design.vary = [dataclasses.replace(v, path=_renamed_path(v.path, names, c),
                                    component=_renamed_path(v.component, names, c))
                       for c in range(copies) for v in network.design.vary]
        design.targets = [dataclasses.replace(t, variable=_renamed_path(t.variable, names, c))
                          for c in range(copies) for t in network.design.targets]
        if own_schedules:
            design.conditions = {f"{name}{SUFFIX}{c}": value for c in range(copies)
                                 for name, value in network.design.conditions.items()}
        out.design = design
    if own_schedules:
        out.schedules = {f"{name}{SUFFIX}{c}": spec for c in range(copies) for name, spec in network.schedules.items()}
    return out


def _base_and_copy(name: str) -> tuple[str, int]:
    found = set(_COPY.findall(name))  # a design row names its parameter's and its target's copy
    if len(found) != 1:
        raise ValueError(f"replica name {name!r} does not name one copy")
    return _COPY.sub("", name), int(found.pop())


def _positions(replica_names: list[str], base_names: list[str], copies: int) -> tuple[np.ndarray, np.ndarray]:
    """(copy, base index) of every replica entry; raises ValueError unless each (copy, base) pair
    occurs exactly once."""
    index = {name: i for i, name in enumerate(base_names)}
    if len(index) != len(base_names):
        raise ValueError("the network's names are not unique")
    copy_of, base_of = np.empty(len(replica_names), int), np.empty(len(replica_names), int)
    for k, name in enumerate(replica_names):
        base, c = _base_and_copy(name)
        copy_of[k], base_of[k] = c, index[base]
    flat = copy_of * len(base_names) + base_of
    if len(replica_names) != copies * len(base_names) or len(np.unique(flat)) != len(flat):
        raise ValueError("the replica does not hold each copy of each entry once")
    return copy_of, base_of


@dataclasses.dataclass(frozen=True)
class GroupInstances:
    """A replica group's instances: the network group they copy, and per replica instance its copy and
    its instance in that group."""

    base: object  # the network's Group
    copy: np.ndarray
    base_instance: np.ndarray


@dataclasses.dataclass(frozen=True)
class DiscreteState:
    """What the equations depend on besides (t, y, yd), as Replica.snapshot copies it from the network."""

    mode_state: np.ndarray
    group_modes: dict[int, np.ndarray]  # network gid -> instance modes (switched groups)
    hold: bool
    held: np.ndarray | None
    design_active: bool
    conditions_held: bool
    design_held: list[float]


class Replica:
    """The network's System replicated `copies` times, and the maps between the two."""

    def __init__(self, system, copies: int, own_schedules: bool = False):
        from hitecc.assembly.layout import Layout
        from hitecc.assembly.system import System

        base = system.layout
        self.base = system
        self.copies = copies
        self.layout = Layout(replicate(base.network, copies, own_schedules))
        self.system = System(self.layout, analytic=False, jacobians=False)
        n, m = system.n, base.n_equations
        copy_u, base_u = _positions(self.layout.unknown_names, base.unknown_names, copies)
        rows = [f"{o}|{e}" for o, e in zip(base.equation_owner, base.equation_name, strict=True)]
        replica_rows = [f"{o}|{e}" for o, e in zip(self.layout.equation_owner, self.layout.equation_name,
                                                   strict=True)]
        copy_r, base_r = _positions(replica_rows, rows, copies)
        self._unknown_flat = copy_u * n + base_u  # replica unknown k holds Y.flat[_unknown_flat[k]]
        self._row_flat = copy_r * m + base_r
        self._n, self._m = n, m
        # every replica group's instances as (copy, base instance) of one network group
        by_path = {s.path: (g.gid, i) for g in base.groups for i, s in enumerate(g.specs)}
        self.instances: dict[int, GroupInstances] = {}
        for g in self.layout.groups:
            owners = [_base_and_copy(s.path) for s in g.specs]
            pairs = [by_path[path] for path, _ in owners]
            gids = {gid for gid, _ in pairs}
            if len(gids) != 1:
                raise ValueError("a replica group mixes network groups")
            self.instances[g.gid] = GroupInstances(base.groups[gids.pop()], np.array([c for _, c in owners], int),
                                                   np.array([i for _, i in pairs], int))
        # the switched groups' instance modes are the only per-instance discrete state
        self._modes = [(g, self.instances[g.gid]) for g in self.layout.groups if len(g.cls.modes) > 1]
        designs = {d.path: d for d in base.design_unknowns}
        self._designs = [(d, designs[_base_and_copy(d.path)[0]]) for d in self.layout.design_unknowns]

    def snapshot(self) -> DiscreteState:
        """The discrete state of the network's system now (copies), for a later `sync`."""
        base = self.base
        return DiscreteState(base.layout.mode_state.copy(),
                             {at.base.gid: at.base.mode.copy() for _, at in self._modes},
                             base.hold, base.held.copy() if base.hold else None, base.layout.design_active,
                             base.layout.design_conditions_held, [base_d.held for _, base_d in self._designs])

    def sync(self, state: DiscreteState | None = None) -> None:
        """Copy the discrete state of the network's system (now, or a `snapshot` of it) into the replica's."""
        state = self.snapshot() if state is None else state
        self.layout.mode_state[:] = state.mode_state
        for g, at in self._modes:
            g.mode[:] = state.group_modes[at.base.gid][at.base_instance]
        rep = self.system
        rep.hold = state.hold
        if state.hold:
            rep.held[:] = state.held.reshape(-1)[self._unknown_flat % self._n]
        self.layout.design_active = state.design_active
        self.layout.design_conditions_held = state.conditions_held
        for (d, _), value in zip(self._designs, state.design_held, strict=True):
            d.held = value

    def stack(self, Y: np.ndarray) -> np.ndarray:
        """The replica's vector of unknowns from the copies' rows Y (copies x n)."""
        return Y.reshape(-1)[self._unknown_flat]

    def residuals(self, t: float, Y: np.ndarray, YD: np.ndarray) -> np.ndarray:
        """F at each row of Y, YD (copies x n): (copies x n_equations)."""
        self.sync()
        ctx = self.system.evaluate(t, self.stack(Y), self.stack(YD), want_outputs=False)
        F = np.empty(self.copies * self._m)
        F[self._row_flat] = ctx.r
        return F.reshape(self.copies, self._m)


# A replica pays while its evaluation costs about one of the network's (numpy's per-call cost dominates);
# above this many replica unknowns the arrays' length starts to count and the partial evaluations (each
# colour re-running only the groups it reaches: hitecc.assembly.partial) cost less (a 1266-unknown pipe
# grid's 13 copies, 16458 unknowns, took 3x the colour-by-colour Jacobian).
MAX_REPLICA_UNKNOWNS = 5000
# Nor does it pay where the analytic blocks leave fewer finite-difference colours than this (the
# replica measures every entry, so it would trade analytic entries for differences at no gain).
MIN_COLOURS = 2


class BatchedFD:
    """Coloured finite-difference Jacobians of `system` with all colours in one replica evaluation.

    Copy 0 is the base point, copies 1..cy the colours of dF/dy, the next cyd those of dF/dyd. Every
    entry of the pattern is a difference here (the replica has no analytic blocks), on the templates
    of the system's own Jacobians, so the result stands in for them."""

    def __init__(self, system):
        """Raises ValueError where a replica would not pay (MAX_REPLICA_UNKNOWNS, MIN_COLOURS) or cannot
        be mapped."""
        own = system.fd_full.n_colours + system.fd_diff.n_colours
        if own < MIN_COLOURS:
            raise ValueError(f"the Jacobian has {own} finite-difference colour(s) besides its analytic blocks")
        self.fy = ColouredFD(system.pattern)
        self.fyd = ColouredFD(system.pattern, system.differential)
        self.copies = 1 + self.fy.n_colours + self.fyd.n_colours
        if self.copies * system.n > MAX_REPLICA_UNKNOWNS:
            raise ValueError(f"{self.copies} copies of {system.n} unknowns: more than {MAX_REPLICA_UNKNOWNS}")
        self.replica = Replica(system, self.copies)
        self.scale = system.scale

    @staticmethod
    def _differences(fd: ColouredFD, F: np.ndarray, first: int, steps: np.ndarray) -> sp.csc_matrix:
        """fd's Jacobian from the replica's residuals F: colour c's point is copy first + c, the base copy 0."""
        data = np.zeros(len(fd.rows))
        for c in range(fd.n_colours):
            fd.difference(data, c, F[first + c], F[0], steps)
        return fd.matrix(data)

    def _points(self, fd: ColouredFD, x0: np.ndarray, X: np.ndarray, first: int) -> np.ndarray:
        """Write fd's colour points at x0 into the copies first, first + 1, ... of X; returns the steps."""
        steps = fd.steps(x0, self.scale)
        for c in range(fd.n_colours):
            X[first + c] = fd.point(x0, steps, c)[0]
        return steps

    def jacobians(self, t: float, y: np.ndarray, yd: np.ndarray) -> tuple[sp.csc_matrix, sp.csc_matrix]:
        """(dF/dy, dF/dyd) at (t, y, yd); raises DomainError if a column's point is out of domain."""
        Y, YD = np.tile(y, (self.copies, 1)), np.tile(yd, (self.copies, 1))
        first_yd = 1 + self.fy.n_colours
        steps_y = self._points(self.fy, y, Y, 1)
        steps_yd = self._points(self.fyd, yd, YD, first_yd)
        F = self.replica.residuals(t, Y, YD)
        return self._differences(self.fy, F, 1, steps_y), self._differences(self.fyd, F, first_yd, steps_yd)

    def mixed(self, t: float, y: np.ndarray, yd: np.ndarray, use_yd: np.ndarray) -> sp.csc_matrix:
        """d F / d z with z_j = yd_j where use_yd[j], else y_j (on the dF/dy template)."""
        z0 = np.where(use_yd, yd, y)
        Z = np.tile(z0, (self.copies, 1))
        steps = self._points(self.fy, z0, Z, 1)
        F = self.replica.residuals(t, np.where(use_yd, y, Z), np.where(use_yd, Z, yd))
        return self._differences(self.fy, F, 1, steps)

    def differential_columns(self, t: float, y: np.ndarray, yd: np.ndarray) -> sp.csc_matrix:
        """dF/dy in the differential columns only (on the dF/dyd template)."""
        Y = np.tile(y, (self.copies, 1))
        steps = self._points(self.fyd, y, Y, 1)
        F = self.replica.residuals(t, Y, np.tile(yd, (self.copies, 1)))
        return self._differences(self.fyd, F, 1, steps)

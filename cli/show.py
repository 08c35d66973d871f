"""`hitecc show NET`: what a network is made of, as plain text tables.

Nodes (domain, model, boundary or initial state), elements (type, ports ->
nodes, inputs), the unknowns and equations by component type, the control
blocks (what each actuates, its output signal, open or closed loop, what it
senses and where its set point comes from), monitors, modes and includes.
Values are shown in SI units, as the engine holds them.
"""

from __future__ import annotations

import sys
from collections import defaultdict
from pathlib import Path

from hitecc.cli.exit_codes import EXIT_INPUT, EXIT_OK

ORDER = 30
KIND_ORDER = {"node": 0, "element": 1, "control": 2}


def add_parser(sub) -> None:
    show = sub.add_parser("show", help="describe a network: nodes, elements, unknowns, controls, monitors, modes")
    show.add_argument("network")
    show.add_argument("--set", dest="overrides", action="append", default=[], metavar="PATH=VALUE",
                      help="override a value, e.g. elements.pipe1.length=3m (repeatable)")
    show.set_defaults(handler=run)


def run(args) -> int:
    from hitecc.errors import InputError
    from hitecc.simulate import Simulation

    try:
        sim = Simulation.from_file(args.network, args.overrides)
        includes = read_includes(args.network, args.overrides)
    except InputError as exc:
        print(exc.format(), file=sys.stderr)
        return EXIT_INPUT
    print(describe(sim, includes))
    return EXIT_OK


# -- text tables ---------------------------------------------------------------
def table(headers: list[str], rows: list[list[str]], indent: str = "  ") -> list[str]:
    """Fixed-width columns, a dashed rule under the header; the last column is not padded."""
    cells = [[str(c) for c in row] for row in rows]
    widths = [max([len(h)] + [len(r[k]) for r in cells]) for k, h in enumerate(headers)]

    def line(values):
        padded = [v.ljust(widths[k]) if k < len(values) - 1 else v for k, v in enumerate(values)]
        return (indent + "  ".join(padded)).rstrip()

    return [line(headers), line(["-" * w for w in widths])] + [line(r) for r in cells]


def number(value: float, unit: str = "1") -> str:
    text = f"{value:g}"
    return text if unit in ("1", "", None) else f"{text} {unit}"


# -- what a value is --------------------------------------------------------------
def source(ref, unit: str, network) -> str:
    """An input's value: a constant (SI), inputs.<name>, an inline schedule, a variable path, modes.<name>."""
    if ref.kind == "const":
        return number(ref.value, unit)
    if ref.kind == "schedule":
        schedule = network.schedules.get(ref.name)
        if ref.name.split(".")[0] in ("nodes", "elements", "controls"):  # written inline on the component
            return f"inline {schedule.kind if schedule else 'schedule'}"
        return f"inputs.{ref.name}"
    if ref.kind == "mode":
        return f"modes.{ref.name}"
    return ref.name


def _unit_of(sim, path: str) -> str:
    ref = sim.layout.variables.get(path)
    return ref.unit if ref is not None else "1"


def _controls_path(ref) -> str | None:
    """`controls.<name>` when an input reads a control block's signal."""
    if ref.kind == "variable" and ref.name.startswith("controls."):
        return ref.name.rsplit(".", 1)[0]
    return None


# -- sections ----------------------------------------------------------------------
def _nodes(sim) -> list[str]:
    from hitecc.model import registry

    net = sim.network
    rows = []
    for spec in net.nodes:
        cls = registry.lookup("node", spec.type_name)
        state = []
        inverse = {i: k for k, i in cls.boundary_keys.items()}
        for iname, ref in spec.inputs.items():
            state.append(f"{inverse.get(iname, iname)}={source(ref, cls.inputs[iname].unit, net)}")
        if state:
            state = ["boundary " + ", ".join(state)]
        if spec.init:
            units = {v.name: v.unit for v in sim.layout.domains[spec.domain].across}
            state.append("init " + ", ".join(f"{k}={number(v, units.get(k, 'K' if k == 'T' else '1'))}"
                                             for k, v in spec.init.items()))
        if spec.trim:
            state.append("trim " + ", ".join(v if k == "*" else f"{k} {v}" for k, v in spec.trim.items()))
        storage = [f"{p}={number(v, cls.params[p].unit)}" for p, v in spec.params.items()
                   if cls.params[p].choices is None and not cls.params[p].vector]
        rows.append([spec.name, spec.domain, spec.type_name, ", ".join(storage) or "-", "; ".join(state) or "-"])
    return [f"nodes ({len(rows)})"] + table(["node", "domain", "model", "parameters", "state"], rows)


def _elements(sim) -> list[str]:
    from hitecc.model import registry

    net = sim.network
    rows = []
    for spec in net.elements:
        cls = registry.lookup("element", spec.type_name)
        ports = ", ".join(f"{p} -> {n}" for p, n in spec.ports.items()) or "-"
        inputs = ", ".join(f"{i}={source(r, cls.inputs[i].unit, net)}" for i, r in spec.inputs.items()) or "-"
        rows.append([spec.name, spec.type_name, ports, inputs])
    return [f"elements ({len(rows)})"] + table(["element", "type", "ports", "inputs"], rows)


def counts(sim) -> list[dict]:
    """Unknowns (differential / algebraic) and equations per component type, promoted outputs last."""
    layout, system = sim.layout, sim.system
    merged: dict[tuple[str, str], dict] = {}
    for group in layout.groups:
        row = merged.setdefault((group.kind, group.cls.type_name), {
            "type": group.cls.type_name, "kind": group.kind, "instances": 0, "differential": 0,
            "algebraic": 0, "equations": 0})
        row["instances"] += group.n
        for idx in group.unknown_idx.values():
            diff = int(system.differential[idx].sum())
            row["differential"] += diff
            row["algebraic"] += len(idx) - diff
        row["equations"] += sum(len(rows) for rows in group.eq_rows.values())
    out = sorted(merged.values(), key=lambda r: (KIND_ORDER.get(r["kind"], 9), r["type"]))
    if layout.promotions:
        n = len(layout.promotions)
        out.append({"type": "(outputs read by others)", "kind": "promoted", "instances": 0, "differential": 0,
                    "algebraic": n, "equations": n})
    return out


def _counts(sim) -> list[str]:
    rows = counts(sim)
    total = {k: sum(r[k] for r in rows) for k in ("instances", "differential", "algebraic", "equations")}
    body = [[r["type"], r["kind"], r["instances"] or "-", r["differential"], r["algebraic"],
             r["differential"] + r["algebraic"], r["equations"]] for r in rows]
    body.append(["total", "", total["instances"], total["differential"], total["algebraic"],
                 total["differential"] + total["algebraic"], total["equations"]])
    lines = table(["component type", "kind", "instances", "differential", "algebraic", "unknowns", "equations"],
                  body)
    lines.insert(len(lines) - 1, "  " + "-" * (len(lines[1]) - 2))
    return ["unknowns and equations"] + lines


def control_rows(sim) -> list[dict]:
    """One record per control block: type, effector, control variable, loop, sensed, regulated."""
    from hitecc.model import registry

    net = sim.network
    by_name = {c.name: c for c in net.controls}
    drives: dict[str, list[str]] = defaultdict(list)  # controls.<name> -> inputs it writes
    for spec in net.nodes + net.elements + net.controls:
        for iname, ref in spec.inputs.items():
            target = _controls_path(ref)
            if target is not None:
                drives[target].append(f"{spec.path}.{iname}")

    def mode_reads(mode: str) -> list[str]:
        """Variables a mode's switch conditions read (a mode switched on a variable is feedback)."""
        spec = net.modes.get(mode)
        return [sw.when.lhs for sw in spec.switches if sw.when.lhs != "time"] if spec else []

    def reads_plant(name: str, seen: set) -> bool:
        """Whether a block reads a node or element variable, directly or through other blocks."""
        if name in seen:
            return False
        seen.add(name)
        for ref in by_name[name].inputs.values():
            if ref.kind == "mode" and mode_reads(ref.name):
                return True
            if ref.kind != "variable":
                continue
            if not ref.name.startswith("controls."):
                return True
            upstream = ref.name.split(".", 1)[1].rsplit(".", 1)[0]
            if upstream in by_name and reads_plant(upstream, seen):
                return True
        return False

    rows = []
    for spec in net.controls:
        cls = registry.lookup("control", spec.type_name)
        sensed = [ref.name for ref in spec.inputs.values() if ref.kind == "variable"]
        sensed += [f"modes.{ref.name} ({', '.join(mode_reads(ref.name))})" for ref in spec.inputs.values()
                   if ref.kind == "mode" and mode_reads(ref.name)]
        loop = "closed loop" if reads_plant(spec.name, set()) else "open loop"
        if spec.sample_rate:
            loop += f", sampled {spec.sample_rate:g} Hz"
        regulated = "-"
        if "setpoint" in spec.inputs:
            measure = spec.inputs.get("measure")
            unit = _unit_of(sim, measure.name) if measure is not None and measure.kind == "variable" else "1"
            regulated = source(spec.inputs["setpoint"], unit, net)
        rows.append({"control": spec.name, "type": spec.type_name,
                     "effector": ", ".join(drives.get(spec.path, [])) or "-",
                     "variable": f"{spec.path}.{cls.signal}", "loop": loop,
                     "sensed": ", ".join(sensed) or "-", "regulated": regulated})
    return rows


def _controls(sim) -> list[str]:
    rows = control_rows(sim)
    body = [[r["control"], r["type"], r["effector"], r["variable"], r["loop"], r["sensed"], r["regulated"]]
            for r in rows]
    return [f"controls ({len(rows)})"] + table(["control", "type", "effector", "control variable", "loop",
                                                "sensed", "regulated (set point)"], body)


def _monitors(sim) -> list[str]:
    rows = []
    for m in sim.network.monitors:
        unit = _unit_of(sim, m.variable)
        limits = [f"min {number(m.min, unit)}"] if m.min is not None else []
        limits += [f"max {number(m.max, unit)}"] if m.max is not None else []
        rows.append([m.name, m.variable, ", ".join(limits)])
    return [f"monitors ({len(rows)})"] + table(["monitor", "variable", "limits"], rows)


def _modes(sim) -> list[str]:
    rows = []
    for mode in sim.network.modes.values():
        switches = []
        for sw in mode.switches:
            unit = "s" if sw.when.lhs == "time" else _unit_of(sim, sw.when.lhs)
            text = f"{sw.when.lhs} {sw.when.op} {number(sw.when.rhs, unit)} -> {sw.to}"
            if sw.from_values:
                text += f" (from {', '.join(sw.from_values)})"
            switches.append(text)
        rows.append([mode.name, ", ".join(mode.values), mode.initial, "; ".join(switches) or "-"])
    return [f"modes ({len(rows)})"] + table(["mode", "values", "initial", "switches"], rows)


def read_includes(path, overrides: list[str] | None = None) -> list[list[str]]:
    """(name, file, parameters, connect) of every `include:`, nested ones under their prefix."""
    from hitecc.loader.network import apply_overrides
    from hitecc.loader.yaml_doc import load_yaml

    rows: list[list[str]] = []

    def walk(file: Path, prefix: str, doc_overrides, depth: int) -> None:
        doc = load_yaml(file)
        apply_overrides(doc, doc_overrides)
        section = doc.data.get("include") or {}
        if not isinstance(section, dict) or depth > 20:
            return
        for name, body in section.items():
            if not isinstance(body, dict) or "file" not in body:
                continue
            params = body.get("parameters") or {}
            connect = body.get("connect") or {}
            rows.append([prefix + str(name), str(body["file"]),
                         ", ".join(f"{k}={v}" for k, v in params.items()) or "-",
                         ", ".join(f"{k} -> {v}" for k, v in connect.items()) or "-"])
            child = file.parent / str(body["file"])
            if child.is_file():
                walk(child, f"{prefix}{name}.", [], depth + 1)

    walk(Path(path), "", overrides or [], 0)
    return rows


def describe(sim, includes: list[list[str]] | None = None) -> str:
    net = sim.network
    lines = [f"network {net.name} ({net.file})", ""]
    sections = [_nodes(sim), _elements(sim), _counts(sim)]
    if net.controls:
        sections.append(_controls(sim))
    if net.monitors:
        sections.append(_monitors(sim))
    if net.modes:
        sections.append(_modes(sim))
    if includes:
        sections.append([f"includes ({len(includes)})"] + table(["include", "file", "parameters", "connect"],
                                                                 includes))
    for section in sections:
        lines += section + [""]
    return "\n".join(lines).rstrip() + "\n"

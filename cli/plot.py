"""`hitecc plot RESULT VAR... [--output F.png]`: time plots of recorded variables.

RESULT is a recording (.rrd) or a table exported by `hitecc solve --csv/--parquet`. VARs are
variable paths or glob patterns (`nodes.*.p`). Variables sharing a unit share an axis (labelled
with the unit); the limits of monitors watching a plotted variable are drawn as dashed lines.
"""

from __future__ import annotations

import fnmatch
import sys
from dataclasses import dataclass, field
from pathlib import Path

from hitecc.cli.exit_codes import EXIT_INPUT, EXIT_OK

ORDER = 60
_GLOB = set("*?[")


def add_parser(sub) -> None:
    plot = sub.add_parser("plot", help="plot recorded variables to a PNG")
    plot.add_argument("result", help="a .rrd recording or a .csv/.parquet table from `hitecc solve`")
    plot.add_argument("variables", nargs="+", metavar="VAR", help="variable path or glob pattern, e.g. 'nodes.*.p'")
    plot.add_argument("--output", "-o", default=None, help="PNG file (default: RESULT with .png)")
    plot.add_argument("--title", default=None, help="figure title (default: the result file name)")
    plot.set_defaults(handler=run)


class SelectionError(ValueError):
    """A VAR matching no variable (with suggestions)."""


@dataclass
class Line:
    name: str
    times: object  # np.ndarray
    values: object


@dataclass
class Limit:
    label: str
    value: float


@dataclass
class Axis:
    """One subplot: the variables of one unit and the limits that bound them."""

    unit: str
    lines: list[Line] = field(default_factory=list)
    limits: list[Limit] = field(default_factory=list)

    @property
    def ylabel(self) -> str:
        unit = self.unit or "1"
        return f"{self.lines[0].name} [{unit}]" if len(self.lines) == 1 else f"[{unit}]"


def _is_limit(name: str) -> bool:
    parts = name.split(".")
    return len(parts) == 3 and parts[0] == "monitors" and parts[2] in ("limit_max", "limit_min")


def select(names: list[str], patterns: list[str]) -> list[str]:
    """Variables matching the patterns, in pattern order then recorded order, without repeats."""
    chosen: list[str] = []
    for pat in patterns:
        hits = [n for n in names if fnmatch.fnmatchcase(n, pat)] if _GLOB & set(pat) else \
            [n for n in names if n == pat]
        if not hits:
            from hitecc.errors import did_you_mean

            plain = pat.replace("*", "").replace("?", "")
            hint = did_you_mean(plain, names)
            msg = f"no recorded variable matches {pat!r}"
            if hint:
                msg += "; did you mean: " + ", ".join(repr(h) for h in hint) + "?"
            raise SelectionError(msg)
        chosen += [h for h in hits if h not in chosen]
    return chosen


def figure_data(table, patterns: list[str]) -> list[Axis]:
    """The plotted data: one Axis per unit, in first-seen order, with its lines and limits."""
    chosen = select(table.names, patterns)
    axes: dict[str, Axis] = {}
    for name in chosen:
        unit = table.units.get(name, "")
        t, v = table.series[name]
        axes.setdefault(unit, Axis(unit)).lines.append(Line(name, t, v))
    plotted = set(chosen)
    for name in table.names:
        if not _is_limit(name) or name in plotted:
            continue
        monitor, bound = name.split(".")[1], name.rsplit("_", 1)[-1]
        watched = table.monitors.get(monitor)
        unit = table.units.get(name, "")
        if watched is not None:  # known monitored variable: its axis, if plotted
            if watched not in plotted:
                continue
            unit = table.units.get(watched, unit)
        elif unit not in axes:  # no monitor map (a CSV): the axis of the same unit
            continue
        values = table.series[name][1]
        if len(values) and unit in axes:
            axes[unit].limits.append(Limit(f"{monitor} {bound} {float(values[0]):g}", float(values[0])))
    return list(axes.values())


def render(axes: list[Axis], output: str | Path, title: str | None = None):
    """Draw the axes to a PNG with matplotlib's Agg backend; returns the figure (closed)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 2.6 * len(axes) + 0.8), layout="constrained")
    subplots = fig.subplots(len(axes), 1, sharex=True, squeeze=False)[:, 0]
    for ax, data in zip(subplots, axes, strict=True):
        for line in data.lines:
            ax.plot(line.times, line.values, label=line.name, linewidth=1.4)
        for limit in data.limits:
            ax.axhline(limit.value, linestyle="--", color="tab:red", linewidth=1.1, label=limit.label)
        ax.set_ylabel(data.ylabel)
        ax.grid(True, alpha=0.3)
        if len(data.lines) + len(data.limits) > 1:
            ax.legend(fontsize="small", loc="best")
    subplots[-1].set_xlabel("time [s]")
    if title:
        fig.suptitle(title)
    output = Path(output)
    output.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(output, format="png", dpi=110)
    return fig


def run(args) -> int:
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        print("error: plotting needs matplotlib: pip install matplotlib", file=sys.stderr)
        return EXIT_INPUT
    from hitecc.record.export import read_result

    path = Path(args.result)
    if not path.is_file():
        print(f"{path}: error: no such result file", file=sys.stderr)
        return EXIT_INPUT
    try:
        table = read_result(path)
    except ValueError as exc:
        print(f"{path}: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    try:
        axes = figure_data(table, args.variables)
    except SelectionError as exc:
        print(f"{path}: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    output = Path(args.output) if args.output else path.with_suffix(".png")
    render(axes, output, args.title or path.name)
    print(f"wrote {output}")
    return EXIT_OK

"""`hitecc solve NET`: trim, transient, recording, summary."""

from __future__ import annotations

import sys
import time
from pathlib import Path

from hitecc.cli.exit_codes import EXIT_INPUT, EXIT_MONITOR, EXIT_OK, EXIT_SOLVER

ORDER = 10


def add_parser(sub) -> None:
    solve = sub.add_parser("solve", help="trim a network and run its transient")
    solve.add_argument("network")
    solve.add_argument("--steady", action="store_true", help="trim only, no transient")
    solve.add_argument("--t-end", type=str, default=None, help="end time (e.g. 10 or '10 s')")
    solve.add_argument("--set", dest="overrides", action="append", default=[], metavar="PATH=VALUE",
                       help="override a value, e.g. elements.pipe1.length=3m (repeatable)")
    solve.add_argument("--rrd", default=None, help="Rerun recording (default results/<network>.rrd)")
    solve.add_argument("--json", default=None, help="JSON summary file, '-' for stdout")
    solve.add_argument("--csv", default=None, metavar="FILE",
                       help="CSV table: one column per variable, SI unit in the header ('nodes.tank.T [K]')")
    solve.add_argument("--parquet", default=None, metavar="FILE", help="the same table as Parquet")
    solve.add_argument("--quiet", action="store_true", help="no progress bar or summary")
    solve.add_argument("--strict", action="store_true", help="exit 4 if a monitor limit is exceeded")
    solve.set_defaults(handler=run)


def run(args) -> int:
    # the recorder process starts first, so that its imports (rerun's) overlap this process's
    from hitecc.record import remote

    try:
        remote.prestart()
    except ValueError as exc:  # a bad HITECC_RECORDER: the environment is input too
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    if not remote.enabled():  # recording in this process: rerun's import, outside the timing
        import hitecc.record.recorder  # noqa: F401
    # imports are excluded from the reported timing (the component library's too)
    from hitecc.errors import InputError, Location
    from hitecc.model.registry import load_library
    from hitecc.simulate import Simulation
    from hitecc.units import registry, to_si

    registry()
    load_library()
    t_start = time.perf_counter()
    try:
        sim = Simulation.from_file(args.network, args.overrides)
        t_end = None
        if args.t_end is not None:
            try:
                t_end = to_si(_number_or_text(args.t_end), "s", what="--t-end")
            except InputError as exc:
                exc.location = Location(f"--t-end {args.t_end}")
                raise
    except InputError as exc:
        print(exc.format(), file=sys.stderr)
        return EXIT_INPUT
    sim.load_s = time.perf_counter() - t_start
    rrd = args.rrd or str(Path("results") / f"{Path(args.network).stem}.rrd")
    result = sim.run(steady=args.steady, t_end=t_end, rrd=rrd, progress=not args.quiet)
    summary = summary_of(result, rrd)
    csv, parquet = getattr(args, "csv", None), getattr(args, "parquet", None)
    if csv or parquet:  # also after a failure: the table holds what was computed
        from hitecc.record.export import export_result

        export_result(result, csv=csv, parquet=parquet)
    if args.json:
        from hitecc.record.summary import write_summary

        write_summary(summary, args.json)
    if not args.quiet and args.json != "-":
        from hitecc.record.summary import format_summary

        print(format_summary(summary))
    if result.status != "ok":
        print(result.error, file=sys.stderr)
        print(f"recorded up to the failure: {rrd}", file=sys.stderr)
        # a state outside a model's validity range is the network's fault, not the solver's
        return EXIT_INPUT if result.status == "invalid-state" else EXIT_SOLVER
    if args.strict and any(m["exceeded"] for m in result.monitors):
        return EXIT_MONITOR
    return EXIT_OK


def _number_or_text(text: str):
    try:
        return float(text)
    except ValueError:
        return text


def summary_of(result, rrd: str) -> dict:
    """The run's JSON summary (see hitecc.record.summary)."""
    from hitecc.record.summary import build_summary

    return build_summary(network=result.network, final_values=result.final, monitors=result.monitors,
                         solver=result.solver, sim_time_s=result.sim_time_s, timing=result.timing,
                         extra={"status": result.status, "error": result.error, "rrd": rrd,
                                "units": result.units, "sizing": result.sizing, "design": result.design,
                                **result.reports,
                                "events": [{"time": t, "event": e} for t, e in result.events]})

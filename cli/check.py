"""`hitecc check NET`: load, validate and run the structural checks without solving."""

from __future__ import annotations

import sys

from hitecc.cli.exit_codes import EXIT_INPUT, EXIT_OK

ORDER = 20


def add_parser(sub) -> None:
    check = sub.add_parser("check", help="load and check a network without solving")
    check.add_argument("network")
    check.add_argument("--set", dest="overrides", action="append", default=[], metavar="PATH=VALUE")
    check.set_defaults(handler=run)


def run(args) -> int:
    from hitecc.errors import InputError
    from hitecc.simulate import Simulation

    try:
        sim = Simulation.from_file(args.network, args.overrides)
    except InputError as exc:
        print(exc.format(), file=sys.stderr)
        return EXIT_INPUT
    s = sim.system
    print(f"{args.network}: ok ({s.n} unknowns, {s.pattern.nnz} nonzeros, "
          f"{s.fd_full.n_colours + s.fd_diff.n_colours} colours)")
    return EXIT_OK

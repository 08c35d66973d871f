"""The `hitecc` command. Each subcommand lives in its own module of this package
with `ORDER` (its place in `hitecc --help`), `add_parser(subparsers)` (which sets
`handler`) and `run(args) -> int`; modules are found by looking, so adding a
command is adding a file.

Exit codes (hitecc.cli.exit_codes): 0 ok, 2 bad input (a located message,
never a traceback), 3 solver failure (worst residuals named; what was
recorded is kept), 4 a monitor limit exceeded under --strict, 1 an internal error.
"""

from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import sys
import traceback

import numpy as np

import hitecc.cli
from hitecc.cli.exit_codes import EXIT_INTERNAL


def commands() -> list:
    """Subcommand modules of this package (those with `add_parser`), by their ORDER."""
    found = []
    for info in pkgutil.iter_modules(hitecc.cli.__path__):
        module = importlib.import_module(f"hitecc.cli.{info.name}")
        if hasattr(module, "add_parser"):
            found.append(module)
    return sorted(found, key=lambda m: (getattr(m, "ORDER", 100), m.__name__))


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="hitecc", description="Transient network solver for TBCC systems")
    sub = parser.add_subparsers(dest="command", required=True)
    for module in commands():
        module.add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        # Newton and line-search iterates may leave a model's domain (a negative pressure ratio, say): the
        # solvers reject them, so numpy's warnings about them are noise to a user (kept with HITECC_DEBUG)
        quiet = "ignore" if not os.environ.get("HITECC_DEBUG") else "warn"
        with np.errstate(invalid=quiet, divide=quiet, over=quiet):
            return args.handler(args)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # an engine bug, not bad input: say so briefly
        if os.environ.get("HITECC_DEBUG"):
            traceback.print_exc()
        print(f"internal error: {type(exc).__name__}: {exc} (set HITECC_DEBUG=1 for the traceback)",
              file=sys.stderr)
        return EXIT_INTERNAL


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

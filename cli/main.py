"""The `hitecc` command. Each subcommand lives in its own module with
`add_parser(subparsers)` (which sets `handler`) and `run(args) -> int`.

Exit codes (hitecc.cli.exit_codes): 0 ok, 2 bad input (a located message,
never a traceback), 3 solver failure (worst residuals named; what was
recorded is kept), 4 a monitor limit exceeded under --strict, 1 an internal error.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import traceback

from hitecc.cli.exit_codes import EXIT_INTERNAL

# one module per subcommand, in the order `hitecc --help` lists them
COMMANDS = [
    "hitecc.cli.solve",
    "hitecc.cli.check",
]


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="hitecc", description="Transient network solver for TBCC systems")
    sub = parser.add_subparsers(dest="command", required=True)
    for name in COMMANDS:
        importlib.import_module(name).add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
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

"""`hitecc reference [--output docs/reference.md] [--check]`: the component reference in Markdown.

Without options the reference is printed. `--output F` writes it to F;
`--check` writes nothing and exits 1 if F (default docs/reference.md) differs
from what would be generated, for CI.
"""

from __future__ import annotations

import difflib
import sys
from pathlib import Path

from hitecc.cli.exit_codes import EXIT_OK
from hitecc.cli.output import write_text_output

ORDER = 50
EXIT_STALE = 1


def add_parser(sub) -> None:
    ref = sub.add_parser("reference", help="generate the component reference (Markdown) from the registry")
    ref.add_argument("--output", "-o", default=None, metavar="FILE",
                     help="write to FILE (with --check: the file to compare, default docs/reference.md)")
    ref.add_argument("--check", action="store_true",
                     help="exit 1 if the file differs from what would be generated (writes nothing)")
    ref.set_defaults(handler=run)


def run(args) -> int:
    from hitecc.reference import DEFAULT_PATH, reference_markdown

    text = reference_markdown()
    if args.check:
        path = Path(args.output or DEFAULT_PATH)
        try:
            current = path.read_text(encoding="utf-8")
        except OSError:
            print(f"{path}: missing; generate it with `hitecc reference --output {path}`", file=sys.stderr)
            return EXIT_STALE
        if current == text:
            print(f"{path}: up to date")
            return EXIT_OK
        diff = list(difflib.unified_diff(current.splitlines(), text.splitlines(), f"{path} (committed)",
                                         f"{path} (generated)", lineterm="", n=1))
        shown = diff[:40] + ([f"... ({len(diff) - 40} more diff lines)"] if len(diff) > 40 else [])
        print(f"{path} is out of date with the component registry; regenerate it with "
              f"`hitecc reference --output {path}`", file=sys.stderr)
        print("\n".join(shown), file=sys.stderr)
        return EXIT_STALE
    return write_text_output(text, args.output, "reference")

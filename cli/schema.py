"""`hitecc schema [--output F]`: the JSON Schema of the network format, from the registry.

Point an editor at it to get completion, hover text and misspelling checks in
network files, e.g. with the YAML language server:

    hitecc schema --output network.schema.json
    # first line of a network file:
    # yaml-language-server: $schema=../network.schema.json
"""

from __future__ import annotations

import sys
from pathlib import Path

from hitecc.cli.exit_codes import EXIT_INPUT, EXIT_OK

ORDER = 40


def add_parser(sub) -> None:
    schema = sub.add_parser("schema", help="print the JSON Schema of the network format")
    schema.add_argument("--output", "-o", default=None, metavar="FILE", help="write to FILE instead of stdout")
    schema.add_argument("--draft", choices=("2020-12", "7"), default="2020-12",
                        help="JSON Schema draft to declare (the keywords used mean the same in both)")
    schema.set_defaults(handler=run)


def run(args) -> int:
    from hitecc.schema import schema_text

    text = schema_text(args.draft)
    if args.output is None or args.output == "-":
        sys.stdout.write(text)
        return EXIT_OK
    try:
        Path(args.output).write_text(text, encoding="utf-8")
    except OSError as exc:
        print(f"{args.output}: error: cannot write the schema: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_INPUT
    print(f"wrote {args.output} ({len(text)} bytes)")
    return EXIT_OK

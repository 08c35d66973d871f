"""`hitecc schema [--output F]`: the JSON Schema of the network format, from the registry.

Point an editor at it to get completion, hover text and misspelling checks in
network files, e.g. with the YAML language server:

    hitecc schema --output network.schema.json
    # first line of a network file:
    # yaml-language-server: $schema=../network.schema.json
"""

from __future__ import annotations

from hitecc.cli.output import write_text_output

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
    return write_text_output(text, args.output, "schema")

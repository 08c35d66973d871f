"""Writing a command's text result to stdout or a file (shared by `schema` and `reference`)."""

from __future__ import annotations

import sys
from pathlib import Path

from hitecc.cli.exit_codes import EXIT_INPUT, EXIT_OK


def write_text_output(text: str, output: str | None, what: str) -> int:
    """Print `text` (output None or "-") or write it to `output`; exit code 2 if it cannot be written."""
    if output is None or output == "-":
        sys.stdout.write(text)
        return EXIT_OK
    try:
        Path(output).write_text(text, encoding="utf-8")
    except OSError as exc:
        print(f"{output}: error: cannot write the {what}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_INPUT
    print(f"wrote {output} ({len(text)} bytes)")
    return EXIT_OK

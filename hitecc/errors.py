"""Error types shared by the whole engine.

InputError is the only error a user's bad input may produce: it carries a
source location (file:line:col and the YAML path), what is wrong, what is
allowed and "did you mean" suggestions. The CLI maps it to exit code 2.

SolverError is a numerical failure (Newton did not converge, step size
underflow); it names the worst residuals. The CLI maps it to exit code 3.

DomainError is raised by an element kernel when an iterate leaves the domain
where its law is defined (a negative pressure under a logarithm, say). The
Newton solvers catch it and shorten the step; it never reaches the user
unless no step length works.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Location:
    """Where a value came from: file, 1-based line and column, and the YAML path."""

    file: str = "<input>"
    line: int = 0
    col: int = 0
    yaml_path: str = ""

    def prefix(self) -> str:
        if self.line:
            return f"{self.file}:{self.line}:{self.col}"
        return self.file

    def with_path(self, yaml_path: str) -> Location:
        return Location(self.file, self.line, self.col, yaml_path)


def did_you_mean(name: str, candidates, n: int = 3, cutoff: float = 0.6) -> list[str]:
    """Closest matches of `name` among `candidates` (difflib ratio)."""
    return difflib.get_close_matches(str(name), [str(c) for c in candidates], n=n, cutoff=cutoff)


@dataclass
class InputError(Exception):
    """A located, explained problem with the user's input."""

    message: str
    location: Location = field(default_factory=Location)
    allowed: str | None = None
    suggestions: list[str] = field(default_factory=list)
    source_line: str | None = None

    def __post_init__(self):
        super().__init__(self.message)

    def format(self) -> str:
        head = f"{self.location.prefix()}: error"
        if self.location.yaml_path:
            head += f" at {self.location.yaml_path}"
        lines = [f"{head}: {self.message}"]
        if self.allowed:
            lines.append(f"  allowed: {self.allowed}")
        if self.suggestions:
            lines.append("  did you mean: " + ", ".join(repr(s) for s in self.suggestions) + "?")
        if self.source_line is None and self.location.line:
            self.source_line = _read_line(self.location.file, self.location.line)
        if self.source_line is not None and self.location.line:
            lines.append(f"  {self.location.line:>4} | {self.source_line.rstrip()}")
            lines.append("       | " + " " * max(self.location.col - 1, 0) + "^")
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.format()


def _read_line(file: str, line: int) -> str | None:
    """The source line for the caret display when the raiser did not have the text at hand."""
    try:
        with open(file, encoding="utf-8") as handle:
            for number, text in enumerate(handle, start=1):
                if number == line:
                    return text
    except (OSError, UnicodeDecodeError):
        return None
    return None


class DomainError(ArithmeticError):
    """An iterate outside the domain of an element law (handled by step shortening)."""


@dataclass
class WorstResidual:
    """One named entry of a failure report."""

    owner: str  # e.g. "elements.pipe1" or "nodes.tank"
    equation: str  # e.g. "momentum"
    value: float  # raw residual in SI units
    scale: float  # nominal scale of that equation

    def format(self) -> str:
        scaled = self.value / self.scale
        return f"{self.owner}.{self.equation}: {self.value:.4g} (scale {self.scale:.3g}, scaled {scaled:.3g})"


class SolverError(Exception):
    """Numerical failure; carries the worst residuals by name and the last iterate."""

    def __init__(self, message: str, worst: list[WorstResidual] | None = None, t: float | None = None,
                 y=None):
        self.message = message
        self.jacobian = None  # the singular matrix, when that is the failure
        self.worst = worst or []
        self.t = t
        self.y = y
        super().__init__(message)

    def format(self) -> str:
        lines = [f"solver failure: {self.message}"]
        if self.t is not None:
            lines[0] += f" (at t = {self.t:.6g} s)"
        if self.worst:
            lines.append("  worst residuals:")
            lines += ["    " + w.format() for w in self.worst]
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.format()

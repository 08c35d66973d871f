"""Small generic validation helpers for the network builder.

Each helper either returns the (checked) value or raises a located
InputError built with `Doc.error`, so every message the user sees names the
file, line, column and YAML path, says what is allowed, and suggests the
closest valid spelling.
"""

from __future__ import annotations

import math
import numbers
import re
from collections.abc import Iterable

from hitecc.errors import did_you_mean

NAME_RE = re.compile(r"[A-Za-z_][A-Za-z0-9_\-]*")
MAX_ALLOWED_SHOWN = 20


def describe(value) -> str:
    """'a list', 'a string ('abc')', 'a number (3)'... for "expected X, got Y" messages."""
    if isinstance(value, bool):
        return f"a boolean ({str(value).lower()})"
    if value is None:
        return "nothing (null)"
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, (list, tuple)):
        return "a list"
    if isinstance(value, str):
        return f"a string ('{value}')"
    if isinstance(value, numbers.Real):
        return f"a number ({value})"
    return type(value).__name__


def check_mapping(doc, path: tuple, value, what: str = "") -> dict:
    """`value` must be a mapping (key: value block)."""
    if not isinstance(value, dict):
        subject = f" for {what}" if what else ""
        raise doc.error(f"expected a mapping{subject}, got {describe(value)}", tuple(path))
    return value


def check_keys(doc, path: tuple, mapping: dict, allowed: Iterable[str], required: Iterable[str] = ()) -> None:
    """No key outside `allowed` (error at the key itself), every `required` key present."""
    path = tuple(path)
    allowed = sorted(set(allowed) | set(required))
    for key in mapping:
        if key not in allowed:
            raise doc.error(f"unknown key '{key}'", path + (key,), key=True, allowed=", ".join(allowed),
                            suggestions=did_you_mean(key, allowed))
    for key in required:
        if key not in mapping:
            # point at the mapping's own key (`pipe1:`), not at the first line of its body
            raise doc.error(f"missing required key '{key}'", path, key=bool(path), allowed=", ".join(allowed))


def _allowed_text(choices: list[str]) -> str:
    shown = ", ".join(choices[:MAX_ALLOWED_SHOWN])
    return shown + (", ..." if len(choices) > MAX_ALLOWED_SHOWN else "")


def check_choice(doc, path: tuple, value, choices: Iterable, what: str):
    """`value` must be one of `choices`, e.g. an element type from the library."""
    names = sorted(str(c) for c in choices)
    if not isinstance(value, str) or value not in names:
        shown = value if isinstance(value, str) else describe(value)
        raise doc.error(f"unknown {what} '{shown}'", tuple(path), allowed=_allowed_text(names),
                        suggestions=did_you_mean(value, names) if isinstance(value, str) else [])
    return value


def check_name(doc, path: tuple, name, what: str = "name") -> str:
    """A node/element name: a letter or '_' first, then letters, digits, '_' or '-'."""
    path = tuple(path)
    # Names are usually mapping keys (`elements: {pump: ...}`): then point at the key.
    key = bool(path) and path[-1] == name and path in doc.key_locs
    if not isinstance(name, str):
        raise doc.error(f"invalid {what}: expected a name, got {describe(name)}", path, key=key)
    if not NAME_RE.fullmatch(name):
        raise doc.error(f"invalid {what} '{name}'", path, key=key,
                        allowed="a letter or '_' followed by letters, digits, '_' or '-'")
    return name


def _fmt(x: float, unit: str) -> str:
    text = f"{x:.12g}"
    return f"{text} {unit}" if unit and unit != "1" else text


def check_number(doc, path: tuple, value, bounds=(None, None), what: str = "value", unit: str = "") -> float:
    """`value` (already SI, in `unit`) must be a real number within inclusive `bounds` (lo, hi)."""
    path = tuple(path)
    lo, hi = bounds
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise doc.error(f"{what}: expected a number, got {describe(value)}", path)
    if math.isnan(value):
        raise doc.error(f"{what}: not a number (nan)", path)
    if lo is not None and hi is not None:
        allowed = f"{_fmt(lo, unit)} <= {what} <= {_fmt(hi, unit)}"
    elif lo is not None:
        allowed = f"{what} >= {_fmt(lo, unit)}"
    elif hi is not None:
        allowed = f"{what} <= {_fmt(hi, unit)}"
    else:
        return float(value)
    if lo is not None and value < lo:
        head = f"negative {what}" if lo == 0 else f"{what} too small"
        raise doc.error(f"{head}: {_fmt(value, unit)} is below the lower bound {_fmt(lo, unit)}", path,
                        allowed=allowed)
    if hi is not None and value > hi:
        raise doc.error(f"{what} too large: {_fmt(value, unit)} is above the upper bound {_fmt(hi, unit)}",
                        path, allowed=allowed)
    return float(value)


"""Units at the edges, SI inside.

Input values are either bare numbers (taken as SI) or strings such as
"3 bar", "25 degC", "9000 rpm". `to_si` converts them to the SI unit the
caller expects and returns a plain float; everything past the loader works
in SI floats only. Conversion uses one pint registry, built lazily because
importing pint costs a noticeable fraction of a second.
"""

from __future__ import annotations

import re

import numpy as np

from hitecc.errors import InputError, Location, did_you_mean
from hitecc.loader.checks import describe
from hitecc.loader.yaml_doc import render_path

_REGISTRY = None

# Human names and example input units for the SI units the engine asks for.
_DIMENSIONS: dict[str, tuple[str, str]] = {
    "Pa": ("pressure", "Pa, bar, kPa, MPa, psi, atm"),
    "K": ("temperature", "K, degC, degF, degR"),
    "kg/s": ("mass flow", "kg/s, g/s, kg/h, lbm/s"),
    "m": ("length", "m, cm, mm, in, ft"),
    "m^2": ("area", "m^2, cm^2, mm^2, in^2, ft^2"),
    "m^3": ("volume", "m^3, L, cm^3, in^3, ft^3"),
    "s": ("time", "s, ms, min, h"),
    "W": ("power", "W, kW, MW, hp"),
    "J/kg": ("specific enthalpy", "J/kg, kJ/kg, BTU/lb"),
    "rad/s": ("angular speed", "rad/s, rpm, deg/s"),
    "N*m": ("torque", "N*m, kN*m, lbf*ft"),
    "N": ("force", "N, kN, lbf"),
    "kg": ("mass", "kg, g, lbm"),
    "1": ("dimensionless", "1, %, percent"),
    "rad": ("angle", "rad, deg"),
    "kg/m^3": ("density", "kg/m^3, g/cm^3, lbm/ft^3"),
    "J/(kg*K)": ("specific heat", "J/(kg*K), kJ/(kg*K)"),
    "W/(m*K)": ("thermal conductivity", "W/(m*K)"),
    "Pa*s": ("dynamic viscosity", "Pa*s, cP"),
    "kg*m^2": ("moment of inertia", "kg*m^2, lbm*ft^2"),
}
_ALIASES = {"m2": "m^2", "m3": "m^3", "N m": "N*m", "m*N": "N*m", "m**2": "m^2", "m**3": "m^3",
            "": "1", "dimensionless": "1"}

# Candidates for "did you mean" on an unknown unit.
COMMON_UNITS = sorted({
    "Pa", "kPa", "MPa", "bar", "mbar", "psi", "atm", "K", "degC", "degF", "degR", "kg/s", "g/s", "kg/h",
    "lbm/s", "lbm", "m", "cm", "mm", "km", "in", "ft", "m^2", "cm^2", "mm^2", "m^3", "L", "cm^3", "s", "ms",
    "min", "h", "W", "kW", "MW", "hp", "J", "kJ", "J/kg", "kJ/kg", "rad/s", "rpm", "Hz", "deg", "rad",
    "N*m", "N", "kN", "lbf", "kg", "g", "percent", "%",
})

_QUANTITY_RE = re.compile(r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*")


def registry():
    """The single pint UnitRegistry (built on first use)."""
    global _REGISTRY
    if _REGISTRY is None:
        import pint  # lazy: keeps `import hitecc` fast

        try:  # pint's definition cache (user cache dir) cuts the build from ~0.3 s to ~0.02 s
            ureg = pint.UnitRegistry(cache_folder=":auto:")
        except Exception:  # read-only home, no appdirs: build without the cache
            ureg = pint.UnitRegistry()
        for name, definition in (("rpm", "rpm = revolution / minute"), ("lbm", "lbm = pound"),
                                 ("m2", "m2 = meter ** 2"), ("m3", "m3 = meter ** 3")):
            if name not in ureg:
                ureg.define(definition)
        _REGISTRY = ureg
    return _REGISTRY


def _canonical(si_unit: str) -> str:
    s = si_unit.strip()
    return _ALIASES.get(s, s)


def dimension_name(si_unit: str) -> str:
    """Human name of the quantity measured in `si_unit`, e.g. "Pa" -> "pressure"."""
    key = _canonical(si_unit)
    if key in _DIMENSIONS:
        return _DIMENSIONS[key][0]
    try:  # an uncommon spelling of a known unit: compare dimensionalities
        dim = registry().parse_units(key).dimensionality
        for name, (human, _) in _DIMENSIONS.items():
            if registry().parse_units(name).dimensionality == dim:
                return human
        return str(dim)
    except Exception:
        return si_unit


def _fail(doc, path, message, allowed=None, suggestions=None) -> InputError:
    if doc is not None:
        return doc.error(message, tuple(path), allowed=allowed, suggestions=suggestions)
    return InputError(message, Location(yaml_path=render_path(tuple(path))), allowed=allowed,
                      suggestions=list(suggestions or []))


def _si_units(si_unit: str):
    key = _canonical(si_unit)
    ureg = registry()
    return ureg.dimensionless if key == "1" else ureg.parse_units(key)


def _parse_unit(unit_text: str, shown: str, doc, path, what: str = ""):
    """Parse a unit string; unknown or malformed units become a located InputError."""
    import pint

    prefix = f"{what}: " if what else ""
    text = "percent" if unit_text == "%" else unit_text
    try:
        return registry().parse_units(text)
    except pint.UndefinedUnitError as exc:
        names = exc.unit_names if isinstance(exc.unit_names, (list, tuple)) else [exc.unit_names]
        bad = str(names[0]) if names else unit_text
        raise _fail(doc, path, f"{prefix}cannot read '{shown}' as a quantity: unknown unit '{bad}'",
                    suggestions=did_you_mean(bad, COMMON_UNITS)) from None
    except Exception as exc:  # pint raises assorted syntax errors for malformed expressions
        detail = f" ({exc})" if str(exc).strip() else ""
        raise _fail(doc, path, f"{prefix}cannot read '{shown}' as a quantity: bad unit '{unit_text}'{detail}",
                    suggestions=did_you_mean(unit_text, COMMON_UNITS)) from None


def _convert(number: float, unit, shown: str, si_unit: str, doc, path, what: str) -> float:
    import pint

    ureg = registry()
    quantity = ureg.Quantity(number, unit)
    try:
        return float(quantity.to(_si_units(si_unit)).magnitude)
    except pint.DimensionalityError:
        dim = str(quantity.dimensionality)
        dim = "[dimensionless]" if dim == "dimensionless" else dim
        name = dimension_name(si_unit)
        article = "an" if name[0] in "aeiou" else "a"
        prefix = f"{what}: " if what else ""
        message = f'{prefix}"{shown}" has dimension {dim}, expected {article} {name} [{si_unit}]'
        raise _fail(doc, path, message, allowed=_examples(si_unit)) from None
    except pint.PintError as exc:  # e.g. offset units inside a compound unit
        raise _fail(doc, path, f"cannot convert '{shown}' to {si_unit}: {exc}") from None


def _check_number_type(value, si_unit, doc, path, what):
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating, str)):
        prefix = f"{what}: " if what else ""
        raise _fail(doc, path, f"{prefix}expected a number or a quantity such as '{_example(si_unit)}', "
                    f"got {describe(value)}", allowed=_examples(si_unit))


def _examples(si_unit: str) -> str:
    """Example input units of the right dimension (for the `allowed:` line)."""
    return _DIMENSIONS.get(_canonical(si_unit), (None, si_unit))[1]


def _example(si_unit: str) -> str:
    units = _examples(si_unit).split(", ")
    return f"3 {units[1] if len(units) > 1 else units[0]}"


def _float(value, doc, path, what) -> float:
    try:
        return float(value)
    except OverflowError:
        prefix = f"{what}: " if what else ""
        raise _fail(doc, path, f"{prefix}number too large: {str(value)[:20]}...") from None


def check_unit(unit: str, doc=None, path=(), what: str = ""):
    """Validate a unit name on its own (a YAML `unit:` key)."""
    return _parse_unit(unit.strip(), unit, doc, path, what)


def to_si(value, si_unit: str, *, doc=None, path=(), what: str = "") -> float:
    """Convert a bare number (already SI) or a string like "3 bar" to a float in `si_unit`."""
    _check_number_type(value, si_unit, doc, path, what)
    if not isinstance(value, str):
        return _float(value, doc, path, what)
    m = _QUANTITY_RE.fullmatch(value)
    if m is None:
        prefix = f"{what}: " if what else ""
        raise _fail(doc, path, f"{prefix}cannot read '{value}' as a quantity: expected a number followed "
                    f"by a unit, e.g. '{_example(si_unit)}'")
    number, unit_text = float(m.group(1)), m.group(2)
    if not unit_text:
        return number  # "3" written as a string: a bare number, i.e. SI
    affine = _AFFINE.get((unit_text, si_unit))
    if affine is not None:  # pint parsing costs ~0.5 ms; a network repeats few units
        return number * affine[0] + affine[1]
    unit = _parse_unit(unit_text, value, doc, path, what)
    result = _convert(number, unit, value, si_unit, doc, path, what)
    # every unit conversion is affine (offsets only for temperatures): cache a*x + b
    zero = _convert(0.0, unit, value, si_unit, doc, path, what)
    one = _convert(1.0, unit, value, si_unit, doc, path, what)
    _AFFINE[(unit_text, si_unit)] = (one - zero, zero)
    return result


_AFFINE: dict[tuple[str, str], tuple[float, float]] = {}


def to_si_array(values, si_unit: str, *, doc=None, path=(), what: str = "") -> np.ndarray:
    """Convert each item of a list with `to_si`; errors name the item's index."""
    return to_si_list(values, None, si_unit, doc=doc, path=path, what=what)


def to_si_list(values, unit: str | None, si_unit: str, doc=None, path=(), what: str = "",
               unit_path=None) -> np.ndarray:
    """Convert a list whose bare numbers are in `unit` (e.g. from a YAML `unit: bar` key).

    With `unit=None` bare numbers are SI. Items written with their own unit
    ("3 bar") keep it. `unit_path` locates errors about `unit` itself.
    """
    path = tuple(path)
    if not isinstance(values, (list, tuple, np.ndarray)):
        prefix = f"{what}: " if what else ""
        raise _fail(doc, path, f"{prefix}expected a list of numbers, got {describe(values)}")
    parsed = None
    if unit is not None:
        upath = path if unit_path is None else tuple(unit_path)
        if not isinstance(unit, str):
            raise _fail(doc, upath, f"a unit must be a string such as 'bar', got {describe(unit)}")
        parsed = _parse_unit(unit.strip(), unit, doc, upath, what)
        _convert(1.0, parsed, f"1 {unit}", si_unit, doc, upath, what)  # wrong dimension even if list is empty
    out = np.empty(len(values), dtype=float)
    for i, item in enumerate(values):
        ipath = path + (i,)
        if parsed is not None and not isinstance(item, str):
            _check_number_type(item, si_unit, doc, ipath, what)
            out[i] = _convert(float(item), parsed, f"{item} {unit}", si_unit, doc, ipath, what)
        else:
            out[i] = to_si(item, si_unit, doc=doc, path=ipath, what=what)
    return out



def to_si_base(value, *, doc=None, path=(), what: str = "") -> float:
    """Convert a number or quantity of ANY dimension to SI base units (control signals).

    Control blocks are dimension-agnostic: a PI's set point may be "550 K" or
    "4 MPa"; the block works on the SI magnitude either way.
    """
    _check_number_type(value, "1", doc, path, what)
    if not isinstance(value, str):
        return _float(value, doc, path, what)
    m = _QUANTITY_RE.fullmatch(value)
    if m is None:
        raise _fail(doc, path, f"cannot read '{value}' as a quantity: expected a number followed by a unit")
    number, unit_text = float(m.group(1)), m.group(2)
    if not unit_text:
        return number
    unit = _parse_unit(unit_text, value, doc, path, what)
    return float(registry().Quantity(number, unit).to_base_units().magnitude)

"""Unit conversion at the input edge: strings with units -> SI floats."""

import math
import subprocess
import sys

import numpy as np
import pytest

from hitecc.errors import InputError
from hitecc.loader.yaml_doc import load_yaml_text
from hitecc.units import dimension_name, to_si, to_si_array, to_si_list


@pytest.mark.parametrize("text, si, expected", [
    ("3 bar", "Pa", 3e5),
    ("1 psi", "Pa", 6894.757293168),
    ("25 degC", "K", 298.15),
    ("550 K", "K", 550.0),
    ("32 degF", "K", 273.15),
    ("9 degR", "K", 5.0),
    ("9000 rpm", "rad/s", 9000 * 2 * math.pi / 60),
    ("2 cm", "m", 0.02),
    ("1 in", "m", 0.0254),
    ("1 ft", "m", 0.3048),
    ("12 kg/s", "kg/s", 12.0),
    ("1 lbm/s", "kg/s", 0.45359237),
    ("1e-3 m^2", "m^2", 1e-3),
    ("2 L", "m^3", 2e-3),
    ("1 m3", "m^3", 1.0),
    ("5 %", "1", 0.05),
    ("5 percent", "1", 0.05),
    ("2 kW", "W", 2000.0),
    ("1 hp", "W", 745.69987158227),
    ("3 N*m", "N*m", 3.0),
    ("180 deg", "rad", math.pi),
    ("-1.5e2 kPa", "Pa", -1.5e5),
])
def test_conversions(text, si, expected):
    assert to_si(text, si) == pytest.approx(expected, rel=1e-12)


def test_bare_numbers_are_si():
    assert to_si(3, "Pa") == 3.0 and type(to_si(3, "Pa")) is float
    assert to_si(np.float64(2.5), "K") == 2.5
    assert to_si("7", "m") == 7.0


def test_wrong_dimension_names_quantity_and_line():
    doc = load_yaml_text("tank:\n  pressure: 3 kg\n", "net.yaml")
    with pytest.raises(InputError) as e:
        to_si(doc.data["tank"]["pressure"], "Pa", doc=doc, path=("tank", "pressure"))
    err = e.value
    assert err.message == '"3 kg" has dimension [mass], expected a pressure [Pa]'
    assert (err.location.line, err.location.col) == (2, 13)
    assert "bar" in err.allowed and "psi" in err.allowed
    assert "net.yaml:2:13" in err.format()


def test_unknown_unit_suggests():
    doc = load_yaml_text("p: 3 barr\n")
    with pytest.raises(InputError) as e:
        to_si(doc.data["p"], "Pa", doc=doc, path=("p",))
    assert e.value.message == "cannot read '3 barr' as a quantity: unknown unit 'barr'"
    assert "bar" in e.value.suggestions
    assert e.value.location.line == 1


@pytest.mark.parametrize("value, fragment", [
    (True, "boolean"), (None, "null"), ([1, 2], "list"), ("bar", "number followed by a unit"),
])
def test_not_a_quantity(value, fragment):
    with pytest.raises(InputError, match=fragment):
        to_si(value, "Pa", path=("x",))


def test_error_without_doc_has_yaml_path():
    with pytest.raises(InputError) as e:
        to_si("3 kg", "m", path=("pipe", "length"), what="pipe length")
    assert e.value.location.yaml_path == "pipe.length"
    assert e.value.message.startswith("pipe length:") and "length [m]" in e.value.message


def test_array_conversion_and_item_paths():
    doc = load_yaml_text("p: [1 bar, 2 bar, 3 kg]\n")
    assert to_si_array(["1 bar", 5], "Pa").tolist() == [1e5, 5.0]
    with pytest.raises(InputError) as e:
        to_si_array(doc.data["p"], "Pa", doc=doc, path=("p",))
    assert e.value.location.yaml_path == "p[2]"
    assert e.value.location.col == 19


def test_list_with_unit_key():
    out = to_si_list([1, 2.5, "1 psi"], "bar", "Pa")
    np.testing.assert_allclose(out, [1e5, 2.5e5, 6894.757293168])
    np.testing.assert_allclose(to_si_list([0, 100], "degC", "K"), [273.15, 373.15])
    assert to_si_list([1, 2], None, "Pa").tolist() == [1.0, 2.0]
    with pytest.raises(InputError, match="expected a pressure"):
        to_si_list([], "kg", "Pa", unit_path=("u",))


def test_dimension_names():
    assert dimension_name("Pa") == "pressure"
    assert dimension_name("kg/s") == "mass flow"
    assert dimension_name("N m") == "torque"
    assert dimension_name("kg/(m*s^2)") == "pressure"
    assert dimension_name("1") == "dimensionless"


def test_import_does_not_load_pint():
    code = "import sys, hitecc.units; print('pint' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"

"""Generic validation helpers: every error is located and explains what is allowed."""

import pytest

from hitecc.errors import InputError
from hitecc.loader.checks import check_choice, check_keys, check_mapping, check_name, check_number
from hitecc.loader.yaml_doc import load_yaml_text

TEXT = """\
elements:
  pipe1:
    type: pipe
    lenght: 2 m
    diameter: 0.1
  3bad:
    type: centrifugal-pmup
  list_elem: [1, 2]
"""


@pytest.fixture
def doc():
    return load_yaml_text(TEXT, "net.yaml")


def test_unknown_key_located_at_key_with_suggestion(doc):
    pipe = doc.data["elements"]["pipe1"]
    with pytest.raises(InputError) as e:
        check_keys(doc, ("elements", "pipe1"), pipe, allowed=["type", "length", "diameter"])
    err = e.value
    assert err.message == "unknown key 'lenght'"
    assert (err.location.line, err.location.col) == (4, 5)
    assert err.suggestions == ["length"]
    assert err.allowed == "diameter, length, type"
    assert err.source_line == "    lenght: 2 m"


def test_missing_required_key(doc):
    pipe = doc.data["elements"]["pipe1"]
    allowed = ["type", "lenght", "diameter"]
    with pytest.raises(InputError) as e:
        check_keys(doc, ("elements", "pipe1"), pipe, allowed=allowed, required=["length"])
    assert e.value.message == "missing required key 'length'"
    assert e.value.location.line == 2  # at the `pipe1:` key, not the first line of its body
    check_keys(doc, ("elements", "pipe1"), pipe, allowed=allowed, required=["type"])


def test_check_mapping(doc):
    assert check_mapping(doc, ("elements",), doc.data["elements"]) is doc.data["elements"]
    with pytest.raises(InputError) as e:
        check_mapping(doc, ("elements", "list_elem"), doc.data["elements"]["list_elem"])
    assert e.value.message == "expected a mapping, got a list"
    assert e.value.location.line == 8


def test_check_choice_suggests_and_truncates(doc):
    choices = ["centrifugal-pump", "pipe"] + [f"type{i:02d}" for i in range(30)]
    path = ("elements", "3bad", "type")
    with pytest.raises(InputError) as e:
        check_choice(doc, path, "centrifugal-pmup", choices, "element type")
    err = e.value
    assert err.message == "unknown element type 'centrifugal-pmup'"
    assert err.suggestions[0] == "centrifugal-pump"
    assert err.allowed.endswith(", ...") and err.allowed.count(",") == 20
    assert err.location.line == 7
    assert check_choice(doc, path, "pipe", choices, "element type") == "pipe"


def test_check_name(doc):
    assert check_name(doc, ("elements", "pipe1"), "pipe1") == "pipe1"
    assert check_name(doc, ("x",), "_a-b_2") == "_a-b_2"
    with pytest.raises(InputError) as e:
        check_name(doc, ("elements", "3bad"), "3bad")
    assert e.value.message == "invalid name '3bad'"
    assert (e.value.location.line, e.value.location.col) == (6, 3)  # at the key
    with pytest.raises(InputError, match="expected a name"):
        check_name(doc, ("x",), 5)


def test_check_number_bounds(doc):
    path = ("elements", "pipe1", "lenght")
    with pytest.raises(InputError) as e:
        check_number(doc, path, -2.0, bounds=(0, None), what="length", unit="m")
    assert e.value.message == "negative length: -2 m is below the lower bound 0 m"
    assert e.value.allowed == "length >= 0 m"
    assert e.value.location.line == 4
    with pytest.raises(InputError) as e:
        check_number(doc, path, 1.5, bounds=(0, 1), what="efficiency")
    assert e.value.message == "efficiency too large: 1.5 is above the upper bound 1"
    assert e.value.allowed == "0 <= efficiency <= 1"
    assert check_number(doc, path, 0, bounds=(0, 1)) == 0.0  # inclusive
    assert check_number(doc, path, 1, bounds=(0, 1)) == 1.0
    with pytest.raises(InputError, match="expected a number"):
        check_number(doc, path, "2 m", bounds=(0, None), what="length")
    with pytest.raises(InputError, match="nan"):
        check_number(doc, path, float("nan"), bounds=(0, None))

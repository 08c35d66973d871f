"""Located YAML loading: values, locations, paths and error reporting."""

import pytest

from hitecc.errors import InputError
from hitecc.loader.yaml_doc import load_yaml, load_yaml_text, render_path

TEXT = """\
elements:
  pump:
    type: centrifugal-pump
    ports:
      in: tank
      out: pipe1
inputs:
  cmd:
    table:
      time: [0, 1, 2.5]
      value:
        - 0.0
        - 1e5
"""


@pytest.fixture
def doc(tmp_path):
    f = tmp_path / "net.yaml"
    f.write_text(TEXT)
    return load_yaml(f)


def test_data_is_plain_python(doc):
    assert doc.data["elements"]["pump"]["ports"] == {"in": "tank", "out": "pipe1"}
    assert doc.data["inputs"]["cmd"]["table"]["time"] == [0, 1, 2.5]
    assert type(doc.data["inputs"]["cmd"]["table"]["time"][0]) is int
    assert doc.text == TEXT
    assert doc.file.endswith("net.yaml")


def test_value_locations_at_several_depths(doc):
    assert doc.locs[("elements",)] == (2, 3)
    assert doc.locs[("elements", "pump", "type")] == (3, 11)
    assert doc.locs[("elements", "pump", "ports", "in")] == (5, 11)
    assert doc.locs[("inputs", "cmd", "table", "time", 2)] == (10, 20)
    assert doc.locs[("inputs", "cmd", "table", "value", 1)] == (13, 11)


def test_key_locations(doc):
    assert doc.key_locs[("elements",)] == (1, 1)
    assert doc.key_locs[("elements", "pump", "ports", "out")] == (6, 7)
    assert doc.key_locs[("inputs", "cmd", "table", "time")] == (10, 7)
    loc = doc.loc(("elements", "pump", "ports"), key=True)
    assert (loc.line, loc.col) == (4, 5)


def test_loc_renders_dotted_path_and_walks_up(doc):
    loc = doc.loc(("inputs", "cmd", "table", "time", 2))
    assert loc.yaml_path == "inputs.cmd.table.time[2]"
    assert (loc.line, loc.col) == (10, 20)
    missing = doc.loc(("elements", "pump", "ports", "drain"))
    assert missing.yaml_path == "elements.pump.ports.drain"
    assert (missing.line, missing.col) == (5, 7)  # the `ports` mapping itself
    assert render_path(("a", 0, "b", 3)) == "a[0].b[3]"


def test_error_has_source_line_and_caret(doc):
    err = doc.error("bad port", ("elements", "pump", "ports", "in"))
    assert err.source_line == "      in: tank"
    text = err.format()
    assert "net.yaml:5:11: error at elements.pump.ports.in: bad port" in text
    assert text.splitlines()[-1] == "       |" + " " * 11 + "^"


def test_scalar_resolution():
    d = load_yaml_text("a: 3\nb: 3.5\nc: 3 bar\nd: true\ne: 1e5\nf: -2E-3\ng: '1e5'\nh: null\ni: .5\n")
    assert d.data == {"a": 3, "b": 3.5, "c": "3 bar", "d": True, "e": 1e5, "f": -2e-3, "g": "1e5",
                      "h": None, "i": 0.5}
    assert type(d.data["e"]) is float and type(d.data["a"]) is int


def test_keys_stay_strings():
    d = load_yaml_text("nodes:\n  on: 1\n  1: 2\n")
    assert list(d.data["nodes"]) == ["on", "1"]


def test_duplicate_key_is_error():
    with pytest.raises(InputError) as e:
        load_yaml_text("a:\n  x: 1\n  y: 2\n  x: 3\n", "f.yaml")
    assert e.value.message == "duplicate key 'x' (first defined at line 2)"
    assert (e.value.location.line, e.value.location.col) == (4, 3)
    assert e.value.source_line == "  x: 3"


def test_malformed_yaml_line():
    broken = "a:\n  b: 1\n  c: [1, 2\n  d: 4\ne: }\n"
    with pytest.raises(InputError) as e:
        load_yaml_text(broken, "bad.yaml")
    assert e.value.message.startswith("invalid YAML")
    assert e.value.location.file == "bad.yaml"
    assert e.value.location.line == 4


def test_malformed_indentation_line():
    with pytest.raises(InputError) as e:
        load_yaml_text("a:\n  b: 1\n c: 2\n")
    assert e.value.location.line == 3
    assert e.value.location.col == 2


def test_missing_file(tmp_path):
    with pytest.raises(InputError) as e:
        load_yaml(tmp_path / "nope.yaml")
    assert e.value.message.startswith("cannot read file")
    assert e.value.location.file.endswith("nope.yaml")


@pytest.mark.parametrize("text", ["", "- 1\n- 2\n", "just text\n"])
def test_top_level_must_be_mapping(text):
    with pytest.raises(InputError, match="top level"):
        load_yaml_text(text)


def test_anchors_and_merge_keys():
    text = "base: &b\n  x: 1\n  y: 2\nthing:\n  <<: *b\n  y: 5\nlist: [*b]\n"
    d = load_yaml_text(text)
    assert d.data["thing"] == {"y": 5, "x": 1}
    assert d.data["list"] == [{"x": 1, "y": 2}]
    assert d.locs[("thing", "y")] == (6, 6)  # explicit key keeps its own location
    assert d.locs[("thing", "x")] == (2, 6)  # merged key points at the anchor's source


def test_recursive_alias_is_error():
    with pytest.raises(InputError, match="recursive"):
        load_yaml_text("a: &x [1, *x]\n")


def test_non_scalar_key_is_error():
    with pytest.raises(InputError, match="mapping key"):
        load_yaml_text("? [1, 2]\n: 3\n")

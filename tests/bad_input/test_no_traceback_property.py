"""Property: no mutation of a valid network makes `hitecc check` crash.

Each example takes one of the valid networks in networks/*.yaml, applies one
to three random mutations to its parsed data (delete a key, misspell an
element type, put a wrong-dimension or malformed quantity where a number was,
point a port at a random node, swap a unit, rename a key, drop in a value of
a random kind), writes it back with yaml.safe_dump and runs the CLI check.
The answer must be exit 0 (the mutant is still valid) or 2 (a located
message), never a traceback or an internal error.
"""

from __future__ import annotations

import copy
import re
import shutil
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hitecc.cli.main import main
from hitecc.loader.yaml_doc import load_yaml

NETWORK_DIR = Path(__file__).resolve().parents[2] / "networks"
NETWORKS = sorted(NETWORK_DIR.glob("*.yaml"))
DATA = {p.stem: load_yaml(p).data for p in NETWORKS}

QUANTITY_RE = re.compile(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*\S")
NAME_CHARS = "abcdefghijklmnopqrstuvwxyz_-0123456789"
WRONG_VALUES = ["3 kg", "3 K", "3 bar", "-3 m", "0", "3 barr", "abc", "", "3 m/", "1e999 m", "-300 degC",
                float("nan"), float("inf"), -1, 0, True, None, [], {}, [1, 2], {"from": "nodes.nope.p"}]
UNITS = ["kg", "bar", "K", "degC", "m", "s", "rpm", "W", "kJ/K", "m^3/s", "%", "barr", "xyz", "m/", "1/s"]

names = st.text(alphabet=NAME_CHARS, min_size=1, max_size=10)
random_values = st.one_of(
    names, st.integers(-10**6, 10**6), st.floats(allow_nan=True, allow_infinity=True), st.booleans(),
    st.none(), st.lists(st.integers(-5, 5), max_size=3), st.dictionaries(names, st.integers(-5, 5), max_size=2),
)


def entries(node, path=()):
    """Every (path, value) below `node` (dict keys and list indices)."""
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for key, value in items:
        yield path + (key,), value
        yield from entries(value, path + (key,))


def parent_of(data, path):
    node = data
    for part in path[:-1]:
        node = node[part]
    return node


def set_at(data, path, value):
    parent_of(data, path)[path[-1]] = value


def is_quantity(value) -> bool:
    return (isinstance(value, (int, float)) and not isinstance(value, bool)) or (
        isinstance(value, str) and QUANTITY_RE.match(value) is not None)


def mutate(draw, data) -> str:
    """Apply one random mutation in place; return a short description."""
    all_entries = list(entries(data))
    kind = draw(st.sampled_from(["delete", "type", "quantity", "node_ref", "unit", "rename", "value"]))
    candidates = {
        "delete": all_entries,
        "type": [(p, v) for p, v in all_entries if p[-1] == "type"],
        "quantity": [(p, v) for p, v in all_entries if is_quantity(v)],
        "node_ref": [(p, v) for p, v in all_entries if len(p) >= 2 and p[-2] in ("ports", "connect")],
        "unit": [(p, v) for p, v in all_entries if isinstance(v, str) and QUANTITY_RE.match(v)],
        "rename": [(p, v) for p, v in all_entries if isinstance(p[-1], str)],
        "value": all_entries,
    }[kind]
    if not candidates:
        kind, candidates = "delete", all_entries
    path, value = draw(st.sampled_from(candidates))
    if kind == "delete":
        parent = parent_of(data, path)
        del parent[path[-1]]
    elif kind == "type":
        if isinstance(value, str) and value and draw(st.booleans()):  # a near miss: one character changed
            i = draw(st.integers(0, len(value) - 1))
            set_at(data, path, value[:i] + draw(st.sampled_from(NAME_CHARS)) + value[i + 1:])
        else:
            set_at(data, path, draw(names))
    elif kind == "quantity":
        set_at(data, path, copy.deepcopy(draw(st.sampled_from(WRONG_VALUES))))  # no shared lists
    elif kind == "node_ref":
        nodes = list(data.get("nodes", {}) or {}) if isinstance(data.get("nodes"), dict) else []
        set_at(data, path, draw(st.sampled_from(nodes)) if nodes and draw(st.booleans()) else draw(names))
    elif kind == "unit":
        number = QUANTITY_RE.match(value).group(0)[:-1].strip()
        set_at(data, path, f"{number} {draw(st.sampled_from(UNITS))}")
    elif kind == "rename":
        parent = parent_of(data, path)
        new = draw(names)
        parent[new] = parent.pop(path[-1])
    else:
        set_at(data, path, draw(random_values))
    return f"{kind} at {'.'.join(map(str, path))}"


@pytest.fixture
def workdir(tmp_path):
    if (NETWORK_DIR / "parts").is_dir():  # included sub-networks resolve relative to the file
        shutil.copytree(NETWORK_DIR / "parts", tmp_path / "parts")
    return tmp_path


@settings(max_examples=60, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_mutated_networks_never_crash(data, workdir, capsys):
    stem = data.draw(st.sampled_from(sorted(DATA)), label="network")
    net = copy.deepcopy(DATA[stem])
    done = [mutate(data.draw, net) for _ in range(data.draw(st.integers(1, 3), label="mutations"))]
    data.draw(st.just(done), label="applied")
    path = workdir / f"{stem}.yaml"
    path.write_text(yaml.safe_dump(net, sort_keys=False, allow_unicode=True), encoding="utf-8")
    capsys.readouterr()
    code = main(["check", str(path)])
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err, err
    assert code in (0, 2), f"exit code {code} after {done}:\n{err}"
    if code == 2:
        assert err.startswith(str(path)) or "error" in err, err

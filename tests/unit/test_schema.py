"""The JSON Schema of the network format (hitecc.schema, `hitecc schema`)."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import jsonschema
import pytest
import yaml

from hitecc.cli.main import main
from hitecc.errors import InputError
from hitecc.loader.network import load_network
from hitecc.loader.yaml_doc import load_yaml
from hitecc.model import registry
from hitecc.schema import network_schema

NETWORKS = Path(__file__).parents[2] / "networks"
FILES = sorted(NETWORKS.glob("*.yaml")) + sorted((NETWORKS / "parts").glob("*.yaml"))
SCHEMA = network_schema()
SCHEMA7 = network_schema("7")
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)
VALIDATOR7 = jsonschema.Draft7Validator(SCHEMA7)
# keywords that mean the same in draft 7 and 2020-12 (the YAML language server implements draft 7)
PORTABLE = {"$schema", "$ref", "$defs", "title", "description", "default", "type", "properties",
            "additionalProperties", "required", "propertyNames", "enum", "const", "pattern", "items", "minItems",
            "minimum", "maximum", "exclusiveMinimum", "anyOf", "oneOf", "allOf", "not", "if", "then", "else"}


def errors(data) -> list:
    return list(VALIDATOR.iter_errors(data))


def keywords(schema, found: set) -> set:
    """Every keyword used anywhere in a schema (property names and $defs names are not keywords)."""
    if isinstance(schema, dict):
        for key, value in schema.items():
            found.add(key)
            if key in ("properties", "$defs"):
                for sub in value.values():
                    keywords(sub, found)
            elif key not in ("enum", "const", "default", "required"):
                keywords(value, found)
    elif isinstance(schema, list):
        for item in schema:
            keywords(item, found)
    return found


def test_schema_is_valid_and_portable():
    assert SCHEMA["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert SCHEMA7["$schema"].startswith("http://json-schema.org/draft-07")
    jsonschema.Draft7Validator.check_schema(SCHEMA7)
    # the 2020-12 schema is the draft 7 one with another $schema, built from keywords both drafts share;
    # checking it against the 2020-12 meta-schema as well takes a second, so it is left to the portable subset
    assert {**SCHEMA7, "$schema": SCHEMA["$schema"]} == SCHEMA
    assert keywords(SCHEMA, set()) <= PORTABLE, keywords(SCHEMA, set()) - PORTABLE
    json.dumps(SCHEMA, allow_nan=False)  # strict JSON: no inf/nan defaults


def test_networks_dir_is_not_empty():
    assert len(FILES) >= 9 and any(f.parent.name == "parts" for f in FILES)


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(NETWORKS)))
def test_every_network_validates(path):
    # as the engine reads it (1e5 a float) and as a plain YAML 1.1 reader does (1e5 a string, on a boolean)
    assert errors(load_yaml(path).data) == []
    assert errors(yaml.safe_load(path.read_text())) == []
    assert list(VALIDATOR7.iter_errors(load_yaml(path).data)) == []


EVERY_CONSTRUCT = """\
format-version: 1
name: every_construct
description: uses each construct the schema must accept
parameters: {len: 3 m}
nodes:
  tank: {domain: liquid, model: liquid-volume, volume: 1 m3, init: {p: 2 bar, T: 300 K}, trim: {p: freeze, h: freeze}}
  a: {domain: liquid, fluid: water}
  src: {domain: liquid, boundary: {p: inputs.p_src, T: 300 K}, control: {type: gain, u: 2 bar, gain: 1}}
  m: {domain: thermal, storage: {capacity: 1 kJ/K}, init: {T: 300 K}, trim: steady}
  amb: {domain: thermal, boundary: {T: {step: {from: 300 K, to: 310 K, at: 1 s}}}}
elements:
  p1: {type: pipe, ports: {a: src, b: a}, length: $len, diameter: 5 cm, description: feed}
  v1: {type: control-valve, ports: {in: a, out: tank}, kv_max: 10, position: modes.valve, init: {m_dot: 1 kg/s}}
  c1: {type: conductor, ports: {a: m, b: amb}, conductance: 10 W/K}
  h1: {type: heat-source, ports: {a: m}, heat: {ramp: {from: 0 W, to: 10 W, duration: 1 s}},
       control: {type: pi, measure: {from: nodes.m.T}, setpoint: 305 K, kp: 10, ki: 1, out_min: 0,
                 sampled: {rate: 10 Hz}, init: {I: 0}, trim: {I: steady}}}
  s1: {type: slider, mass: 1 kg, force: 0 N}
controls:
  lag1: {type: lag, u: {from: elements.p1.m_dot}, tau: 0.5 s, description: a lag}
  t1: {type: table-1d, u: {from: controls.lag1.y}, x: [0, 1], values: [0, 1], interpolation: linear}
inputs:
  p_src: 3 bar
  c: {constant: 2, unit: bar}
  tab: {table: {time: [0, 1 s], value: [1, 2]}, unit: bar, interpolation: previous}
modes:
  valve: {values: [closed, open], initial: open, switch: [{when: "time > 0.5 s", to: closed, from: open}]}
  other: {initial: on, switch: [{when: "nodes.a.p < 1.5 bar", to: off}]}
monitors:
  hot: {variable: nodes.m.T, max: 400 K, min: 250 K, description: watch}
solver: {t_end: 1 s, rtol: 1e-4, max_order: 3, transient: false, dt_max: 0.1 s}
log: {variables: [nodes.m.T, controls.lag1.y]}
"""


def test_every_construct_the_loader_accepts_validates(tmp_path):
    # explicit model, node control annotation, schedules inline and by name, modes as inputs, $parameters,
    # sampled blocks, per-state trim, init, a bare constant input, log: no false alarms
    path = tmp_path / "every.yaml"
    path.write_text(EVERY_CONSTRUCT)
    network = load_network(path)
    assert len(network.components()) == 14 and network.controls
    assert errors(load_yaml(path).data) == []
    assert errors(yaml.safe_load(EVERY_CONSTRUCT)) == []


def test_misspelt_parameter_fails_like_the_loader(tmp_path):
    text = (NETWORKS / "liquid_loop.yaml").read_text()
    head = "pipe1: {type: pipe, ports: {a: n1, b: n2}, "
    bad = text.replace(head + "length:", head + "lenght:")
    assert bad != text
    found = errors(yaml.safe_load(bad))
    assert len(found) == 1
    assert list(found[0].absolute_path) == ["elements", "pipe1"] and "'lenght'" in found[0].message
    (tmp_path / "bad.yaml").write_text(bad)
    with pytest.raises(InputError, match="lenght"):
        load_network(tmp_path / "bad.yaml")


def test_unknown_element_type_fails():
    data = load_yaml(NETWORKS / "liquid_loop.yaml").data
    data["elements"]["pipe1"]["type"] = "pipez"
    (err,) = errors(data)
    assert list(err.absolute_path) == ["elements", "pipe1", "type"] and "'pipez'" in err.message


def _mutated(name, change):
    data = copy.deepcopy(load_yaml(NETWORKS / name).data)
    change(data)
    return errors(data)


@pytest.mark.parametrize("change, where", [
    (lambda d: d["nodes"]["tank"]["storage"].update(volme=1), ["nodes", "tank", "storage"]),
    (lambda d: d["nodes"]["n1"].update(domain="liqid"), ["nodes", "n1", "domain"]),
    (lambda d: d["nodes"]["n1"].update(boundary={"p": "1 bar"}), ["nodes", "n1", "boundary"]),  # T missing
    (lambda d: d["nodes"]["n1"].update(control={"type": "gain", "u": 1}), ["nodes", "n1", "control"]),  # no actuates
    (lambda d: d["elements"]["pipe1"].update(length=-1), ["elements", "pipe1", "length"]),  # strictly positive
    (lambda d: d["elements"]["pipe1"].update(length="three m"), ["elements", "pipe1", "length"]),
    (lambda d: d["elements"]["pipe1"]["ports"].pop("b"), ["elements", "pipe1", "ports"]),
    (lambda d: d["elements"]["valve"].update(characteristic="quick"), ["elements", "valve", "characteristic"]),
    (lambda d: d["elements"]["pump"].update(control={"type": "pi", "measure": 1, "setpont": 1, "kp": 1}),
     ["elements", "pump", "control"]),
    (lambda d: d["inputs"].update(x={"constant": 1, "step": {"from": 0, "to": 1, "at": 1}}), ["inputs", "x"]),
    (lambda d: d["monitors"]["pump_outlet"].pop("max"), ["monitors", "pump_outlet"]),
    (lambda d: d["solver"].update(rtoll=1), ["solver"]),
    (lambda d: d.update(solvr={}), []),
])
def test_mistakes_are_flagged_where_they_are(change, where):
    found = _mutated("liquid_loop.yaml", change)
    assert found and any(list(e.absolute_path) == where for e in found)


def test_subnetwork_rules():
    sub = load_yaml(NETWORKS / "parts" / "cooling_branch.yaml").data
    assert "external" in sub and "solver" not in sub and errors(sub) == []
    assert errors({**sub, "solver": {"t_end": 1}})  # an included file has no solver
    top = load_yaml(NETWORKS / "parallel_branches.yaml").data
    top["include"]["short"]["fil"] = "x.yaml"
    assert errors(top)


def test_schema_lists_every_registered_type():
    defs = SCHEMA["$defs"]
    assert defs["element"]["properties"]["type"]["enum"] == registry.names("element") + registry.names("composite")
    assert defs["control"]["properties"]["type"]["enum"] == registry.names("control")
    for name, cls in registry.all_types("composite").items():
        entry = defs[f"composite.{name}"]
        assert set(entry["properties"]) >= set(cls.params) | set(cls.inputs)
        assert set(entry["properties"]["ports"]["properties"]) == set(cls.ports)
    for kind in ("element", "control"):
        for name, cls in registry.all_types(kind).items():
            entry = defs[f"{kind}.{name}"]
            assert set(entry["properties"]) >= set(cls.params) | set(cls.inputs)
            if kind == "element":
                assert set(entry["properties"]["ports"]["properties"]) == set(cls.ports)
    for name, cls in registry.all_types("node").items():
        entry = defs[f"node-model.{name}"]
        assert set(entry["properties"]["storage"]["properties"]) == set(cls.params)
        required = {k for k, i in cls.boundary_keys.items() if cls.inputs[i].default is None}
        assert set(entry["properties"]["boundary"]["required"]) == required


def test_parameter_descriptions_carry_unit_bounds_and_default():
    length = SCHEMA["$defs"]["element.pipe"]["properties"]["length"]
    assert "[m]" in length["description"] and "> 0" in length["description"] and "required" in length["description"]
    eff = SCHEMA["$defs"]["element.centrifugal-pump"]["properties"]["efficiency"]
    assert eff["default"] == 0.7 and "(0, 1]" in eff["description"]


def test_cli_writes_the_schema(tmp_path, capsys):
    out = tmp_path / "network.schema.json"
    assert main(["schema", "--output", str(out)]) == 0
    assert json.loads(out.read_text()) == SCHEMA
    capsys.readouterr()
    assert main(["schema"]) == 0
    assert json.loads(capsys.readouterr().out) == SCHEMA
    assert main(["schema", "--output", str(tmp_path / "missing" / "x.json")]) == 2

"""Every registered component type is documented, declares consistent units and scales,
and is exercised somewhere (a network in networks/ or the Jacobian-check table)."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import numpy as np
import pytest

from hitecc.loader.network import load_network
from hitecc.model import registry
from hitecc.model.domains import DOMAINS
from hitecc.units import to_si

REPO = Path(__file__).resolve().parents[3]
KINDS = ("node", "element", "control")
COMPOSITES = sorted(registry.all_types("composite").items())
ALL = [(kind, name, cls) for kind in KINDS for name, cls in sorted(registry.all_types(kind).items())]
IDS = [f"{kind}:{name}" for kind, name, _ in ALL]


def own_doc(cls) -> str:
    return cls.__dict__.get("__doc__") or ""


@pytest.mark.parametrize("kind, name, cls", ALL, ids=IDS)
def test_docstring_names_ports_and_gives_the_equations(kind, name, cls):
    doc = own_doc(cls)
    assert doc.strip(), f"{name}: no docstring of its own"
    if cls.ports:
        assert re.search(r"\bports?\b", doc, re.IGNORECASE), f"{name}: docstring does not describe its ports"
        for port in cls.ports:
            assert re.search(rf"\b{re.escape(port)}\b", doc), f"{name}: docstring does not mention port {port!r}"
    assert "quation" in doc or "=" in doc, f"{name}: docstring gives neither its equations nor a formula"


def _declared_units(cls):
    for table in ("params", "inputs", "unknowns", "equations", "outputs"):
        for key, decl in getattr(cls, table).items():
            if table == "params" and decl.choices is not None:
                continue
            yield f"{table}.{key}", decl.unit


@pytest.mark.parametrize("kind, name, cls", ALL, ids=IDS)
def test_units_are_declared_and_readable(kind, name, cls):
    for what, unit in _declared_units(cls):
        assert isinstance(unit, str) and unit.strip(), f"{name}.{what}: no unit"
        if unit != "1":
            assert to_si(f"2 {unit}", unit) == pytest.approx(2.0), f"{name}.{what}: unit {unit!r} unreadable"


@pytest.mark.parametrize("kind, name, cls", ALL, ids=IDS)
def test_scales_and_initial_values_refer_to_real_parameters(kind, name, cls):
    defaults = {p: np.array([1.0 if d.default is None or d.choices else d.default], dtype=object if d.choices
                            else float) for p, d in cls.params.items() if not getattr(d, "vector", False)}
    for table in ("unknowns", "equations", "outputs"):
        for key, decl in getattr(cls, table).items():
            if callable(decl.scale):  # a function of the group's parameters
                values = np.asarray(decl.scale(defaults), dtype=float)
                assert np.all(np.isfinite(values)) and np.all(values > 0), f"{name}.{table}.{key}: bad scale"
            elif isinstance(decl.scale, str):
                assert decl.scale in cls.params, f"{name}.{table}.{key}: scale {decl.scale!r} is no parameter"
            else:
                assert decl.scale > 0, f"{name}.{table}.{key}: scale must be > 0"
    for key, decl in cls.unknowns.items():
        if isinstance(decl.init, str):
            assert decl.init in cls.params, f"{name}.unknowns.{key}: init {decl.init!r} is no parameter"
        assert decl.trim in ("steady", "freeze")
    assert len(cls.unknowns) == len(cls.equations) or kind == "element" and not cls.unknowns, (
        f"{name}: {len(cls.unknowns)} unknowns but {len(cls.equations)} equations")
    if cls.actuated is not None:
        assert cls.actuated in cls.inputs
    assert cls.modes


@pytest.mark.parametrize("kind, name, cls", [a for a in ALL if a[0] == "node"], ids=[i for i in IDS if
                                                                                    i.startswith("node:")])
def test_node_models_match_their_domain(kind, name, cls):
    domain = DOMAINS[cls.domain]
    assert name.startswith(cls.domain + "-")
    assert list(cls.unknowns) == domain.across_names()
    for var in domain.across:
        assert cls.unknowns[var.name].unit == var.unit
    for key, iname in cls.boundary_keys.items():
        # a boundary key names an across variable it fixes, or (a flight condition) an input its docstring explains
        assert key in domain.across_names() or key == "T" or re.search(rf"\b{key}\b", own_doc(cls)), key
        assert iname in cls.inputs
    assert not cls.ports


@pytest.mark.parametrize("kind, name, cls", [a for a in ALL if a[0] != "node"], ids=[i for i in IDS if
                                                                                    not i.startswith("node:")])
def test_ports_are_in_known_domains(kind, name, cls):
    for port in cls.ports.values():
        assert port.domain in DOMAINS
    if kind == "control":
        assert not cls.ports


def _jacobian_cases():
    path = REPO / "tests" / "unit" / "assembly" / "test_jacobian_check.py"
    spec = importlib.util.spec_from_file_location("hitecc_test_jacobian_cases", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _types_in(network) -> set[tuple[str, str]]:
    return {(c.kind, c.type_name) for c in network.components()} | {("composite", t)
                                                                   for t in network.composites.values()}


def test_every_type_is_used_by_a_network_or_the_jacobian_table(tmp_path, monkeypatch):
    used: set[tuple[str, str]] = set()
    for path in sorted((REPO / "networks").glob("*.yaml")):
        used |= _types_in(load_network(path))
    cases = _jacobian_cases()
    monkeypatch.setitem(registry._TYPES["element"], cases.ShaftCoupling.type_name, cases.ShaftCoupling)
    for k, text in enumerate(sorted(set(cases.CASES.values()))):
        path = tmp_path / f"case{k}.yaml"
        path.write_text(text)
        used |= _types_in(load_network(path))
    for path in sorted((REPO / "tests" / "unit" / "assembly" / "jacobian_cases").glob("*.yaml")):
        used |= _types_in(load_network(path))
    unused = [(kind, name) for kind, name, _ in ALL if (kind, name) not in used]
    unused += [("composite", name) for name, _ in COMPOSITES if ("composite", name) not in used]
    assert not unused, f"types used by no network and no Jacobian check: {unused}"


@pytest.mark.parametrize("name, cls", COMPOSITES, ids=[n for n, _ in COMPOSITES])
def test_composites_are_documented(name, cls):
    doc = own_doc(cls)
    assert re.search(r"\bports?\b", doc, re.IGNORECASE)
    for port in cls.ports:
        assert re.search(rf"\b{re.escape(port)}\b", doc), f"{name}: docstring does not mention port {port!r}"
    for param in cls.params:
        assert param in doc, f"{name}: docstring does not mention parameter {param!r}"


def test_lookup():
    assert registry.lookup("element", "pipe") is registry.all_types("element")["pipe"]
    assert registry.lookup("element", "no-such-type") is None
    assert registry.lookup("node", "pipe") is None  # kinds are separate namespaces
    assert registry.lookup("control", "liquid-junction") is None


@pytest.mark.parametrize("kind", KINDS)
def test_names_include_every_registered_type(kind):
    names = registry.names(kind)
    assert set(registry.all_types(kind)) <= set(names)
    for name in names:
        assert registry.lookup(kind, name) is not None
    for name, cls in registry.all_types(kind).items():
        assert cls.type_name == name and cls.kind == kind

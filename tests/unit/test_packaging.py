"""Packaging: pyproject's package list matches the folders; library/ and cli/ install under
the hitecc namespace only (no top-level `library` or `cli`)."""

from __future__ import annotations

import importlib
import json
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
ROOTS = {"hitecc": "hitecc", "library": "hitecc.library", "cli": "hitecc.cli"}


def pyproject() -> dict:
    return tomllib.loads((REPO / "pyproject.toml").read_text())


def packages_on_disk() -> set[str]:
    found = set()
    for folder, prefix in ROOTS.items():
        root = REPO / folder
        for init in root.rglob("__init__.py"):
            if "__pycache__" in init.parts:
                continue
            rel = init.parent.relative_to(root).parts
            found.add(".".join((prefix, *rel)))
    return found


def test_package_list_covers_every_package_folder():
    listed = set(pyproject()["tool"]["setuptools"]["packages"])
    on_disk = packages_on_disk()
    assert on_disk - listed == set(), f"package folders missing from pyproject.toml: {sorted(on_disk - listed)}"
    assert listed - on_disk == set(), f"pyproject.toml lists packages with no folder: {sorted(listed - on_disk)}"


def test_package_dir_maps_library_and_cli_into_the_namespace():
    package_dir = pyproject()["tool"]["setuptools"]["package-dir"]
    assert package_dir == {"hitecc": "hitecc", "hitecc.library": "library", "hitecc.cli": "cli"}
    listed = pyproject()["tool"]["setuptools"]["packages"]
    assert not any(p == "library" or p.startswith("library.") or p == "cli" or p.startswith("cli.")
                   for p in listed)


def test_console_script_points_at_an_importable_function():
    target = pyproject()["project"]["scripts"]["hitecc"]
    module, func = target.split(":")
    assert callable(getattr(importlib.import_module(module), func))


@pytest.mark.parametrize("name", ["hitecc.library", "hitecc.cli.main", "hitecc.library.liquid.elements",
                                  "hitecc.library.controls.blocks"])
def test_namespaced_imports_work(name):
    module = importlib.import_module(name)
    assert Path(module.__file__).resolve().is_relative_to(REPO)


def test_every_library_module_of_the_registry_imports():
    from hitecc.model import registry

    for name in registry.LIBRARY_MODULES:
        assert name.startswith("hitecc.library.")
        importlib.import_module(name)
    on_disk = {f"hitecc.library.{p.parent.name}.{p.stem}" for p in (REPO / "library").glob("*/*.py")
               if p.stem != "__init__"}
    registered_modules = {cls.__module__ for kind in ("node", "element", "control")
                          for cls in registry.all_types(kind).values()}
    assert registered_modules <= on_disk


def test_no_top_level_library_or_cli_outside_the_repo(tmp_path):
    code = ("import importlib.util, json; "
            "print(json.dumps({n: importlib.util.find_spec(n) is not None for n in "
            "('library', 'cli', 'hitecc', 'hitecc.library', 'hitecc.cli')}))")
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, check=True,
                         env={"PATH": "/usr/bin:/bin", "PYTHONNOUSERSITE": "1"})
    found = json.loads(out.stdout)
    assert found == {"library": False, "cli": False, "hitecc": True, "hitecc.library": True, "hitecc.cli": True}

"""docs/architecture.md is true to the code: its packages, paths, entry points, import rules."""

from __future__ import annotations

import ast
import importlib
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOC = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")
PACKAGES = sorted(p.name for p in (ROOT / "sas").iterdir() if (p / "__init__.py").is_file())
CORE = (
    "language",
    "ltm",
    "wm",
    "attention",
    "contention",
    "schedule",
    "executive",
    "world",
    "trace",
)


def table_rows() -> dict[str, str]:
    rows = re.findall(r"^\| `sas\.(\w+)` \| .*? \| (.*?) \|$", DOC, re.M)
    return dict(rows)


def imports_of(package: str) -> set[str]:
    """The sas packages imported by any module of ``package`` (itself excluded)."""
    found = set()
    for path in (ROOT / "sas" / package).rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = []
            if isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            elif isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            for name in names:
                parts = name.split(".")
                if parts[0] == "sas" and len(parts) > 1 and parts[1] != package:
                    found.add(parts[1])
    return found


def test_every_package_is_listed_and_exists() -> None:
    assert sorted(table_rows()) == PACKAGES


def test_named_paths_exist() -> None:
    paths = set(re.findall(r"`((?:sas|grammar|ltm|robots|tests|docs)/[\w/.]+)`", DOC))
    assert paths, "the document names files"
    for path in paths:
        assert (ROOT / path).exists(), path


def first_part(package: str, name: str) -> object:
    """``name`` in ``sas.<package>``: the package's attribute, its submodule, or an attribute of
    one of its modules."""
    module = importlib.import_module(f"sas.{package}")
    if hasattr(module, name):
        return getattr(module, name)
    if (ROOT / "sas" / package / f"{name}.py").is_file():
        return importlib.import_module(f"sas.{package}.{name}")
    for path in sorted((ROOT / "sas" / package).glob("*.py")):
        submodule = importlib.import_module(f"sas.{package}.{path.stem}")
        if hasattr(submodule, name):
            return getattr(submodule, name)
    raise AssertionError(f"sas.{package} has no {name}")


@pytest.mark.parametrize("package", sorted(table_rows()))
def test_entry_points_exist(package: str) -> None:
    entries = re.findall(r"`([\w.]+)`", table_rows()[package])
    assert entries
    for entry in entries:
        first, *rest = entry.split(".")
        target = first_part(package, first)
        for part in rest:
            assert hasattr(target, part), f"sas.{package}: no {entry}"
            target = getattr(target, part)


@pytest.mark.parametrize("package", CORE)
def test_the_core_knows_worlds_only_by_protocol(package: str) -> None:
    forbidden = {"robot", "sim", "execution", "teaching", "viz", "cli", "experiment"}
    assert not imports_of(package) & forbidden


def test_viz_needs_no_mujoco() -> None:
    assert not imports_of("viz") & {"robot", "sim"}


def test_the_browser_view_needs_no_mujoco() -> None:
    assert not imports_of("web") & {"robot", "sim", "cli"}


def test_only_the_cli_and_experiments_import_the_cli() -> None:
    importers = {p for p in PACKAGES if p != "cli" and "cli" in imports_of(p)}
    assert importers <= {"experiment"}


def test_the_command_loads_no_mujoco() -> None:
    code = (
        "import sys, sas.cli.main as m; m.build_parser(); "
        "print(sorted({'mujoco', 'aiohttp', 'sas.web.server'} & set(sys.modules)))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[]"

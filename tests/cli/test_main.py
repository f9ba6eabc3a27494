"""Start-up of the ``sas`` command: building the parser imports no heavy package."""

from __future__ import annotations

import json
import subprocess
import sys

HEAVY_PACKAGES = ("mujoco", "pinocchio", "matplotlib", "networkx", "numpy", "rich", "ray")


def _modules_after(code: str) -> set[str]:
    """Top-level package names in ``sys.modules`` after running ``code`` in a fresh python."""
    probe = f"{code}\nimport json, sys\nprint(json.dumps(sorted(sys.modules)))"
    out = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True
    ).stdout
    return {name.split(".")[0] for name in json.loads(out.splitlines()[-1])}


def test_building_the_parser_imports_no_heavy_package() -> None:
    loaded = _modules_after("from sas.cli.main import build_parser\nbuild_parser()")
    assert loaded.isdisjoint(HEAVY_PACKAGES), loaded & set(HEAVY_PACKAGES)


def test_check_imports_no_heavy_package() -> None:
    code = (
        "import contextlib, io\nfrom sas.cli.main import main\nfrom sas.resources import "
        "shipped_ltm\nwith contextlib.redirect_stdout(io.StringIO()):\n"
        "    assert main(['check', str(shipped_ltm('pizza.schema'))]) == 0"
    )
    loaded = _modules_after(code)
    assert loaded.isdisjoint(HEAVY_PACKAGES), loaded & set(HEAVY_PACKAGES)

"""The example runs as documented and leaves a learned LTM that loads clean."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from sas.ltm.checks import check
from sas.ltm.loader import load_files

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "teach_synthetic.py"


def test_teach_synthetic_example(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    spec = importlib.util.spec_from_file_location("teach_synthetic", EXAMPLE)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.main(["--out", str(tmp_path), "--seed", "7"]) == 0
    out = capsys.readouterr().out
    assert out.count("7 segments (3 NOA), 2 grasping actions") == 8
    _, diagnostics = check(load_files([tmp_path / "learned.schema"]))
    assert diagnostics == []

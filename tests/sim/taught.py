"""A shipped task taught as a user teaches it (``sas teach --synthetic``), for the tests that
run what was taught on the robot."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from sas.cli.main import main
from sas.resources import shipped_ltm


def teach_shipped(folder: Path, name: str) -> Path:
    """The learned LTM of shipped ``name`` (e.g. ``tidy.schema``), taught by the synthetic
    teacher into ``folder`` as ``sas teach --synthetic --ltm ... --out`` does."""
    schema = folder / "learned.schema"
    assert (
        main(["teach", "--synthetic", "--ltm", str(shipped_ltm(name)), "--out", str(schema)]) == 0
    )
    return schema


def dual_table_trial(learned: Path, seed: int, out: Path) -> dict[str, Any]:
    """The one dual-arm trial of ``learned`` on scene ``seed`` that ``sas experiment table
    --trials 1 --conditions dual`` runs into ``out``, as its results.json records it."""
    arguments = ["experiment", "table", str(learned), "--trials", "1", "--seed", str(seed)]
    arguments += ["--conditions", "dual", "--workers", "1", "--out", str(out)]
    assert main(arguments) == 0
    results = json.loads((out / "results.json").read_text(encoding="utf-8"))
    assert results["failed"] == []
    (trial,) = results["trials"]
    return dict(trial)

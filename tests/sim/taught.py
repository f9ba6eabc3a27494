"""A shipped task taught as a user teaches it (``sas teach --synthetic``), for the tests that
run what was taught on the robot."""

from __future__ import annotations

from pathlib import Path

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

"""``sas demo`` end to end (slow: it teaches both arms and runs the whole pizza in MuJoCo)."""

from __future__ import annotations

from pathlib import Path

import pytest


@pytest.mark.slow
def test_the_demo_teaches_executes_and_writes_its_pictures(tmp_path: Path) -> None:
    import imageio.v3 as iio

    from sas.cli.main import main

    assert main(["demo", "--out", str(tmp_path), "--fast"]) == 0
    for name in ("learned.schema", "learned.primitives.npz", "demo.mp4", "wm.png", "gantt.png"):
        assert (tmp_path / name).stat().st_size > 0, name
    frames = iio.imread(tmp_path / "demo.mp4")
    assert frames.shape[0] > 150  # > 15 simulated seconds at 10 frames per second
    caption = frames[0, 10:60, 10:200].astype(float)
    assert caption.std() > 20  # the arms' subtasks are written on the frames

"""Captions on video frames: which subtask each arm runs, written on a real MuJoCo frame."""

from __future__ import annotations

import numpy as np
import pytest

from sas.errors import InputError
from sas.viz.overlay import ArmCaption, overlay_text
from sas.viz.trace_frames import TraceFrame


def test_caption_follows_the_run(pizza_frames: list[TraceFrame]) -> None:
    caption = ArmCaption(("left", "right"))
    for frame in pizza_frames:
        caption.add(frame.report)
        assert caption.running() == frame.running_on()
        lines = caption.lines()
        assert lines[0] == f"t = {frame.time_s:.2f} s"
        for arm, line in zip(("left", "right"), lines[1:], strict=True):
            assert line == f"{arm}: {frame.running_on().get(arm, 'idle')}"


def test_text_changes_only_the_box() -> None:
    frame = np.full((240, 320, 3), 200, dtype=np.uint8)
    out = overlay_text(frame, ["t = 1.00 s", "left: subtask(left,pour,tomato)"])
    assert out.shape == frame.shape and out.dtype == np.uint8
    changed = np.any(out != frame, axis=2)
    rows, cols = np.nonzero(changed)
    assert rows.max() < 120 and cols.min() >= 0 and cols.max() < 320
    assert (out[changed] > 230).all(axis=1).sum() > 50, "white text in the box"
    assert np.array_equal(frame[200:], out[200:]), "the bottom is untouched"
    bottom = overlay_text(frame, ["x"], corner="bottom-right")
    rows, cols = np.nonzero(np.any(bottom != frame, axis=2))
    assert rows.min() > 120 and cols.min() > 160


def test_bad_frames_and_corners() -> None:
    with pytest.raises(InputError, match="uint8"):
        overlay_text(np.zeros((10, 10)), ["x"])
    with pytest.raises(InputError, match="corner"):
        overlay_text(np.zeros((10, 10, 3), dtype=np.uint8), ["x"], corner="middle")


def test_a_kitchen_frame_with_captions_is_not_blank() -> None:
    from sas.sim.kitchen import KitchenSim

    kitchen = KitchenSim.build(seed=1)
    try:
        raw = kitchen.render(width=320, height=240)
    finally:
        kitchen.close()
    caption = ArmCaption(("left", "right"))
    framed = overlay_text(raw, caption.lines(0.0))
    assert framed.shape == (240, 320, 3)
    assert framed.std() > 10, "a real picture, not a flat colour"
    assert np.any(framed != raw)

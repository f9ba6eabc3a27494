"""The WM animated across a run: GIF frames of one size, an HTML page with every frame."""

from __future__ import annotations

import re
from pathlib import Path

import imageio.v3 as iio
import pytest

from sas.errors import InputError
from sas.trace import load_trace
from sas.viz.animation import animate_wm, chosen_cycles
from sas.viz.trace_frames import TraceFrame


def test_eventful_cycles_first_and_last(pizza_frames: list[TraceFrame]) -> None:
    cycles = chosen_cycles(pizza_frames, 1000)
    assert cycles[0] == 0 and cycles[-1] == pizza_frames[-1].cycle
    for frame in pizza_frames:
        if not frame.report.quiet:
            assert frame.cycle in cycles
    few = chosen_cycles(pizza_frames, 3)
    assert len(few) == 3 and few[0] == 0 and few[-1] == pizza_frames[-1].cycle
    with pytest.raises(InputError):
        chosen_cycles(pizza_frames, 1)


def test_gif(tmp_path: Path, pizza_trace: Path) -> None:
    out = tmp_path / "wm.gif"
    count = animate_wm(load_trace(pizza_trace), out, fps=4, max_frames=4, dpi=30)
    frames = iio.imread(out, index=None)
    assert count == 4 and frames.shape[0] == 4
    assert frames.shape[1] > 100 and frames.shape[2] > 100
    assert all(frame.std() > 5 for frame in frames), "no blank frame"


def test_html_is_self_contained(tmp_path: Path, pizza_trace: Path, pizza_frames: list) -> None:
    out = tmp_path / "wm.html"
    count = animate_wm(load_trace(pizza_trace), out, max_frames=5)
    page = out.read_text(encoding="utf-8")
    assert page.count('<section class="frame"') == count == 5
    assert page.count("<svg") == count
    assert not re.search(r'(src|href)="(http|file|/)', page), "nothing loaded from outside"
    assert "subtask(left,take," in page and "ArrowRight" in page

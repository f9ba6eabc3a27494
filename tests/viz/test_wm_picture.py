"""SVG and PNG pictures of a real WM: real images of the computed size with the node labels."""

from __future__ import annotations

import io
import re
import sys
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

from sas.errors import InputError, SasError
from sas.viz.figure_io import figure_bytes, picture_format, require_matplotlib, save_figure
from sas.viz.layout import tree_layout
from sas.viz.node_text import node_lines
from sas.viz.trace_frames import TraceFrame
from sas.viz.wm_picture import draw_wm, picture_geometry


def expected_size(frame: TraceFrame, dpi: float) -> tuple[int, int]:
    layout = tree_layout(frame.snapshot)
    labels = {p.info.id: node_lines(p.info, frame.marks.label_of(p.info.id)) for p in layout.nodes}
    return picture_geometry(layout, labels).size_px(dpi)


def test_png_has_the_computed_size_and_is_not_blank(tmp_path: Path, contended: TraceFrame) -> None:
    out = tmp_path / "wm.png"
    save_figure(draw_wm(contended.snapshot, contended.marks, "pizza", dpi=80), out)
    image = iio.imread(out)
    width, height = expected_size(contended, 80)
    assert image.shape[:2] == (height, width)
    rgb = image[:, :, :3].astype(int)
    assert (rgb.sum(axis=2) < 600).mean() > 0.02, "too few non-white pixels"
    # Every state colour drawn is present: e.g. the running green of the boxes.
    assert (np.abs(rgb - np.array([0xB9, 0xE8, 0xB0])).sum(axis=2) < 10).sum() > 1000


def test_picture_grows_with_the_tree(pizza_frames: list[TraceFrame]) -> None:
    sizes = [expected_size(frame, 100) for frame in pizza_frames]
    nodes = [len(frame.snapshot) for frame in pizza_frames]
    biggest, smallest = nodes.index(max(nodes)), nodes.index(min(nodes))
    assert sizes[biggest][1] > sizes[smallest][1]


def test_svg_keeps_labels_as_text(tmp_path: Path, contended: TraceFrame) -> None:
    out = tmp_path / "wm.svg"
    save_figure(draw_wm(contended.snapshot, contended.marks, "pizza"), out)
    svg = out.read_text(encoding="utf-8")
    assert svg.lstrip().startswith("<?xml") and "<svg" in svg
    for info in contended.snapshot:
        assert f"#{info.id} {info.task}" in svg
        assert info.state.value in svg
    assert "won last contention" in svg and "· waits" in svg
    size = re.search(r'<svg [^>]*width="([0-9.]+)pt" height="([0-9.]+)pt"', svg)
    assert size is not None
    width, height = expected_size(contended, 72)
    assert float(size.group(1)) == pytest.approx(width, abs=1)
    assert float(size.group(2)) == pytest.approx(height, abs=1)


def test_same_wm_same_bytes(contended: TraceFrame) -> None:
    first = figure_bytes(draw_wm(contended.snapshot, contended.marks), "png")
    second = figure_bytes(draw_wm(contended.snapshot, contended.marks), "png")
    assert first == second


def test_unknown_format_names_the_choices(tmp_path: Path) -> None:
    with pytest.raises(InputError, match=r"\.dot, \.svg"):
        picture_format(tmp_path / "wm.jpg", ("dot", "svg", "png"))


def test_missing_matplotlib_says_what_to_install(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    with pytest.raises(SasError, match="pip install matplotlib"):
        require_matplotlib()


def test_png_bytes_decode(contended: TraceFrame) -> None:
    data = figure_bytes(draw_wm(contended.snapshot), "png")
    assert iio.imread(io.BytesIO(data)).ndim == 3

"""The working memory animated across a run: a GIF, or a self-contained HTML page.

Frames are the cycles in which something happened (an allocation, a decision, a behaviour
started or ended, a retirement), plus the first and the last, thinned evenly to at most
``max_frames``: a 100 Hz MuJoCo run has thousands of quiet cycles. Each frame is the WM picture
of :mod:`sas.viz.wm_picture`. A GIF's frames share the size of the largest picture (smaller ones
are padded with white); the HTML page inlines each frame's SVG and steps through them with a
slider, buttons and the arrow keys, with no file or network access.
"""

from __future__ import annotations

import html
import io
import os
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from sas.errors import InputError
from sas.io.atomic import check_writable, write_atomic
from sas.trace.replay import Trace
from sas.viz.figure_io import figure_bytes, figure_rgb, picture_format
from sas.viz.layout import tree_layout
from sas.viz.node_text import node_lines
from sas.viz.trace_frames import TraceFrame, trace_frames
from sas.viz.wm_picture import draw_wm, picture_geometry

#: Formats :func:`animate_wm` writes, by file suffix.
ANIMATION_FORMATS = ("gif", "html")


def chosen_cycles(frames: Iterable[TraceFrame], max_frames: int) -> list[int]:
    """Cycles worth a frame: eventful ones plus the first and the last, at most ``max_frames``
    (evenly thinned, the first and the last kept)."""
    if max_frames < 2:
        raise InputError(f"an animation needs at least 2 frames, not {max_frames}")
    cycles: list[int] = []
    last = None
    for frame in frames:
        if not cycles or not frame.report.quiet:
            cycles.append(frame.cycle)
        last = frame.cycle
    if last is not None and cycles[-1] != last:
        cycles.append(last)
    if len(cycles) <= max_frames:
        return cycles
    picks = np.linspace(0, len(cycles) - 1, max_frames).round().astype(int)
    return [cycles[i] for i in sorted(set(picks.tolist()))]


def frame_title(trace: Trace, frame: TraceFrame) -> str:
    return f"{trace.path.name}  cycle {frame.cycle}  t={frame.time_s:.2f} s"


def _frames_at(trace: Trace, cycles: Sequence[int]) -> Iterable[TraceFrame]:
    wanted = set(cycles)
    for frame in trace_frames(trace):
        if frame.cycle in wanted:
            yield frame
        if frame.cycle >= cycles[-1]:
            return


def animate_wm(
    trace: Trace,
    path: str | os.PathLike[str],
    fps: float = 1.0,
    max_frames: int = 60,
    dpi: float = 60.0,
) -> int:
    """Write the animated WM of ``trace`` to ``path`` (.gif or .html); returns the frame count."""
    file_format = picture_format(path, ANIMATION_FORMATS)
    check_writable(path)
    if fps <= 0:
        raise InputError(f"frames per second must be positive, not {fps}")
    cycles = chosen_cycles(trace_frames(trace), max_frames)
    if not cycles:
        raise InputError(f"{trace.path}: the trace has no cycles")
    if file_format == "gif":
        _write_gif(trace, cycles, Path(path), fps, dpi)
    else:
        write_atomic(path, _html(trace, cycles, fps))
    return len(cycles)


def _write_gif(trace: Trace, cycles: Sequence[int], path: Path, fps: float, dpi: float) -> None:
    import imageio.v2 as imageio

    width_px = height_px = 0
    for frame in _frames_at(trace, cycles):
        layout = tree_layout(frame.snapshot)
        labels = {
            p.info.id: node_lines(p.info, frame.marks.label_of(p.info.id)) for p in layout.nodes
        }
        w, h = picture_geometry(layout, labels).size_px(dpi)
        width_px, height_px = max(width_px, w), max(height_px, h)
    buffer = io.BytesIO()
    writer: Any = imageio.get_writer(buffer, format="GIF", mode="I", duration=1000.0 / fps, loop=0)
    with writer:
        for frame in _frames_at(trace, cycles):
            figure = draw_wm(frame.snapshot, frame.marks, frame_title(trace, frame), dpi)
            writer.append_data(_padded(figure_rgb(figure), height_px, width_px))
    write_atomic(path, buffer.getvalue())


def _padded(rgb: np.ndarray, height_px: int, width_px: int) -> np.ndarray:
    canvas = np.full((height_px, width_px, 3), 255, dtype=np.uint8)
    h, w = min(rgb.shape[0], height_px), min(rgb.shape[1], width_px)
    canvas[:h, :w] = rgb[:h, :w]
    return canvas


def _html(trace: Trace, cycles: Sequence[int], fps: float) -> str:
    slides = []
    for index, frame in enumerate(_frames_at(trace, cycles)):
        svg = figure_bytes(draw_wm(frame.snapshot, frame.marks, frame_title(trace, frame)), "svg")
        text = svg.decode("utf-8")
        text = text[text.index("<svg") :]
        hidden = "" if index == 0 else " hidden"
        decisions = "".join(f"<li>{html.escape(d.reason)}</li>" for d in frame.decisions)
        slides.append(
            f'<section class="frame"{hidden} data-cycle="{frame.cycle}">{text}'
            f"<ul>{decisions}</ul></section>"
        )
    title = html.escape(f"{trace.path.name}: working memory across the run")
    return _PAGE.format(
        title=title, last=len(slides) - 1, delay_ms=round(1000 / fps), slides="\n".join(slides)
    )


_PAGE = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>body{{font-family:sans-serif;margin:1em}} svg{{max-width:100%;height:auto}}
#bar{{position:sticky;top:0;background:#fff;padding:.4em 0}}</style></head>
<body><h1>{title}</h1>
<div id="bar"><button id="prev">&#9664;</button> <button id="play">play</button>
<button id="next">&#9654;</button>
<input id="slider" type="range" min="0" max="{last}" value="0" style="width:50%">
<span id="where"></span></div>
{slides}
<script>
const frames = [...document.querySelectorAll('.frame')];
const slider = document.getElementById('slider'), where = document.getElementById('where');
let i = 0, timer = null;
function show(k) {{
  i = Math.max(0, Math.min(frames.length - 1, k));
  frames.forEach((f, j) => f.hidden = j !== i);
  slider.value = i;
  where.textContent = 'frame ' + (i + 1) + '/' + frames.length
    + ', cycle ' + frames[i].dataset.cycle;
}}
function stop() {{ clearInterval(timer); timer = null; }}
document.getElementById('prev').onclick = () => show(i - 1);
document.getElementById('next').onclick = () => show(i + 1);
slider.oninput = () => show(+slider.value);
document.getElementById('play').onclick = () => {{
  if (timer) {{ stop(); return; }}
  timer = setInterval(() => {{ if (i >= frames.length - 1) stop(); else show(i + 1); }},
                      {delay_ms});
}};
document.addEventListener('keydown', e => {{
  if (e.key === 'ArrowLeft') show(i - 1);
  if (e.key === 'ArrowRight') show(i + 1);
}});
show(0);
</script></body></html>
"""

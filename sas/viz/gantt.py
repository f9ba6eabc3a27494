"""A Gantt chart of a run: both arms' behaviours over time, coloured by task, waits marked.

One row per arm; each behaviour is a bar from its start to its end, coloured by the task it
belongs to (:mod:`sas.viz.run_timeline`); back-to-back parts of one subtask (learned segments)
are labelled once, when the label fits. A failed behaviour has a thick dark red edge. A behaviour
kept waiting for an object held by the other arm (contention, paper Sec. III-C) is drawn as a
red hatched strip under its arm's row, labelled with the contended object; waits that overlap
in time get lanes of their own.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import TYPE_CHECKING

from sas.viz.figure_io import new_figure
from sas.viz.run_timeline import Bar, RunTimeline, Wait

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: Qualitative colours for tasks (matplotlib's tab10, light enough for black labels).
TASK_COLOURS = (
    "#8fbbd9",
    "#ffbf86",
    "#95cf95",
    "#ea9393",
    "#c5b0d5",
    "#c49c94",
    "#f7b6d2",
    "#c7c7c7",
    "#dbdb8d",
    "#9edae5",
)
WAIT_COLOUR = "#c0392b"
FAILED_EDGE = "#8b0000"
ROW_IN = 0.9
#: Height of one lane of waits under an arm's bars, in rows.
LANE = 0.32
CHAR_IN = 0.55 * 8 / 72  # mean character width of 8 pt DejaVu Sans, inches


def short_label(bar: Bar) -> str:
    """The task labelling a bar, without its arm argument: ``subtask(take,tomato)``; a two-arm
    task keeps both arms, as ``subtask(left+right,handover,cup)`` on both rows."""
    task = bar.label_task
    if "both(" in task:
        return _PAIR.sub(r"\1+\2", task)
    return (
        task.replace(f"({bar.arm},", "(").replace(f",{bar.arm},", ",").replace(f",{bar.arm})", ")")
    )


#: ``both(L,F)`` of a two-arm task (:mod:`sas.ltm.arms`).
_PAIR = re.compile(r"both\(([^,()]+),([^,()]+)\)")


def label_spans(bars: Sequence[Bar]) -> list[tuple[float, float, str]]:
    """(start s, end s, label) of each run of back-to-back bars with the same label on one
    arm (``bars`` in start order): the parts of one subtask are labelled once."""
    spans: list[tuple[float, float, str]] = []
    for bar in bars:
        label = short_label(bar)
        if bar.status == "failure":
            label += " [failed]"
        if spans and spans[-1][2] == label and abs(spans[-1][1] - bar.start_s) < 1e-9:
            spans[-1] = (spans[-1][0], bar.end_s, label)
        else:
            spans.append((bar.start_s, bar.end_s, label))
    return spans


def wait_lanes(waits: Sequence[Wait]) -> list[int]:
    """A lane per wait (0 = just under the bars) so that waits of one arm never overlap."""
    lanes: list[int] = []
    lane_ends: dict[str, list[float]] = {}
    for wait in waits:
        ends = lane_ends.setdefault(wait.arm, [])
        lane = next((k for k, end in enumerate(ends) if end <= wait.start_s + 1e-9), len(ends))
        if lane == len(ends):
            ends.append(wait.end_s)
        else:
            ends[lane] = wait.end_s
        lanes.append(lane)
    return lanes


def draw_gantt(
    timeline: RunTimeline, title: str = "", width_in: float = 12.0, dpi: float = 100.0
) -> Figure:
    """A figure of the run's timeline (save it with :func:`sas.viz.figure_io.save_figure`)."""
    arms = timeline.arms
    waits = sorted(timeline.waits, key=lambda w: (w.start_s, w.node_id))
    lanes = wait_lanes(waits)
    lane_count = {
        arm: 1 + max((k for w, k in zip(waits, lanes, strict=True) if w.arm == arm), default=-1)
        for arm in arms
    }
    rows: dict[str, float] = {}
    y = 0.1  # from the bottom: each arm's lanes of waits, then its bars (0.6 high), a gap
    for arm in reversed(arms):
        rows[arm] = y + LANE * lane_count[arm] + 0.3
        y = rows[arm] + 0.3 + 0.4
    units = y - 0.3
    legend_rows = (len(timeline.groups()) + 4) // 4
    height_in = 1.0 + ROW_IN * units + 0.25 * legend_rows
    figure = new_figure(width_in, height_in, dpi)
    bottom = (0.55 + 0.25 * legend_rows) / height_in
    axes = figure.add_axes((0.1, bottom, 0.87, 1.0 - bottom - 0.4 / height_in))
    colours = {
        group: TASK_COLOURS[i % len(TASK_COLOURS)] for i, group in enumerate(timeline.groups())
    }
    end_s = max(timeline.end_s, 1e-3)
    plot_width_in = width_in * 0.87
    for bar in timeline.bars:
        failed = bar.status == "failure"
        axes.broken_barh(
            [(bar.start_s, bar.end_s - bar.start_s)],
            (rows[bar.arm] - 0.3, 0.6),
            facecolors=colours[bar.group],
            edgecolors=FAILED_EDGE if failed else "#333333",
            linewidth=1.5 if failed else 0.6,
        )
    for arm in arms:
        for start_s, stop_s, text in label_spans(timeline.of_arm(arm)):
            fits = (stop_s - start_s) / end_s * plot_width_in / CHAR_IN
            label = text if len(text) <= fits else text[: max(int(fits) - 1, 0)] + "…"
            if fits >= 4:
                axes.text(
                    (start_s + stop_s) / 2,
                    rows[arm],
                    label,
                    ha="center",
                    va="center",
                    fontsize=8,
                    clip_on=True,
                )
    for wait, lane in zip(waits, lanes, strict=True):
        wait_y = rows[wait.arm] - 0.3 - LANE * (lane + 0.5)
        axes.broken_barh(
            [(wait.start_s, max(wait.end_s - wait.start_s, end_s * 0.003))],
            (wait_y - LANE * 0.35, LANE * 0.7),
            facecolors="none",
            edgecolors=WAIT_COLOUR,
            hatch="////",
            linewidth=0.8,
        )
        axes.text(
            wait.start_s + end_s * 0.004,
            wait_y,
            f"waits for {wait.resource}",
            color=WAIT_COLOUR,
            fontsize=7,
            va="center",
            ha="left",
            bbox={"facecolor": "white", "edgecolor": "none", "pad": 0.5},
        )
    axes.set_yticks([rows[arm] for arm in arms], [f"{arm} arm" for arm in arms])
    axes.set_ylim(0.0, units)
    axes.set_xlim(0.0, end_s * 1.01)
    axes.set_xlabel("world time, s")
    axes.grid(axis="x", color="#dddddd", linewidth=0.6)
    axes.set_axisbelow(True)
    heading = title or "timeline"
    axes.set_title(f"{heading}  ({timeline.status} at {timeline.end_s:.2f} s)", fontsize=10)
    _legend(figure, axes, colours)
    return figure


def _legend(figure: Figure, axes: object, colours: dict[str, str]) -> None:
    from matplotlib.patches import Patch

    handles = [
        Patch(facecolor=colour, edgecolor="#333333", label=group)
        for group, colour in colours.items()
    ]
    handles.append(
        Patch(
            facecolor="none",
            edgecolor=WAIT_COLOUR,
            hatch="////",
            label="waits (for an object, or the space over a shared one)",
        )
    )
    figure.legend(
        handles=handles, loc="lower center", ncol=min(len(handles), 4), fontsize=8, frameon=False
    )

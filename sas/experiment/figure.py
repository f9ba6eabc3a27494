"""The experiment's pictures: Table I as a bar chart, and a Gantt chart of one dual-arm trial.

The bar chart shows each condition's mean execution time with its standard deviation as an error
bar, the success rate written on the bar, and the dual-arm lower bound as a dashed line. The
Gantt chart is :func:`sas.viz.gantt.draw_gantt` of a trial's behaviours (both arms' rows,
coloured by the topping each behaviour belongs to). Both are written with the Agg backend.
"""

from __future__ import annotations

import math
from pathlib import Path

from sas.experiment.table import TableOne
from sas.experiment.trial import TrialResult


def write_bar_chart(table: TableOne, path: str | Path, title: str = "Table I") -> None:
    """The bar chart of ``table`` as a PNG/SVG/PDF at ``path`` (format from the suffix)."""
    from sas.viz.figure_io import new_figure, save_figure

    figure = new_figure(5.0, 4.0, 100.0)
    axes = figure.add_subplot(1, 1, 1)
    names = [f"{row.condition.value}-arm" for row in table.rows]
    means = [0.0 if math.isnan(row.mean_s) else row.mean_s for row in table.rows]
    stds = [0.0 if math.isnan(row.std_s) else row.std_s for row in table.rows]
    colours = ["#8fbbd9" if row.condition.value == "dual" else "#ffbf86" for row in table.rows]
    bars = axes.bar(names, means, yerr=stds, capsize=8, color=colours, edgecolor="#333333")
    for bar, row in zip(bars, table.rows, strict=True):
        axes.text(
            bar.get_x() + bar.get_width() / 2,
            bar.get_height() / 2,
            f"success {row.success_rate:.2f}\n({row.successes}/{row.trials})",
            ha="center",
            va="center",
            fontsize=9,
        )
    if not math.isnan(table.bound_s):
        axes.axhline(table.bound_s, linestyle="--", color="#c0392b", linewidth=1.2)
        axes.text(
            -0.45, table.bound_s, " dual-arm lower bound", va="bottom", fontsize=8, color="#c0392b"
        )
    gain = "" if math.isnan(table.gain) else f"  (dual-arm gain {100 * table.gain:.1f} %)"
    axes.set_title(title + gain, fontsize=10)
    axes.set_ylabel("execution time [s] (mean ± std)")
    axes.set_ylim(0.0, max([m + s for m, s in zip(means, stds, strict=True)] + [1.0]) * 1.15)
    figure.tight_layout()
    save_figure(figure, path)


def write_gantt(result: TrialResult, path: str | Path) -> None:
    """The Gantt chart of one trial's behaviours at ``path``."""
    from sas.viz.figure_io import save_figure
    from sas.viz.gantt import draw_gantt
    from sas.viz.run_timeline import Bar, RunTimeline, Wait, plain_task

    bars = tuple(
        Bar(
            interval.arm,
            index,
            interval.task,
            plain_task(interval.group),
            interval.start_s,
            interval.end_s,
            interval.status,
            interval.subtask if interval.subtask != interval.task else "",
        )
        for index, interval in enumerate(result.intervals)
    )
    waits = tuple(
        Wait(w.arm, -index - 1, w.task, w.resource, w.rival, w.start_s, w.end_s)
        for index, w in enumerate(result.waits)
    )
    timeline = RunTimeline(result.arms, bars, waits, result.time_s, result.status)
    title = (
        f"{result.condition.value}-arm trial, seed {result.seed}: {result.status} in "
        f"{result.time_s:.1f} s (lower bound {result.bound.bound_s:.1f} s)"
    )
    save_figure(draw_gantt(timeline, title), path)

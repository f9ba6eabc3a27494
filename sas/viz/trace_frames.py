"""What every view of a replayed run needs at one cycle: the WM, the last contention, the arms.

:func:`trace_frames` replays a trace (:mod:`sas.trace.replay`, exact, no world needed) and
yields one :class:`TraceFrame` per cycle, so pictures, the animated WM and interactive replay
all read the same thing.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass

from sas.contention.decision import Decision
from sas.executive.executive import Executive
from sas.executive.report import CycleReport
from sas.trace.replay import Trace
from sas.viz.contention_marks import ContentionMarks
from sas.wm.node import NodeInfo


@dataclass(frozen=True)
class TraceFrame:
    """The state right after cycle ``cycle``: WM snapshot, this cycle's report, the latest
    contention at or before it, and the task running on each arm (arm -> task)."""

    cycle: int
    time_s: float
    snapshot: tuple[NodeInfo, ...]
    report: CycleReport
    marks: ContentionMarks
    running: tuple[tuple[str, str], ...]

    @property
    def decisions(self) -> tuple[Decision, ...]:
        """Decisions logged in this very cycle."""
        return self.report.decisions

    def running_on(self) -> Mapping[str, str]:
        return dict(self.running)


def running_tasks(executive: Executive) -> tuple[tuple[str, str], ...]:
    """(arm, task) of every arm's running behaviour, in the executive's arm order."""
    running = executive.running()
    return tuple((arm, executive.wm[running[arm]].task) for arm in executive.arms if arm in running)


def frame_after(report: CycleReport, executive: Executive, marks: ContentionMarks) -> TraceFrame:
    """The frame of ``executive`` right after the cycle of ``report``; ``marks`` are those of
    the previous frame, kept when this cycle logged no decision."""
    if report.decisions:
        marks = ContentionMarks.from_decisions(report.cycle, report.decisions)
    return TraceFrame(
        report.cycle,
        report.time_s,
        executive.wm.snapshot(),
        report,
        marks,
        running_tasks(executive),
    )


def trace_frames(trace: Trace) -> Iterator[TraceFrame]:
    """One frame per replayed cycle, in order."""
    marks = ContentionMarks()
    for report, executive in trace.replay():
        frame = frame_after(report, executive, marks)
        marks = frame.marks
        yield frame

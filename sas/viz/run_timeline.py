"""A run's per-arm behaviour intervals and waits for contended objects, read from its trace.

Read straight from the trace lines (``started``, ``behaviours_ended``, ``stopped``,
``allocated``, ``decisions``), without replaying the executive, so a timeline of any trace,
symbolic or MuJoCo, is quick. Each behaviour is coloured by its *task*: the child of the root
task that it belongs to (``add(A,tomato)`` in the pizza), so both arms' parts of one topping
share a colour.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from sas.errors import InputError
from sas.trace.reader import read_header, read_lines

if TYPE_CHECKING:
    from sas.executive.report import CycleReport

_RENAMED = re.compile(r"\b([A-Z][A-Za-z0-9]*)_[0-9]+\b")


def plain_task(task: str) -> str:
    """``add(A_1,tomato)`` -> ``add(A,tomato)``: variables as the user wrote them."""
    return _RENAMED.sub(r"\1", task)


@dataclass(frozen=True)
class Bar:
    """One behaviour on one arm from ``start_s`` to ``end_s``, ending with ``status``
    (``success``, ``failure``, ``stopped`` or ``running`` if the trace ends first).

    ``part_of`` is the parent task when the behaviour's task has it (a compound term) as an
    argument, else empty: a learned ``segment(subtask(left,pour,tomato),2)`` is part of
    ``subtask(left,pour,tomato)``, and consecutive parts of one subtask are labelled once.
    """

    arm: str
    node_id: int
    task: str
    group: str
    start_s: float
    end_s: float
    status: str
    part_of: str = ""

    @property
    def label_task(self) -> str:
        return self.part_of or self.task


@dataclass(frozen=True)
class Wait:
    """A behaviour kept from starting by an object another arm held, ``start_s``..``end_s``."""

    arm: str
    node_id: int
    task: str
    resource: str
    rival: str
    start_s: float
    end_s: float


@dataclass(frozen=True)
class RunTimeline:
    """Everything a Gantt chart of a run shows."""

    arms: tuple[str, ...]
    bars: tuple[Bar, ...]
    waits: tuple[Wait, ...]
    end_s: float
    status: str

    def groups(self) -> tuple[str, ...]:
        """The tasks bars are coloured by, in order of first start."""
        seen: dict[str, None] = {}
        for bar in sorted(self.bars, key=lambda b: (b.start_s, b.node_id)):
            seen.setdefault(bar.group, None)
        return tuple(seen)

    def of_arm(self, arm: str) -> tuple[Bar, ...]:
        return tuple(bar for bar in self.bars if bar.arm == arm)


class _Builder:
    def __init__(self, arms: tuple[str, ...]) -> None:
        self.arms = arms
        self.parents: dict[int, int | None] = {}
        self.tasks: dict[int, str] = {}
        self.root_task: int | None = None
        #: (node id, arm) -> an open bar; a two-arm behaviour has one on each of its arms.
        self.open_bars: dict[tuple[int, str], tuple[str, str, str, str, float]] = {}
        self.open_waits: dict[int, tuple[str, str, str, str, float]] = {}
        self.bars: list[Bar] = []
        self.waits: list[Wait] = []
        self.time_s = 0.0

    def group_of(self, node_id: int) -> str:
        current: int | None = node_id
        while current is not None:
            parent = self.parents.get(current)
            if parent is not None and parent == self.root_task:
                return plain_task(self.tasks[current])
            current = parent
        return self.tasks.get(node_id, "?")

    def part_of(self, node_id: int) -> str:
        parent = self.parents.get(node_id)
        parent_task = self.tasks.get(parent, "") if parent is not None else ""
        task = self.tasks.get(node_id, "")
        if "(" not in parent_task or parent_task == task:
            return ""  # a bare name such as pizza may equally be an object argument
        argument = re.compile(rf"[(,]{re.escape(parent_task)}[,)]")
        return parent_task if argument.search(task) else ""

    def line(self, line: Mapping[str, Any]) -> None:
        t = float(line.get("t", self.time_s))
        self.time_s = t
        for node_id, parent, _kind, task in line.get("allocated", ()):
            self.parents[node_id] = parent
            self.tasks[node_id] = task
            if parent == 0 and self.root_task is None:
                self.root_task = node_id
        for node_id, arm, _task, status, _reason in line.get("behaviours_ended", ()):
            self._close_bar(node_id, arm, t, status)
        for node_id, arm, _task, _status, _reason in line.get("stopped", ()):
            self._close_bar(node_id, arm, t, "stopped")
        for node_id in line.get("deallocated", ()):
            self._close_wait(node_id, t)
        for node_id, arm, task in line.get("started", ()):
            for waiting in [n for n, w in self.open_waits.items() if w[0] == arm]:
                self._close_wait(waiting, t)  # a busy arm is not kept waiting
            bar = (arm, task, self.group_of(node_id), self.part_of(node_id), t)
            self.open_bars[(node_id, arm)] = bar
        for decision in line.get("decisions", ()):
            self._decision(decision, t)

    def _decision(self, decision: Mapping[str, Any], t: float) -> None:
        node_id = int(decision["node"])
        resource = decision.get("resource")
        if decision.get("outcome") != "waits" or not resource or resource[0] != "object":
            self._close_wait(node_id, t)  # any other decision on the node ends its last wait
            return
        still = self.open_waits.get(node_id)
        if still is not None and still[2] == resource[1]:
            return  # the same wait, its object now held or promised by another
        self._close_wait(node_id, t)
        rival_id = decision.get("rival")
        rival = self.tasks.get(rival_id, "") if rival_id is not None else ""
        self.open_waits[node_id] = (decision["arm"], decision["task"], resource[1], rival, t)

    def _close_bar(self, node_id: int, arm: str, t: float, status: str) -> None:
        if (node_id, arm) in self.open_bars:
            arm, task, group, part_of, start = self.open_bars.pop((node_id, arm))
            self.bars.append(Bar(arm, node_id, task, group, start, t, status, part_of))

    def _close_wait(self, node_id: int, t: float) -> None:
        if node_id in self.open_waits:
            arm, task, resource, rival, start = self.open_waits.pop(node_id)
            self.waits.append(Wait(arm, node_id, task, resource, rival, start, t))

    def finish(self, status: str) -> RunTimeline:
        """The timeline so far, bars and waits still open ending now (the builder goes on)."""
        t = self.time_s
        open_bars = [
            Bar(arm, node_id, task, group, start, t, "running", part_of)
            for (node_id, _), (arm, task, group, part_of, start) in self.open_bars.items()
        ]
        open_waits = [
            Wait(arm, node_id, task, resource, rival, start, t)
            for node_id, (arm, task, resource, rival, start) in self.open_waits.items()
        ]
        bars = tuple(sorted([*self.bars, *open_bars], key=lambda b: (b.start_s, b.node_id)))
        waits = tuple(sorted([*self.waits, *open_waits], key=lambda w: (w.start_s, w.node_id)))
        return RunTimeline(self.arms, bars, waits, t, status)

    def shape(self) -> tuple[int, int, int, int]:
        """Counts that change whenever a bar or a wait opens or closes."""
        return len(self.bars), len(self.waits), len(self.open_bars), len(self.open_waits)


class GrowingTimeline:
    """The timeline of a run so far, taking in its cycle lines one at a time (the browser
    view's Gantt chart, growing during a live run, never rebuilt from every line)."""

    def __init__(self, arms: tuple[str, ...]) -> None:
        self._builder = _Builder(arms)
        #: Counts the lines that opened or closed a bar or a wait.
        self.changes = 0

    def line(self, line: Mapping[str, Any]) -> None:
        """Take in the next cycle line."""
        before = self._builder.shape()
        self._builder.line(line)
        if self._builder.shape() != before:
            self.changes += 1

    def so_far(self, status: str = "running") -> RunTimeline:
        """The timeline up to the last line taken in, open bars and waits ending there."""
        return self._builder.finish(status)


class ReportTimeline:
    """The timeline built while a run goes, from each cycle's report (the trace line it makes),
    for runs that write no trace (the trials of ``sas experiment``)."""

    def __init__(self, arms: tuple[str, ...]) -> None:
        self._builder = _Builder(arms)

    def add(self, report: CycleReport) -> None:
        """Take in one cycle. A quiet cycle (most of a MuJoCo run's) opens and closes nothing,
        so only its time is kept; the line of any other leaves out the positions, which no bar
        or wait reads."""
        if report.quiet:
            self._builder.time_s = float(report.time_s)
            return
        from sas.trace.format import cycle_line

        self._builder.line(cycle_line(report, moved=False))

    def finish(self, status: str, end_s: float) -> RunTimeline:
        """The timeline of the run, ended at ``end_s`` with ``status``."""
        self._builder.time_s = end_s
        return self._builder.finish(status)


def timeline_of_lines(arms: tuple[str, ...], lines: Iterable[Mapping[str, Any]]) -> RunTimeline:
    """The timeline of trace lines (header first or not), for a run on ``arms``."""
    builder = _Builder(arms)
    status = "running"
    for line in lines:
        if line.get("type") == "cycle":
            builder.line(line)
        elif line.get("type") == "end":
            status = str(line.get("status", status))
            builder.time_s = float(line.get("time_s", builder.time_s))
    return builder.finish(status)


def read_timeline(path: str | Path) -> RunTimeline:
    """The timeline of the trace at ``path``; :class:`InputError` if it is not a trace."""
    header = read_header(path)
    try:
        arms = tuple(str(arm) for arm in header["config"]["arms"])
    except (KeyError, TypeError) as error:
        raise InputError(f"{path}: malformed trace header: no arms ({error})") from error
    try:
        return timeline_of_lines(arms, read_lines(path))
    except (KeyError, TypeError, ValueError, AttributeError, IndexError) as error:
        raise InputError(f"{path}: malformed trace line: {error!r}") from error

"""What a trial records while it runs: each behaviour as it ran on its arm, the waits, and the
WM nodes the lower bound is worked out from (:mod:`sas.experiment.trial`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from sas.executive.report import CycleReport
from sas.experiment.lower_bound import Span, TaskNode


@dataclass(frozen=True)
class Interval:
    """One behaviour as it ran on an arm: task, the subtask it is part of (itself unless it is a
    learned segment), the root's subtask it belongs to (``group``, e.g. ``add(left,tomato)``),
    start and end (s), outcome."""

    arm: str
    task: str
    subtask: str
    group: str
    start_s: float
    end_s: float
    status: str


@dataclass(frozen=True)
class WaitInterval:
    """A behaviour of ``arm`` kept waiting, ``start_s``..``end_s``: by the executive for an
    object (``resource``: held by, or promised to, ``rival``), or by the world at a segment's
    start or at a shared object's rim for the space over it (``resource`` :data:`SHARED_SPACE`,
    ``rival`` what it waits for)."""

    arm: str
    task: str
    resource: str
    rival: str
    start_s: float
    end_s: float


#: The resource of the world's waits for the space over a shared object (the pizza, the bin).
SHARED_SPACE = "space over a shared object"


@dataclass
class Recorder:
    """Gathers, cycle by cycle, the WM nodes, the behaviours as they ran and their objects.

    A MuJoCo segment may wait at its start for the space over a shared object
    (:mod:`sas.execution.shared_area`) while the executive counts it as running; that wait
    (``waited_s`` of the world's behaviour) is the schedule's, so the bound's span leaves it out.
    """

    executive: Any
    world: Any = None
    nodes: dict[int, TaskNode] = field(default_factory=dict)
    running: dict[int, tuple[str, str, float, bool, tuple[str, ...]]] = field(default_factory=dict)
    spans: list[Span] = field(default_factory=list)
    intervals: list[Interval] = field(default_factory=list)
    waited: dict[int, float] = field(default_factory=dict)
    world_waits: list[WaitInterval] = field(default_factory=list)
    open_world_waits: dict[int, tuple[str, str, str, float]] = field(default_factory=dict)
    timeline: Any = None

    def __post_init__(self) -> None:
        from sas.viz.run_timeline import ReportTimeline

        for record in self.executive.wm.records():
            self._keep(record.id)
        self.timeline = ReportTimeline(tuple(self.executive.arms))

    def add(self, report: CycleReport) -> None:
        self.timeline.add(report)
        self._note_waits(report.time_s)
        for allocation in report.allocated:
            self._keep(allocation.node_id)
        for ended in (*report.ended, *report.stopped):
            if ended.node_id in self.running:
                status = ended.status.value if ended in report.ended else "stopped"
                self._close(ended.node_id, report.time_s, status)
        for spec in report.started:
            self.running[spec.node_id] = (
                spec.arm,
                spec.task,
                report.time_s,
                spec.kind is not None,
                spec.objects,
            )

    def finish(self, time_s: float, status: str) -> tuple[WaitInterval, ...]:
        """Close what still runs; every wait of the run, in start order."""
        for node_id in list(self.running):
            self._close(node_id, time_s, "running")
        for node_id in list(self.open_world_waits):
            self._close_world_wait(node_id, time_s)
        decided = self.timeline.finish(status, time_s).waits
        waits = [
            WaitInterval(w.arm, w.task, w.resource, w.rival, w.start_s, w.end_s)
            for w in decided
            if w.end_s > w.start_s
        ]
        waits += [w for w in self.world_waits if w.end_s > w.start_s]
        return tuple(sorted(waits, key=lambda w: (w.start_s, w.arm, w.task)))

    def _note_waits(self, time_s: float) -> None:
        behaviour_of = getattr(self.world, "behaviour", None)
        if behaviour_of is None:
            return
        for node_id, (arm, task, *_) in self.running.items():
            behaviour = behaviour_of(arm)
            if behaviour is None or behaviour.spec.node_id != node_id:
                continue
            self.waited[node_id] = float(getattr(behaviour, "waited_s", 0.0))
            blocker = getattr(behaviour, "waiting_for", None)
            still = self.open_world_waits.get(node_id)
            if still is not None and (blocker is None or blocker != still[2]):
                self._close_world_wait(node_id, time_s)
                still = None
            if blocker is not None and still is None:
                self.open_world_waits[node_id] = (arm, task, str(blocker), time_s)

    def _close_world_wait(self, node_id: int, end_s: float) -> None:
        arm, task, blocker, start_s = self.open_world_waits.pop(node_id)
        self.world_waits.append(WaitInterval(arm, task, SHARED_SPACE, blocker, start_s, end_s))

    def _keep(self, node_id: int) -> None:
        from sas.wm.conditions import atoms

        if node_id in self.nodes or node_id not in self.executive.wm:
            return
        record = self.executive.wm[node_id]
        post = record.postcondition
        self.nodes[node_id] = TaskNode(
            node_id,
            record.task,
            record.parent,
            frozenset(atoms(record.releaser)),
            frozenset(atoms(post)) if post is not None else frozenset(),
        )

    def _close(self, node_id: int, end_s: float, status: str) -> None:
        if node_id in self.open_world_waits:
            self._close_world_wait(node_id, end_s)
        arm, task, start_s, segment, objects = self.running.pop(node_id)
        waited_s = min(self.waited.pop(node_id, 0.0), end_s - start_s)
        if status != "failure":  # a failed attempt is no work the task needed
            self.spans.append(Span(node_id, task, start_s + waited_s, end_s, segment, objects))
        node = self.nodes.get(node_id)
        parent = self.nodes.get(node.parent) if node is not None and node.parent else None
        subtask = parent.task if segment and parent is not None else task
        group = self._group(node_id)
        self.intervals.append(Interval(arm, task, subtask, group, start_s, end_s, status))

    def _group(self, node_id: int) -> str:
        """The task of the root's child above ``node_id`` (the node's own if none)."""
        root = self.executive.alive.root_task
        current = self.nodes.get(node_id)
        while current is not None and current.parent is not None and current.parent != root:
            above = self.nodes.get(current.parent)
            if above is None:
                break
            current = above
        return current.task if current is not None else ""

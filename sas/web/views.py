"""The messages that bring one page up to date: changes of the WM since what it was sent, new
decisions, the Gantt chart, the run's status, a node's history.

Each open page has a :class:`Viewer` that remembers what it was sent, so the WM goes out as the
shapes and numbers that changed and the ids that went (:mod:`sas.web.sample`), never whole once
the page has it; the Gantt chart goes out when a bar or a wait opened or closed, or (a live
run's bars growing) once a second.
"""

from __future__ import annotations

import bisect
import time
from collections.abc import Callable
from typing import Any

from sas.contention.resources import Resource, ResourceKind
from sas.viz.run_timeline import RunTimeline
from sas.web.history import NodeHistory
from sas.web.lines import CycleLines
from sas.web.sample import SHAPE_FIELDS, SentWM, WMSample
from sas.web.session import Session, Status

Message = dict[str, Any]

#: Seconds between two Gantt charts of a live run when no bar opened or closed.
GANTT_EVERY_S = 1.0


class Viewer:
    """One page of ``session``: what it has been sent, and what it shows (``cycle``, or the
    live run's latest cycle while ``follow``)."""

    def __init__(self, session: Session, clock: Callable[[], float] = time.monotonic) -> None:
        self.session = session
        self.follow = session.live
        self.cycle = 0
        self.clock = clock
        self._sent = SentWM()
        self._decisions_read = 0
        self._gantt: tuple[int, int] = (-1, -1)
        self._gantt_at = -float("inf")
        self._status: Status | None = None
        self._status_lines = -1
        self._live_cycle = -1
        self._frame = -1

    def resume_following(self) -> None:
        """Show the live run's latest cycle again (resent at the next catch-up)."""
        self.follow = self.session.live
        self._live_cycle = -1

    def hello(self) -> Message:
        header = self.session.header
        return {
            "type": "hello",
            "live": self.session.live,
            "source": self.session.source,
            "task": header.get("task"),
            "world": header.get("world"),
            "seed": header.get("seed"),
            "arms": list(self.session.arms),
            "fields": list(SHAPE_FIELDS),
        }

    def wm(self, cycle: int, time_s: float, sample: WMSample) -> Message:
        """The WM of ``cycle`` as the changes from what this page has."""
        changes = self._sent.update(sample)
        self.cycle = cycle
        frames = self.session.frames
        return {
            "type": "wm",
            "cycle": cycle,
            "t": time_s,
            "follow": self.follow,
            "shapes": {str(node): shape for node, shape in changes.shapes.items()},
            "removed": changes.removed,
            "behaviours": changes.behaviours,
            "thousandths": changes.thousandths,
            "marks": marks_at(self.session.lines, cycle),
            "frame": None if frames is None else frames.number_at(time_s),
        }

    def catch_up(self) -> list[Message]:
        """Whatever changed in the session since the last call."""
        session = self.session
        messages: list[Message] = []
        lines = session.lines
        count = len(lines)
        decided = lines.decisions[self._decisions_read :]
        if decided:
            self._decisions_read += len(decided)
            messages.append({"type": "decisions", "items": decision_items(decided)})
        gantt_message = self._gantt_if_changed(count)
        if gantt_message is not None:
            messages.append(gantt_message)
        live = session.live_sample
        if self.follow and live is not None and live.cycle != self._live_cycle:
            self._live_cycle = live.cycle
            messages.append(self.wm(live.cycle, live.time_s, live.sample))
            session.sample_wanted = True
        frame = session.frame
        if frame is not None and frame[0] != self._frame:
            self._frame = frame[0]
            messages.append({"type": "frame", "number": frame[0]})
        status = session.status
        if status != self._status or count != self._status_lines:
            self._status, self._status_lines = status, count
            messages.append(status_message(session))
        return messages

    def _gantt_if_changed(self, count: int) -> Message | None:
        if count == self._gantt[1]:
            return None
        changes, timeline = self.session.timeline()
        now = self.clock()
        if changes == self._gantt[0] and now - self._gantt_at < GANTT_EVERY_S:
            return None
        self._gantt, self._gantt_at = (changes, count), now
        return gantt(timeline)


def status_message(session: Session) -> Message:
    last = session.lines.last
    return {
        "type": "status",
        "state": session.status.state,
        "message": session.status.message,
        "last_cycle": -1 if last is None else last["cycle"],
        "t": 0.0 if last is None else last["t"],
    }


def decision_items(decided: list[tuple[int, float, list[dict[str, Any]]]]) -> list[list[Any]]:
    """[cycle, t, arm, node, task, outcome, reason] of every decision of ``decided``
    ((cycle, t, decisions), as :attr:`CycleLines.decisions` keeps them)."""
    return [
        [cycle, t, d["arm"], d["node"], d["task"], d["outcome"], d["reason"]]
        for cycle, t, decisions in decided
        for d in decisions
    ]


def marks_at(lines: CycleLines, cycle: int) -> Message:
    """Winners and losers of the last contention at or before ``cycle`` (losers with what they
    wait for), as :class:`~sas.viz.contention_marks.ContentionMarks` marks them on pictures."""
    decided = lines.decisions
    at = bisect.bisect_right(decided, cycle, key=lambda entry: entry[0])
    if not at:
        return {"cycle": None, "won": [], "waits": {}}
    decision_cycle, _, decisions = decided[at - 1]
    won = [d["node"] for d in decisions if d["outcome"] == "won"]
    waits = {str(d["node"]): _waits_for(d) for d in decisions if d["outcome"] != "won"}
    return {"cycle": decision_cycle, "won": won, "waits": waits}


def _waits_for(decision: dict[str, Any]) -> str:
    resource = decision.get("resource")
    if not resource:
        return "waits"
    return f"waits for {Resource(ResourceKind(resource[0]), resource[1])}"


def gantt(timeline: RunTimeline) -> Message:
    """Both arms' bars and waits."""
    return {
        "type": "gantt",
        "arms": list(timeline.arms),
        "groups": list(timeline.groups()),
        "end_s": timeline.end_s,
        "bars": [
            [b.arm, b.node_id, b.label_task, b.group, b.start_s, b.end_s, b.status]
            for b in timeline.bars
        ],
        "waits": [
            [w.arm, w.node_id, w.task, w.resource, w.rival, w.start_s, w.end_s]
            for w in timeline.waits
        ],
    }


def history_message(history: NodeHistory) -> Message:
    return {
        "type": "history",
        "node": history.node_id,
        "task": history.task,
        "emphasis": [list(point) for point in history.emphasis],
        "events": [list(event) for event in history.events],
    }

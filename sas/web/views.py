"""The messages that bring one page up to date: changes of the WM since what it was sent, new
decisions, the Gantt chart, the run's status, a node's history.

Each open page has a :class:`Viewer` that remembers what it was sent, so the WM goes out as the
rows that changed and the ids that went, never whole once the page has it.
"""

from __future__ import annotations

from typing import Any

from sas.contention.resources import Resource, ResourceKind
from sas.viz.run_timeline import timeline_of_lines
from sas.web.history import NodeHistory
from sas.web.rows import PAGE_FIELDS, PageRow, Rows, page_rows
from sas.web.session import Session, Status

Message = dict[str, Any]


class Viewer:
    """One page of ``session``: what it has been sent, and what it shows (``cycle``, or the
    live run's latest cycle while ``follow``)."""

    def __init__(self, session: Session) -> None:
        self.session = session
        self.follow = session.live
        self.cycle = 0
        self._rows: dict[int, PageRow] = {}
        self._lines_read = 0
        self._gantt_lines = -1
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
            "fields": list(PAGE_FIELDS),
        }

    def wm(self, cycle: int, time_s: float, rows: Rows) -> Message:
        """The WM of ``cycle`` as the changes from what this page has."""
        sent = self._rows
        shown = page_rows(rows)
        changed = {str(i): row for i, row in shown.items() if sent.get(i) != row}
        removed = [i for i in sent if i not in shown]
        self._rows = shown
        self.cycle = cycle
        return {
            "type": "wm",
            "cycle": cycle,
            "t": time_s,
            "follow": self.follow,
            "changed": changed,
            "removed": removed,
            "marks": marks_at(self.session.lines, cycle),
        }

    def catch_up(self) -> list[Message]:
        """Whatever changed in the session since the last call."""
        session = self.session
        messages: list[Message] = []
        lines = session.lines
        count = len(lines)
        if self._lines_read < count:
            items = decision_items(lines[self._lines_read : count])
            self._lines_read = count
            if items:
                messages.append({"type": "decisions", "items": items})
        if count != self._gantt_lines:
            self._gantt_lines = count
            messages.append(gantt(session, count))
        live = session.live_rows
        if self.follow and live is not None and live.cycle != self._live_cycle:
            self._live_cycle = live.cycle
            messages.append(self.wm(live.cycle, live.time_s, live.rows))
        frame = session.frame
        if frame is not None and frame[0] != self._frame:
            self._frame = frame[0]
            messages.append({"type": "frame", "number": frame[0]})
        status = session.status
        if status != self._status or count != self._status_lines:
            self._status, self._status_lines = status, count
            messages.append(status_message(session))
        return messages


def status_message(session: Session) -> Message:
    lines = session.lines
    last = lines[-1] if lines else None
    return {
        "type": "status",
        "state": session.status.state,
        "message": session.status.message,
        "last_cycle": -1 if last is None else last["cycle"],
        "t": 0.0 if last is None else last["t"],
    }


def decision_items(lines: list[dict[str, Any]]) -> list[list[Any]]:
    """[cycle, t, arm, node, task, outcome, reason] of every decision in ``lines``."""
    return [
        [line["cycle"], line["t"], d["arm"], d["node"], d["task"], d["outcome"], d["reason"]]
        for line in lines
        for d in line.get("decisions", ())
    ]


def marks_at(lines: list[dict[str, Any]], cycle: int) -> Message:
    """Winners and losers of the last contention at or before ``cycle`` (losers with what they
    wait for), as :class:`~sas.viz.contention_marks.ContentionMarks` marks them on pictures."""
    for line in reversed(lines[: cycle + 1]):
        decisions = line.get("decisions")
        if decisions:
            won = [d["node"] for d in decisions if d["outcome"] == "won"]
            waits = {str(d["node"]): _waits_for(d) for d in decisions if d["outcome"] != "won"}
            return {"cycle": line["cycle"], "won": won, "waits": waits}
    return {"cycle": None, "won": [], "waits": {}}


def _waits_for(decision: dict[str, Any]) -> str:
    resource = decision.get("resource")
    if not resource:
        return "waits"
    return f"waits for {Resource(ResourceKind(resource[0]), resource[1])}"


def gantt(session: Session, count: int) -> Message:
    """Both arms' bars and waits over the first ``count`` cycles."""
    timeline = timeline_of_lines(session.arms, session.lines[:count])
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

"""Every cycle's working memory of a run, rebuilt from its trace lines on demand.

The lines (a trace file's, or a live run's as they come) are replayed into a fresh executive
(:class:`~sas.trace.replay.Replayer`: exact, checked, no world needed), forwards and only as far
as a request needs. Each replayed cycle keeps the rows that changed and the ids that went, with
all rows every :data:`CHECKPOINT_EVERY` cycles, so the WM of any cycle so far is a checkpoint
and a few changes away, and a node's history is a scan of the changes. Changes and checkpoints
go to disk (:class:`~sas.web.lines.Spill`), as the lines do: a large WM changes most of its
rows every cycle, and memory holds only the last cycle's rows.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from sas.errors import InputError, SasError
from sas.trace.replay import Replayer
from sas.web.lines import CycleLines, Spill
from sas.web.rows import Row, Rows, wm_rows

#: Cycles between two full copies of the rows.
CHECKPOINT_EVERY = 64


@dataclass(frozen=True)
class NodeHistory:
    """One node over a run: its emphasis e whenever it changed (cycle, t, e) and what happened
    to it (cycle, t, text): allocated, state changes, contention decisions, retired or failed."""

    node_id: int
    task: str
    emphasis: tuple[tuple[int, float, float], ...]
    events: tuple[tuple[int, float, str], ...]


class WMIndex:
    """Rows of every cycle of ``lines`` (cycle lines, 0-based, appended to as a run goes on)."""

    def __init__(self, header: Mapping[str, Any], lines: CycleLines, source: str):
        self._header = header
        self._lines = lines
        self._source = source
        self._replayer: Replayer | None = None
        self._rows: Rows = {}
        self._changes = Spill()  # per cycle: (changed rows, removed ids)
        self._checkpoints = Spill()  # the rows after cycles 63, 127, ...
        self._error: SasError | None = None

    @property
    def indexed(self) -> int:
        """How many cycles are replayed so far."""
        return len(self._changes)

    def advance(self, cycle: int) -> None:
        """Replay up to ``cycle`` (or the last line there is); a replay error sticks."""
        if self._error is not None:
            raise self._error
        try:
            if self._replayer is None:
                self._replayer = Replayer(self._header, self._source)
            while len(self._changes) <= cycle and len(self._changes) < len(self._lines):
                self._step(self._replayer, self._lines[len(self._changes)])
        except SasError as error:
            self._error = error
            raise

    def _step(self, replayer: Replayer, line: dict[str, Any]) -> None:
        number = len(self._changes)
        if line.get("cycle") != number:
            raise InputError(f"{self._source}: cycle {line.get('cycle')} where {number} was due")
        replayer.step(line)
        rows = wm_rows(replayer.executive.wm)
        before = self._rows
        changed = {node_id: row for node_id, row in rows.items() if before.get(node_id) != row}
        removed = tuple(node_id for node_id in before if node_id not in rows)
        self._changes.append((changed, removed))
        self._rows = rows
        if (number + 1) % CHECKPOINT_EVERY == 0:
            self._checkpoints.append(rows)

    def rows_at(self, cycle: int) -> Rows:
        """The rows right after ``cycle``; :class:`InputError` if the run has no such cycle."""
        if cycle < 0:
            raise InputError(f"cycle must not be negative, not {cycle}")
        self.advance(cycle)
        if cycle >= len(self._changes):
            raise InputError(f"{self._source}: cycles 0..{len(self._changes) - 1}, not {cycle}")
        if cycle == len(self._changes) - 1:
            return self._rows
        checkpoints = (cycle + 1) // CHECKPOINT_EVERY
        base = checkpoints * CHECKPOINT_EVERY - 1
        rows: Rows = self._checkpoints[checkpoints - 1] if checkpoints else {}
        for number in range(base + 1, cycle + 1):
            changed, removed = self._changes[number]
            for node_id in removed:
                del rows[node_id]
            rows.update(changed)
        return rows

    def history(self, node_id: int) -> NodeHistory:
        """What happened to node ``node_id`` over every cycle so far."""
        self.advance(len(self._lines) - 1)
        task = ""
        emphasis: list[tuple[int, float, float]] = []
        events: list[tuple[int, float, str]] = []
        reasons: dict[int, list[str]] = {}
        for cycle, _, decisions in self._lines.decisions:
            for decision in decisions:
                if decision.get("node") == node_id:
                    reasons.setdefault(cycle, []).append(str(decision.get("reason", "")))
        times = self._lines.times
        previous: Row | None = None
        for cycle in range(len(self._changes)):
            changed, removed = self._changes[cycle]
            t = times[cycle]
            row = changed.get(node_id)
            if row is not None:
                task = row[2]
                if previous is None:
                    events.append((cycle, t, f"allocated ({row[3]})"))
                elif previous[3] != row[3]:
                    events.append((cycle, t, f"{previous[3]} -> {row[3]}"))
                if row[9] is not None and (previous is None or previous[9] != row[9]):
                    emphasis.append((cycle, t, row[9]))
                previous = row
            events.extend((cycle, t, reason) for reason in reasons.get(cycle, ()))
            if node_id in removed:
                events.append((cycle, t, _why_gone(self._lines[cycle], node_id)))
                previous = None
        return NodeHistory(node_id, task, tuple(emphasis), tuple(events))


def _why_gone(line: dict[str, Any], node_id: int) -> str:
    if any(retired[0] == node_id for retired in line.get("retired", ())):
        return "retired (postcondition held), deallocated"
    for failed in line.get("failed", ()):
        if failed[0] == node_id:
            return f"failed: {failed[2]}; deallocated"
    return "deallocated (its parent retired or failed)"

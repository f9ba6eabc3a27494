"""A cursor over a replayed trace: go to any cycle, forwards or back, and a node's history.

Replay only runs forwards (a cycle is a function of the WM before it), so the cursor keeps the
frames it has passed in a bounded cache; going back beyond the cache replays from the start
again. A MuJoCo trace replays without MuJoCo.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Iterator
from dataclasses import dataclass

from sas.errors import InputError
from sas.trace.replay import Trace
from sas.viz.trace_frames import TraceFrame, trace_frames
from sas.wm.node import NodeInfo


@dataclass(frozen=True)
class HistoryEntry:
    """What changed for one node in one cycle: a new state, truth value, holding, a decision,
    or its allocation (``info`` None after it was deallocated)."""

    cycle: int
    time_s: float
    info: NodeInfo | None
    events: tuple[str, ...]


class TraceCursor:
    """Frames of a trace by cycle number (0-based), replayed on demand."""

    def __init__(self, trace: Trace, cache_size: int = 2048) -> None:
        if cache_size < 1:
            raise ValueError("cache_size must be positive")
        self.trace = trace
        self.cache_size = cache_size
        self._cache: OrderedDict[int, TraceFrame] = OrderedDict()
        self._frames: Iterator[TraceFrame] = trace_frames(trace)
        self._next = 0
        self._last: int | None = None

    @property
    def last_cycle(self) -> int:
        """Number of the trace's last cycle (replays to the end the first time)."""
        if self._last is None:
            for _ in self._advance_to(None):
                pass
        assert self._last is not None
        return self._last

    def frame(self, cycle: int) -> TraceFrame:
        """The frame right after ``cycle``; :class:`InputError` if the trace has no such cycle."""
        if cycle < 0:
            raise InputError(f"cycle must not be negative, not {cycle}")
        if cycle in self._cache:
            self._cache.move_to_end(cycle)
            return self._cache[cycle]
        if cycle < self._next:
            self._frames = trace_frames(self.trace)
            self._next = 0
        for frame in self._advance_to(cycle):
            if frame.cycle == cycle:
                return frame
        raise InputError(f"{self.trace.path}: the trace has cycles 0..{self._last}, not {cycle}")

    def _advance_to(self, cycle: int | None) -> Iterator[TraceFrame]:
        for frame in self._frames:
            self._next = frame.cycle + 1
            self._cache[frame.cycle] = frame
            if len(self._cache) > self.cache_size:
                self._cache.popitem(last=False)
            yield frame
            if cycle is not None and frame.cycle >= cycle:
                return
        self._last = self._next - 1

    def history(self, node_id: int) -> list[HistoryEntry]:
        """Every cycle in which node ``node_id`` was allocated, changed state, truth values or
        holding, took part in a contention, or was deallocated (a full replay of the trace)."""
        entries: list[HistoryEntry] = []
        previous: NodeInfo | None = None
        for frame in trace_frames(self.trace):
            info = next((i for i in frame.snapshot if i.id == node_id), None)
            events = [d.reason for d in frame.decisions if d.node_id == node_id]
            if info is not None and previous is None:
                events.insert(0, f"allocated ({info.state.value})")
            elif info is None and previous is not None:
                events.insert(0, _why_gone(frame, node_id))
            elif info is not None and previous is not None:
                events[:0] = _changes(previous, info)
            if events:
                entries.append(HistoryEntry(frame.cycle, frame.time_s, info, tuple(events)))
            previous = info
        return entries

    def find(self, text: str, cycle: int) -> int:
        """Node id named by ``text``: ``12``, ``#12`` or a task string alive at ``cycle`` (else
        the first node ever allocated with that task)."""
        key = text.strip().removeprefix("#")
        if key.isdigit():
            return int(key)
        for info in self.frame(cycle).snapshot:
            if info.task == key:
                return info.id
        for frame in trace_frames(self.trace):
            for allocation in frame.report.allocated:
                if allocation.task == key:
                    return allocation.node_id
        raise InputError(f"no node {text!r} in {self.trace.path}")


def _why_gone(frame: TraceFrame, node_id: int) -> str:
    for retired in frame.report.retired:
        if retired.node_id == node_id:
            return "retired (postcondition held), deallocated"
    for failed_id, _task, reason in frame.report.failed:
        if failed_id == node_id:
            return f"failed: {reason}; deallocated"
    return "deallocated (its parent retired or failed)"


def _changes(before: NodeInfo, after: NodeInfo) -> list[str]:
    changes = []
    if before.state is not after.state:
        changes.append(f"{before.state.value} -> {after.state.value}")
    if before.releaser_holds != after.releaser_holds:
        changes.append(f"releaser {'holds' if after.releaser_holds else 'no longer holds'}")
    if before.postcondition_holds != after.postcondition_holds:
        changes.append(f"postcondition {'holds' if after.postcondition_holds else 'false'}")
    if before.held != after.held:
        changes.append("holds " + (", ".join(after.held) or "nothing"))
    if after.failure and before.failure != after.failure:
        changes.append(f"failed: {after.failure}")
    return changes

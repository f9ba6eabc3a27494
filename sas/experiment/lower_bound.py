"""A lower bound on the execution time of a run, from its task graph and measured durations.

No schedule of a task can beat either of two limits (the paper's dual-arm discussion, Sec. IV):

* **the longest dependency chain.** A subtask cannot start before the subtasks that make its
  releasers true have finished: ``add(A,cheese)`` waits for ``tomato.used``, so the tomato's
  take and pour, then the cheese's take and pour come one after the other whatever the number of
  arms. The chain is the heaviest path, in measured durations, through the graph whose edges go
  from a subtask to every subtask whose releaser (or an ancestor's) reads a fact the first one's
  postcondition makes true. Every subtask that ran is work of this run, so a path may end at
  any of them (the last bottle's put-back, which the pizza's postcondition needs, ends it).
* **the total time a shared object must be held.** Behaviours holding the same object are
  mutually exclusive (contention), so the time they hold it adds up; with the pizza in every pour
  this is the pizza's total hold time. The bound takes the object held longest.

Two kinds of sharing order the jobs (the root's steps, ``add(left,tomato)``) further: a fact true
at the start that one job's subtask reads and another's makes again (a *capacity*, like
``left.hand.free``), and an object held by the subtasks of several jobs (the pizza). The chain is
the critical path of the best order of both (:mod:`sas.schedule.critical_path`), so it is the
best makespan any schedule of the measured work can reach.

The *unit* of the chain is the subtask a learned segment belongs to (its WM parent); a leaf that
is not a learned segment is its own unit. A unit's duration is the sum of the durations of its
behaviours as they ran (waiting between them is the schedule's, not the task's).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from sas.schedule.critical_path import Chain, Unit, critical_path


@dataclass(frozen=True)
class TaskNode:
    """A WM node as the bound needs it: parent, facts its releaser reads, facts its
    postcondition makes true (ground dotted atoms)."""

    node_id: int
    task: str
    parent: int | None
    reads: frozenset[str]
    makes: frozenset[str]


@dataclass(frozen=True)
class Span:
    """One behaviour as it ran: WM node, task, start and end (s), whether it is a learned
    segment, and the objects it held."""

    node_id: int
    task: str
    start_s: float
    end_s: float
    segment: bool
    objects: tuple[str, ...]


@dataclass(frozen=True)
class LowerBound:
    """The two limits (s), the subtasks of the longest chain in order, and the object held
    longest."""

    chain_s: float
    chain: tuple[str, ...]
    hold_s: float
    held_object: str | None

    @property
    def bound_s(self) -> float:
        """The lower bound: the larger of the two limits."""
        return max(self.chain_s, self.hold_s)


def lower_bound(
    nodes: Mapping[int, TaskNode],
    spans: Sequence[Span],
    root_id: int,
    initial_facts: frozenset[str],
) -> LowerBound:
    """The lower bound of one run (see the module docstring). ``nodes`` must hold every node
    the spans and their ancestors name; ``root_id`` is the run's root task node."""
    durations: dict[int, float] = {}
    holding: dict[int, set[str]] = {}
    for span in spans:
        unit = _unit(nodes, span)
        durations[unit] = durations.get(unit, 0.0) + (span.end_s - span.start_s)
        holding.setdefault(unit, set()).update(span.objects)
    units = [
        Unit(
            unit,
            nodes[unit].task,
            _job(nodes, unit, root_id),
            durations[unit],
            _needs(nodes, unit),
            nodes[unit].makes,
            frozenset(holding[unit]),
        )
        for unit in sorted(durations)
    ]
    best = critical_path(units, initial_facts) or Chain(0.0, ())
    held: dict[str, float] = {}
    for span in spans:
        for name in span.objects:
            held[name] = held.get(name, 0.0) + (span.end_s - span.start_s)
    held_object = max(held, key=lambda name: (held[name], name), default=None)
    return LowerBound(
        best.length,
        tuple(nodes[unit].task for unit in best.units),
        held[held_object] if held_object is not None else 0.0,
        held_object,
    )


def _job(nodes: Mapping[int, TaskNode], unit: int, root_id: int) -> int:
    """The root's step above ``unit`` (the unit itself if it is one)."""
    current = unit
    while nodes[current].parent not in (None, root_id) and nodes[current].parent in nodes:
        parent = nodes[current].parent
        assert parent is not None
        current = parent
    return current


def _unit(nodes: Mapping[int, TaskNode], span: Span) -> int:
    parent = nodes[span.node_id].parent
    return parent if span.segment and parent is not None else span.node_id


def _needs(nodes: Mapping[int, TaskNode], unit: int) -> frozenset[str]:
    """Facts read by the releasers of ``unit`` and of all its ancestors."""
    found: set[str] = set()
    current: int | None = unit
    while current is not None and current in nodes:
        found |= nodes[current].reads
        current = nodes[current].parent
    return frozenset(found)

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

Two kinds of sharing order the jobs (the root's steps, ``add(left,tomato)``) further, in
some order that the schedule picks:

* a fact true at the start that a subtask reads and another makes is a *capacity* handed on
  from job to job: ``left.hand.free`` is read by every take of the left arm and made again by
  its put-back, so the left arm's jobs come one after another;
* an object held by the subtasks of several jobs (the pizza, by every pour) is held by one job
  at a time, so those subtasks come one after another too.

Each order adds edges from a job's subtasks that give the capacity back (the put-back; for an
object: its holders) to the next job's subtasks that take it (the take; its holders). Every
schedule follows one order of each, so it takes at least the heaviest path of that order: the
chain is that of the order with the lightest one (orders whose edges close a cycle cannot
happen and are skipped). With more than ``MAX_ORDERS`` orders the objects, then the
capacities, are left out (a weaker bound, still a bound).

The *unit* of the chain is the subtask a learned segment belongs to (its WM parent); a leaf that
is not a learned segment is its own unit. A unit's duration is the sum of the durations of its
behaviours as they ran (waiting between them is the schedule's, not the task's).
"""

from __future__ import annotations

import graphlib
import itertools
import math
from collections.abc import Mapping, Sequence
from collections.abc import Set as AbstractSet
from dataclasses import dataclass

#: At most this many orders are tried (one arm doing the pizza's 4 jobs: 4! hands x 4! pizza).
MAX_ORDERS = 5040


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
    units = sorted(durations)
    holders = {unit: frozenset(holding[unit]) for unit in units}
    jobs = {unit: _job(nodes, unit, root_id) for unit in units}
    needs = {unit: _needs(nodes, unit) for unit in units}
    makes = {unit: nodes[unit].makes for unit in units}
    after = {
        unit: {
            other
            for other in units
            if other != unit and makes[other] & (needs[unit] - initial_facts)
        }
        for unit in units
    }
    facts_acyclic = _acyclic(after)
    best: tuple[float, tuple[int, ...]] | None = None
    for extra in _orders(units, jobs, needs, makes, holders, initial_facts):
        path = _heaviest_path(units, durations, after, extra, facts_acyclic)
        if path is not None and (best is None or path[0] < best[0]):
            best = path
    chain_s, chain = best if best is not None else (0.0, ())
    held: dict[str, float] = {}
    for span in spans:
        for name in span.objects:
            held[name] = held.get(name, 0.0) + (span.end_s - span.start_s)
    held_object = max(held, key=lambda name: (held[name], name), default=None)
    return LowerBound(
        chain_s,
        tuple(nodes[unit].task for unit in chain),
        held[held_object] if held_object is not None else 0.0,
        held_object,
    )


Edges = dict[int, set[int]]


#: One job's part in a sharing: the subtasks that take it and those that give it back.
Part = tuple[list[int], list[int]]


def _orders(
    units: Sequence[int],
    jobs: Mapping[int, int],
    needs: Mapping[int, frozenset[str]],
    makes: Mapping[int, frozenset[str]],
    holders: Mapping[int, frozenset[str]],
    initial_facts: frozenset[str],
) -> list[Edges]:
    """Extra edges for every order of the jobs (unit -> its job) in each sharing (module
    docstring)."""
    capacities: list[list[Part]] = []
    for fact in sorted(initial_facts):
        parts = _parts(
            units,
            jobs,
            {u for u in units if fact in needs[u]},
            {u for u in units if fact in makes[u]},
        )
        if len(parts) > 1 and any(givers for _, givers in parts):
            capacities.append(parts)
    objects: list[list[Part]] = []
    for name in sorted({o for unit in units for o in holders[unit]}):
        parts = _parts(units, jobs, held := {u for u in units if name in holders[u]}, held)
        if len(parts) > 1:
            objects.append(parts)
    sharings = capacities + objects
    for fewer in (capacities, []):
        if math.prod(math.factorial(len(parts)) for parts in sharings) <= MAX_ORDERS:
            break
        sharings = fewer
    orders: list[Edges] = []
    for choice in itertools.product(*(itertools.permutations(parts) for parts in sharings)):
        extra: Edges = {}
        for order in choice:
            for (_, givers), (takers, _) in itertools.pairwise(order):
                for taker in takers:
                    extra.setdefault(taker, set()).update(givers)
        orders.append(extra)
    return orders


def _parts(
    units: Sequence[int],
    jobs: Mapping[int, int],
    takers_of: AbstractSet[int],
    givers_of: AbstractSet[int],
) -> list[Part]:
    """Per job, its units that take and that give back one shared thing; jobs without a taker
    do not share it."""
    parts: dict[int, Part] = {}
    for unit in units:
        takers, givers = parts.setdefault(jobs[unit], ([], []))
        if unit in takers_of:
            takers.append(unit)
        if unit in givers_of:
            givers.append(unit)
    return [part for part in parts.values() if part[0]]


def _heaviest_path(
    units: Sequence[int],
    durations: Mapping[int, float],
    after: Edges,
    extra: Edges,
    facts_acyclic: bool,
) -> tuple[float, tuple[int, ...]] | None:
    """The heaviest path through the units (ending anywhere), or None if an order's ``extra``
    edges close a cycle (the order cannot happen). A cycle of facts alone (``after``, steps
    waiting on each other: ``facts_acyclic`` false) is cut where it closes."""
    edges = {unit: after[unit] | extra.get(unit, set()) for unit in units}
    if extra and facts_acyclic and not _acyclic(edges):
        return None
    finish: dict[int, tuple[float, tuple[int, ...]]] = {}

    def heaviest(unit: int, visiting: frozenset[int]) -> tuple[float, tuple[int, ...]]:
        if unit in finish:
            return finish[unit]
        before = [heaviest(o, visiting | {unit}) for o in sorted(edges[unit]) if o not in visiting]
        weight, path = max(before, default=(0.0, ()))
        finish[unit] = (weight + durations[unit], (*path, unit))
        return finish[unit]

    return max((heaviest(unit, frozenset()) for unit in units), default=(0.0, ()))


def _acyclic(edges: Edges) -> bool:
    try:
        tuple(graphlib.TopologicalSorter(edges).static_order())
    except graphlib.CycleError:
        return False
    return True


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

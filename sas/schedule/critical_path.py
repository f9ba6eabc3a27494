"""The critical path of the best schedule order of a set of units of work.

A *unit* is a subtask with a duration, the facts its releaser (or an ancestor's) reads, the facts
its postcondition makes true, the objects it holds, and its *job*: the root's step it belongs to
(``add(left,tomato)``). A unit cannot start before the units that make the facts it reads have
finished, so any schedule takes at least the heaviest path through that graph (a path may end at
any unit).

Two kinds of sharing order the jobs further, in some order that a schedule picks:

* a fact that units of several jobs read and make again is a *capacity* handed on from job to
  job: ``left.hand.free`` is read by every take of the left arm and made again by its put-back,
  so the left arm's jobs come one after another (if the fact is false now, the job holding it,
  the one whose put-back is still to come, hands it on first);
* an object held by the units of several jobs (the pizza, by every pour) is held by one job at a
  time, so those units come one after another too.

Each order adds edges from a job's units that give the capacity back (the put-back; for an
object: its holders) to the next job's units that take it (the take; its holders). Every schedule
follows one order of each, so it takes at least the heaviest path of that order: the critical
path is that of the order with the lightest one (orders whose edges close a cycle cannot happen
and are skipped). With more than ``MAX_ORDERS`` orders the objects, then the capacities, are left
out: a weaker bound, still a bound, but an order that no longer tells the jobs apart (the
look-ahead then ties and leaves the object to contention). The chain names what was left out
(``Chain.left_out``) and a :class:`ScheduleDegraded` warning says so.

Two users: :mod:`sas.experiment.lower_bound` (measured durations of a finished run: the lower
bound of Table I) and :mod:`sas.executive.lookahead` (estimated durations of the rest of a
running task: which job a shared object should go to first).
"""

from __future__ import annotations

import graphlib
import itertools
import math
import warnings
from collections.abc import Mapping, Sequence
from collections.abc import Set as AbstractSet
from dataclasses import dataclass

#: At most this many orders are tried (7!). The pizza's are far fewer: one arm doing its 4 jobs
#: has 4! orders of its hand times 4! of the pizza (576); two arms with 2 jobs each 2! x 2! x 4!
#: (96). Eight jobs sharing one object (8! = 40320) already exceed it.
MAX_ORDERS = 5040


class ScheduleDegraded(UserWarning):
    """More than :data:`MAX_ORDERS` orders: some sharings were left out of the critical path."""


@dataclass(frozen=True)
class Unit:
    """One unit of work: id, task, job id, duration (s or any time unit), facts it needs and
    makes true (ground dotted atoms), objects it holds."""

    id: int
    task: str
    job: int
    duration: float
    needs: frozenset[str]
    makes: frozenset[str]
    holds: frozenset[str]


@dataclass(frozen=True)
class Chain:
    """A critical path: its length and its units' ids in order."""

    length: float
    units: tuple[int, ...]
    left_out: tuple[str, ...] = ()


def critical_path(
    units: Sequence[Unit],
    true_facts: AbstractSet[str],
    first: Mapping[str, int] | None = None,
) -> Chain | None:
    """The critical path of the best order (module docstring) of ``units``, given the facts
    true now. ``first`` (object -> job) keeps only the orders in which that job holds the object
    before every other job; ``None`` if no such order can happen."""
    by_id = {unit.id: unit for unit in units}
    ids = sorted(by_id)
    capacities = _capacities(ids, by_id, true_facts)
    handed_on = true_facts | {fact for fact, _, _ in capacities}
    after: Edges = {
        i: {o for o in ids if o != i and by_id[o].makes & (by_id[i].needs - handed_on)} for i in ids
    }
    facts_acyclic = _acyclic(after)
    best: Chain | None = None
    orders, left_out = _orders(ids, by_id, capacities, first or {})
    if left_out:
        warnings.warn(
            f"critical path: more than {MAX_ORDERS} orders, so the sharing of "
            f"{', '.join(left_out)} is left out (a weaker estimate that may not tell jobs apart)",
            ScheduleDegraded,
            stacklevel=2,
        )
    for extra in orders:
        path = _heaviest_path(ids, by_id, after, extra, facts_acyclic)
        if path is not None and (best is None or path.length < best.length):
            best = Chain(path.length, path.units, left_out)
    return best


Edges = dict[int, set[int]]


@dataclass(frozen=True)
class _Part:
    """One job's part in a sharing: its units that take the shared thing and that give it
    back."""

    job: int
    takers: tuple[int, ...]
    givers: tuple[int, ...]


#: A sharing: the fact or object shared, the parts that must come first (in this order: a job
#: holding a capacity now), and the parts whose order a schedule picks.
Sharing = tuple[str, tuple[_Part, ...], tuple[_Part, ...]]


def _capacities(
    ids: Sequence[int], by_id: Mapping[int, Unit], true_facts: AbstractSet[str]
) -> list[Sharing]:
    """The capacities among the units: a fact true now that units of several jobs read and some
    unit makes again; or a fact false now that units of several jobs make and some unit reads, as
    ``left.hand.free`` while the left hand holds a bottle: the job holding it now gives it
    back first."""
    found: list[Sharing] = []
    needed = {fact for i in ids for fact in by_id[i].needs}
    made = {fact for i in ids for fact in by_id[i].makes}
    for fact in sorted(needed & made):
        parts = _parts(
            ids,
            by_id,
            {i for i in ids if fact in by_id[i].needs},
            {i for i in ids if fact in by_id[i].makes},
        )
        takers = tuple(part for part in parts if part.takers)
        if fact in true_facts:
            if len(takers) > 1:
                found.append((fact, (), takers))
        elif len({part.job for part in parts if part.givers}) > 1:
            holding = tuple(part for part in parts if not part.takers)
            found.append((fact, holding, takers))
    return found


def _orders(
    ids: Sequence[int],
    by_id: Mapping[int, Unit],
    capacities: list[Sharing],
    first: Mapping[str, int],
) -> tuple[list[Edges], tuple[str, ...]]:
    """Extra edges for every order of the jobs in each sharing (module docstring), and the
    sharings left out to stay within :data:`MAX_ORDERS`."""
    objects: list[Sharing] = []
    for name in sorted({o for i in ids for o in by_id[i].holds}):
        held = {i for i in ids if name in by_id[i].holds}
        parts = _parts(ids, by_id, held, held)
        if len(parts) > 1:
            objects.append((name, (), tuple(parts)))
    every = capacities + objects
    sharings = every
    for fewer in (capacities, []):
        if math.prod(math.factorial(len(parts)) for _, _, parts in sharings) <= MAX_ORDERS:
            break
        sharings = fewer
    kept = {name for name, _, _ in sharings}
    left_out = tuple(name for name, _, _ in every if name not in kept)
    choices = [
        [
            (*fixed, *order)
            for order in itertools.permutations(parts)
            if name not in first or (*fixed, *order)[0].job == first[name]
        ]
        for name, fixed, parts in sharings
    ]
    orders: list[Edges] = []
    for choice in itertools.product(*choices):
        extra: Edges = {}
        for order in choice:
            for before, next_part in itertools.pairwise(order):
                for taker in next_part.takers:
                    extra.setdefault(taker, set()).update(before.givers)
        orders.append(extra)
    return orders, left_out


def _parts(
    ids: Sequence[int],
    by_id: Mapping[int, Unit],
    takers_of: AbstractSet[int],
    givers_of: AbstractSet[int],
) -> list[_Part]:
    """Per job, its units that take and that give back one shared thing (jobs with neither
    left out)."""
    takers: dict[int, list[int]] = {}
    givers: dict[int, list[int]] = {}
    for i in ids:
        job = by_id[i].job
        takers.setdefault(job, [])
        givers.setdefault(job, [])
        if i in takers_of:
            takers[job].append(i)
        if i in givers_of:
            givers[job].append(i)
    return [
        _Part(job, tuple(takers[job]), tuple(givers[job]))
        for job in takers
        if takers[job] or givers[job]
    ]


def _heaviest_path(
    ids: Sequence[int],
    by_id: Mapping[int, Unit],
    after: Edges,
    extra: Edges,
    facts_acyclic: bool,
) -> Chain | None:
    """The heaviest path through the units (ending anywhere), or None if an order's ``extra``
    edges close a cycle (the order cannot happen). A cycle of facts alone (``after``, units
    waiting on each other: ``facts_acyclic`` false) is cut where it closes."""
    edges = {i: after[i] | extra.get(i, set()) for i in ids}
    if extra and facts_acyclic and not _acyclic(edges):
        return None
    finish: dict[int, tuple[float, tuple[int, ...]]] = {}

    def heaviest(i: int, visiting: frozenset[int]) -> tuple[float, tuple[int, ...]]:
        if i in finish:
            return finish[i]
        before = [heaviest(o, visiting | {i}) for o in sorted(edges[i]) if o not in visiting]
        weight, path = max(before, default=(0.0, ()))
        finish[i] = (weight + by_id[i].duration, (*path, i))
        return finish[i]

    length, path = max((heaviest(i, frozenset()) for i in ids), default=(0.0, ()))
    return Chain(length, path)


def _acyclic(edges: Edges) -> bool:
    try:
        tuple(graphlib.TopologicalSorter(edges).static_order())
    except graphlib.CycleError:
        return False
    return True

"""Promises of shared objects, and the look-ahead that decides them (sas's addition to contention).

Winner-takes-all gives a free object to the most emphasised behaviour that asks for it now. An
object that several jobs need in turn (the pizza, held by every pour) is different: the order of
its jobs shapes the whole task. With the tomato and the basil on the left and the oil and the
cheese on the right, the tomato's pour is ready first and would win the pizza; but then the
right arm, holding the oil, waits through the tomato's pour, pours, puts the oil back and only
then takes the cheese, which has been free to go since the tomato was poured. Pouring the oil
first lets the right arm put the oil back while the tomato is poured, so the cheese follows it at
once (measured in docs/execution.md). Neither proximity nor the awaited depth can see this:
it depends on which arm will do the cheese.

So an object named in a schema's ``uses`` is *promised* to one job (root step instance, such as
``add(right,oil)``) at a time, and the other arms' behaviours that need it wait:

* once a behaviour holding it starts, its job (if it names its arm) keeps the promise until the
  step that holds it (``subtask(right,pour,oil)``) retires: between the segments of a pour no
  other arm takes the pizza;
* when it is free, promised to nobody, and the jobs that need it next are engaged (started) on
  two or more arms, the look-ahead estimates the rest of the task with each of them first and
  promises it to the one with the shortest rest. On a tie, contention decides as before;
* all or none: the step that gets a promise gets every shared object it holds, and a job whose
  step needs a shared object promised to another job is no rival. Split promises would be
  hold-and-wait, and two steps each needing both of two objects would never start.

The rest of the task is the root's steps that have not retired, each done by its committed
instance, or else by one of its instances whose arm may work at its objects (a world that divides
the table among the arms says so with ``A.O.workable`` facts; without them every arm may), and
each instance's steps that have not retired. Each step counts one unit of time; a started one the
part of its behaviours still to run, with nothing left to wait for. A job's rest is the critical
path of the best order of the rest in which it holds the object first
(:func:`sas.schedule.critical_path`, the same model as the lower bound of Table I), over the
best choice of instances for the steps not committed yet. One arm never needs promises: its
jobs come one after another anyway.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import warnings
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from sas.language.ast import Const, Term
from sas.ltm import LTM, Method, term_str
from sas.schedule.critical_path import ScheduleDegraded, Unit, critical_path
from sas.wm.alive import Alive
from sas.wm.conditions import atoms, facts_made
from sas.wm.node import NodeKind, NodeState, WMNode
from sas.world.workable import workable_arms

#: Look-ahead lengths closer than this are a tie.
TIE = 1e-9

#: At most this many choices of instances for the steps not committed yet are tried (the pizza
#: with two arms: 2^4 = 16); beyond it a :class:`ScheduleDegraded` warning says so.
MAX_ASSIGNMENTS = 64

_ENDED = (NodeState.DONE, NodeState.FAILED)


@dataclass(frozen=True)
class Promise:
    """``obj`` is promised to the job ``job`` (WM node id, task ``task``) of ``arm`` until its
    step ``step`` retires; ``why`` says what gave it the promise."""

    obj: str
    job: int
    arm: str
    task: str
    step: str
    why: str


@dataclass(frozen=True)
class _Job:
    """An instance of a root step in the rest of the task: id (its WM node's, or negative if not
    allocated), node, task, arm, its steps not retired as units, and the facts its started steps
    read (taken by them now: a hand busy with a take is not free for another)."""

    id: int
    node: WMNode | None
    task: str
    arm: str | None
    units: tuple[Unit, ...]
    in_use: frozenset[str]

    def first_holding(self, obj: str) -> str | None:
        """The first of its steps that holds ``obj``, if any."""
        return next((u.task for u in self.units if obj in u.holds), None)


def shared_objects(ltm: LTM) -> frozenset[str]:
    """The objects named in the ``uses`` of some schema: those that get promised."""
    return frozenset(
        term.name
        for schema in ltm.schemas
        for term in schema.uses
        if isinstance(term, Const) and term.name in ltm.objects
    )


class Promises:
    """The promises of the shared objects of one run (see the module docstring)."""

    def __init__(self, alive: Alive, shared: frozenset[str]) -> None:
        self.alive = alive
        self.shared = shared
        self._promises: dict[str, Promise] = {}

    def current(self) -> Mapping[str, Promise]:
        """Object -> its promise, after dropping those whose step retired or whose job ended."""
        for obj, promise in list(self._promises.items()):
            if not self._standing(promise):
                del self._promises[obj]
        return dict(self._promises)

    def started(self, node_id: int, objects: Iterable[str]) -> None:
        """A behaviour holding ``objects`` started: its job keeps the shared ones until the
        step holding them retires."""
        promised = self.current()
        for obj in objects:
            if obj not in self.shared or obj in promised:
                continue
            found = self._job_and_step(node_id)
            arm = self.alive.ltm.arm_of(found[0].term) if found is not None else None
            if found is None or arm is None:
                continue  # a promise names the one arm whose behaviours may use the object
            job, step = found
            self._promises[obj] = Promise(
                obj, job.id, arm, job.task, step.task, f"its {step.task} has started"
            )

    def look_ahead(self, obj: str) -> Promise | None:
        """Promise free ``obj`` to the engaged job with the shortest rest of the task, if two
        or more arms' jobs need it next and one rest is the shortest (module docstring)."""
        promised = self.current()
        if obj in promised:
            return promised[obj]
        steps = self._steps()
        rivals = [
            job
            for job in (options[0] for options in steps if len(options) == 1)
            if job.node is not None
            and job.node.engaged
            and job.arm
            and job.first_holding(obj)
            and self._may_hold_all(job, obj, promised)
        ]
        if len({job.arm for job in rivals}) < 2:
            return None
        facts = frozenset(self.alive.facts) - frozenset(
            fact for options in steps for job in options for fact in job.in_use
        )
        choices = math.prod(len(options) for options in steps)
        if choices > MAX_ASSIGNMENTS:
            warnings.warn(
                f"look-ahead for {obj}: {choices} choices of instances, only the first "
                f"{MAX_ASSIGNMENTS} are tried (the estimate may miss the best one)",
                ScheduleDegraded,
                stacklevel=2,
            )
        assignments = list(itertools.islice(itertools.product(*steps), MAX_ASSIGNMENTS))
        rests: list[tuple[float, _Job]] = []
        for job in rivals:
            lengths = [
                chain.length
                for jobs in assignments
                if (chain := critical_path(_numbered(jobs), facts, first={obj: job.id}))
            ]
            if lengths:
                rests.append((min(lengths), job))
        rests.sort(key=lambda r: r[0])
        if not rests or (len(rests) > 1 and rests[1][0] - rests[0][0] <= TIE):
            return None
        length, best = rests[0]
        others = ", ".join(
            f"{rest:.1f} with {job.arm}: {job.task} first" for rest, job in rests[1:]
        )
        why = f"look-ahead: the rest takes {length:.1f} steps with it first, {others}"
        step = best.first_holding(obj)
        assert step is not None
        promise = Promise(obj, best.id, best.arm or "", best.task, step, why)
        for other in sorted(self._shared_of(best, step) - {obj}):
            self._promises[other] = dataclasses.replace(
                promise, obj=other, why=f"{why} (its {step} needs {obj} and {other})"
            )
        self._promises[obj] = promise
        return promise

    def _shared_of(self, job: _Job, step: str) -> frozenset[str]:
        """The shared objects that ``job``'s step ``step`` holds."""
        return next((u.holds & self.shared for u in job.units if u.task == step), frozenset())

    def _may_hold_all(self, job: _Job, obj: str, promised: Mapping[str, Promise]) -> bool:
        """Whether none of the other shared objects that ``job``'s first step holding ``obj``
        needs is promised to another job: a promise gives a step all its shared objects or
        none, so no job waits for one while keeping another (no hold-and-wait)."""
        step = job.first_holding(obj)
        assert step is not None
        return all(
            promised[other].job == job.id
            for other in self._shared_of(job, step) - {obj}
            if other in promised
        )

    # ------------------------------------------------------------------ the rest of the task

    def _standing(self, promise: Promise) -> bool:
        wm = self.alive.wm
        if promise.job not in wm:
            return False
        job = wm[promise.job]
        if job.state in _ENDED:
            return False
        return not job.expanded or any(wm[c].task == promise.step for c in job.children)

    def _job_and_step(self, node_id: int) -> tuple[WMNode, WMNode] | None:
        """The root step instance above a behaviour, and its step the behaviour is part of."""
        wm, root = self.alive.wm, self.alive.root_task
        path = [wm[node_id], *wm.ancestors(node_id)]
        for below, node in itertools.pairwise(path):
            parent = wm[node.parent] if node.parent is not None else None
            if node.kind is NodeKind.GROUP or parent is None:
                continue
            if node.parent == root or (parent.kind is NodeKind.GROUP and parent.parent == root):
                return node, below
        return None

    def _steps(self) -> list[list[_Job]]:
        """Per root step not retired, the instances that may do it: its committed one, or each
        one whose arm may work at its objects."""
        alive = self.alive
        wm, root = alive.wm, alive.root_task
        if root is None or root not in wm:
            return []
        steps: list[list[_Job]] = []
        unallocated = itertools.count(-1, -1)
        for step_id in wm[root].children:
            step = wm[step_id]
            if step.state in _ENDED:
                continue
            needs = frozenset(atoms(step.releaser))
            if step.kind is not NodeKind.GROUP or step.id in alive.committed:
                node = wm[alive.committed.get(step.id, step.id)]
                steps.append([self._job(node.id, node, node.term, alive.method(node.id), needs)])
                continue
            options: list[tuple[Term, Method | None, WMNode | None]]
            if step.expanded:
                options = [(wm[m].term, alive.method(m), wm[m]) for m in step.children]
            else:
                options = [(t, m, None) for t, m in alive.pending_alternatives(step.id)]
            jobs = [
                self._job(node.id if node else next(unallocated), node, term, method, needs)
                for term, method, node in options
                if self._may_work(term)
            ]
            if jobs:
                steps.append(jobs)
        return steps

    def _may_work(self, term: Term) -> bool:
        """Whether the arm of an instance may work at its objects, as the world tells
        (:mod:`sas.world.workable`)."""
        ltm, facts = self.alive.ltm, self.alive.facts
        arm = ltm.arm_of(term)
        return arm is None or all(
            arm in workable_arms(facts, obj, self.alive.arms) for obj in ltm.objects_of(term)
        )

    def _job(
        self,
        job_id: int,
        node: WMNode | None,
        term: Term,
        method: Method | None,
        needs: frozenset[str],
    ) -> _Job:
        """An instance with its steps not retired, as units (ids numbered later)."""
        ltm, wm = self.alive.ltm, self.alive.wm
        engaged = node is not None and node.engaged
        present: dict[str, WMNode] | None = None
        if node is not None and node.expanded:
            present = {wm[c].task: wm[c] for c in node.children}
        units: list[Unit] = []
        in_use: set[str] = set()
        for item in method.body if method is not None else ():
            task = term_str(item.task)
            step = present.get(task) if present is not None else None
            if present is not None and step is None:
                continue  # retired
            reads = frozenset(atoms(item.releaser)) | (frozenset() if engaged else needs)
            if step is not None and step.engaged:
                in_use |= reads
                reads = frozenset()
            units.append(
                Unit(
                    0,
                    task,
                    job_id,
                    self._left(step) if step is not None else 1.0,
                    reads,
                    facts_made(m.postcondition for m in ltm.methods(item.task)),
                    frozenset(ltm.objects_of(item.task)),
                )
            )
        task = node.task if node is not None else term_str(term)
        return _Job(job_id, node, task, ltm.arm_of(term), tuple(units), frozenset(in_use))

    def _left(self, node: WMNode) -> float:
        """The part of a step still to run: 1 if it has not started, else its behaviours not
        done (the running one half) over all of them."""
        if not node.engaged:
            return 1.0
        method = self.alive.method(node.id)
        if node.kind is NodeKind.BEHAVIOUR or method is None or not method.body:
            return 0.5
        children = [self.alive.wm[c] for c in node.children]
        running = any(c.engaged or c.holding for c in children)
        return max(len(children) - 0.5 * running, 0.5) / len(method.body)


def _numbered(jobs: Iterable[_Job]) -> list[Unit]:
    """The units of one choice of instances, numbered."""
    units = [unit for job in jobs for unit in job.units]
    return [dataclasses.replace(unit, id=k) for k, unit in enumerate(units)]

"""``alive``: the special behaviour keeping the working memory in step with the LTM and world.

Paper Sec. II-B: alive "continuously updates the WM by allocating and deallocating hierarchical
tasks/behaviours according to their denotations in the LTM". Here, every cycle:

* **Allocation is lazy.** The root task is allocated at start; an abstract node's children (its
  method's body items, each with its releaser) are allocated the first time the node is
  enabled. A task whose arm variable is unbound gets one instance per arm, and a task matched by
  several methods one instance per method; such instances are siblings under an *alternatives
  group* node and compete.
* **Enabling.** A node is enabled when its parent is enabled (or is ``alive``) and its releaser
  holds, or it is *engaged* (a behaviour below it has started: once started, a task no longer
  needs its releaser, so taking a bottle does not disable the pour that needs the hand busy).
* **Instance commitment.** Once any behaviour under one instance of a group has started, the
  other instances of that group are suppressed (not enabled) until it retires or fails; if it
  fails they become eligible again. Otherwise, between two segments of a take, the other arm
  could snatch the object.
* **Retirement.** An enabled node whose postcondition holds is retired (DONE) and deallocated
  with its subtree; running behaviours in it are stopped and every resource it held is freed.
  A group retires with its first member. Retired tasks feed ``done(Task)`` conditions.
* **Failure.** A behaviour fails when its world reports FAILURE, when its arm is not available,
  or when it ended ``max_attempts`` times without its postcondition. Failure climbs to the
  nearest alternatives group (whose other instances then compete again), or to the root task,
  which fails the run. With ``keep_going`` the root task does not fail: its failed children are
  listed in :attr:`Alive.abandoned` and the rest goes on where releasers allow.
* **Restart on lost context.** When a fact that a retired step of a task made true is lost (a
  bottle slips from the hand after its take) while a step of that task still waiting or failing
  reads it in its releaser, the task restarts from its first step: its subtree is deallocated
  and re-expanded, and its instance commitment released, so either arm may take the object again
  from where it now lies. So does a task all of whose steps retired while its postcondition
  does not hold (a pour that poured nothing). At most ``max_restarts`` times per task; then the
  task fails with the reason.

Conditions are re-evaluated incrementally: only nodes that read a changed fact, nodes that read
``done(...)`` after a retirement, and nodes whose parent changed state.
"""

from __future__ import annotations

import enum
import heapq
from collections import defaultdict
from collections.abc import Iterable
from dataclasses import dataclass, field

from sas.attention.config import AttentionConfig
from sas.attention.magnitude import magnitude
from sas.contention.resources import Resource
from sas.language.ast import Compound, Condition, Const, Term, TrueCond, Var
from sas.language.printer import condition_str
from sas.ltm import LTM, Method, substitute, term_str
from sas.ltm.unify import variables
from sas.wm.awaited import Step, awaited_depths
from sas.wm.conditions import atoms, holds, reads_done
from sas.wm.node import NodeKind, NodeState, WMNode
from sas.wm.table import NONE
from sas.wm.tree import ROOT, WorkingMemory
from sas.world.protocol import BehaviourSpec, BehaviourStatus


class RunOutcome(enum.Enum):
    """Where the root task stands."""

    RUNNING = "running"
    DONE = "done"
    FAILED = "failed"


@dataclass
class AliveEvents:
    """What alive did since the events were last taken (one executive cycle)."""

    allocated: list[tuple[int, int | None, NodeKind, str]] = field(default_factory=list)
    deallocated: list[int] = field(default_factory=list)
    retired: list[tuple[int, str, Condition | None]] = field(default_factory=list)
    failed: list[tuple[int, str, str]] = field(default_factory=list)
    stop: list[tuple[int, str, str]] = field(default_factory=list)


Candidates = list[tuple[Term, Method | None]]

#: States of a node whose children may be enabled (``alive`` itself is RUNNING).
_ACTIVE = frozenset((NodeState.ENABLED, NodeState.RUNNING))
#: States after which a node is never evaluated again.
_ENDED = frozenset((NodeState.DONE, NodeState.FAILED))


class Alive:
    """Allocation, enabling, retirement and failure of WM nodes (see the module docstring)."""

    def __init__(
        self,
        wm: WorkingMemory,
        ltm: LTM,
        arms: tuple[str, ...],
        attention: AttentionConfig,
        max_attempts: int = 3,
        max_restarts: int = 2,
        keep_going: bool = False,
    ) -> None:
        self.wm = wm
        self.ltm = ltm
        self.arms = arms
        self.attention = attention
        self.max_attempts = max_attempts
        self.max_restarts = max_restarts
        self.keep_going = keep_going
        #: Failed children of the root task, with ``keep_going``: (node id, task, reason).
        self.abandoned: list[tuple[int, str, str]] = []
        #: Tasks restarted after a lost context: (node id, task, what was lost).
        self.restarted: list[tuple[int, str, str]] = []
        #: Task id -> (step, postcondition, facts it made true) of its retired steps, to notice
        #: a lost context.
        self._achieved: dict[int, list[tuple[str, Condition, frozenset[str]]]] = {}
        self._achieved_readers: defaultdict[str, set[int]] = defaultdict(set)
        self._lost_check: set[int] = set()
        self._restarts: dict[int, int] = {}
        self.objects: tuple[str, ...] = ltm.objects
        self._object_index = {name: i for i, name in enumerate(self.objects)}
        self._arm_index = {name: i for i, name in enumerate(arms)}
        self.facts: set[str] = set()
        self.retired: dict[str, Term] = {}
        self.outcome = RunOutcome.RUNNING
        self.root_task: int | None = None
        #: Group id -> the member whose subtree has started (instance commitment).
        self.committed: dict[int, int] = {}
        #: Node id -> ids of its group ancestors (itself included if it is a group member).
        self.group_path: dict[int, tuple[int, ...]] = {}
        self.cues: dict[str, float] = {}
        self.magnitudes_stale = True
        self.events = AliveEvents()
        self._readers: defaultdict[str, set[int]] = defaultdict(set)
        self._done_readers: set[int] = set()
        self._methods: dict[int, Method | None] = {}
        self._alternatives: dict[int, Candidates] = {}
        self._heap: list[tuple[int, int]] = []
        self._queued: set[int] = set()

    # ------------------------------------------------------------------------ inputs

    def allocate_root(self, task: Term) -> None:
        """Allocate the root task under ``alive`` (its releaser is ``true``)."""
        self.root_task = self._allocate(ROOT, task, TrueCond(), self._instances(task))

    def apply_facts(self, added: Iterable[str], removed: Iterable[str]) -> None:
        """Take in changed facts; nodes that read them are re-evaluated by :meth:`settle`."""
        for fact in added:
            self.facts.add(fact)
            self._touch(self._readers.get(fact, ()))
        for fact in removed:
            self.facts.discard(fact)
            self._touch(self._readers.get(fact, ()))
            self._lost_check.update(self._achieved_readers.get(fact, ()))

    def started(self, node_id: int) -> None:
        """Behaviour ``node_id`` started on its arm: it and its ancestors are engaged."""
        node = self.wm[node_id]
        node.holding = True
        node.state = NodeState.RUNNING
        self.wm.table.running[node.slot] = True
        self.wm.table.candidate[node.slot] = False
        current: WMNode | None = node
        while current is not None and current.kind is not NodeKind.ROOT:
            if not current.engaged:
                current.engaged = True
                self.magnitudes_stale = True
            if current.state is NodeState.ENABLED:
                current.state = NodeState.RUNNING
            if current.group is not None and current.group not in self.committed:
                self.committed[current.group] = current.id
                self._touch(self.wm[current.group].children)
            current = self.wm[current.parent] if current.parent is not None else None

    def ended(self, node_id: int, status: BehaviourStatus, reason: str) -> None:
        """The world reports that behaviour ``node_id`` ended with SUCCESS or FAILURE."""
        node = self.wm[node_id]
        self._release(node)
        if status is BehaviourStatus.FAILURE:
            self._fail(node, reason or "the world reported failure")
            return
        node.attempts += 1
        if node.postcondition is None or holds(node.postcondition, self.facts, self.retired):
            self._retire(node)
        elif node.attempts >= self.max_attempts:
            self._fail(
                node,
                f"ended {node.attempts} times without its postcondition "
                f"{condition_str(node.postcondition)}",
            )
        else:
            node.state = NodeState.ENABLED
            self._touch((node.id,))

    def preempted(self, node_id: int) -> None:
        """Behaviour ``node_id`` was stopped to make way for a stronger one: it competes again."""
        node = self.wm[node_id]
        self._release(node)
        node.state = NodeState.ENABLED
        self._touch((node.id,))

    def cue(self, task: str, factor: float) -> None:
        """Raise the magnitude of every node of ``task``, now and when allocated later."""
        self.cues[task] = self.cues.get(task, 1.0) * factor
        for record in self.wm.records():
            if record.task == task:
                record.cue *= factor
        self.magnitudes_stale = True

    def cue_node(self, node_id: int, factor: float) -> None:
        """Raise the magnitude of one node (and so of its subtree)."""
        self.wm[node_id].cue *= factor
        self.magnitudes_stale = True

    def take_events(self) -> AliveEvents:
        """The events since the last call."""
        events, self.events = self.events, AliveEvents()
        return events

    # ------------------------------------------------------------------------- settling

    def settle(self) -> None:
        """Re-evaluate touched nodes, parents first, until nothing changes."""
        self._restart_lost()
        heap, queued, records = self._heap, self._queued, self.wm.record_map
        while heap:
            _, node_id = heapq.heappop(heap)
            queued.discard(node_id)
            node = records.get(node_id)
            if node is not None:
                self._evaluate(node)

    def refresh_magnitudes(self) -> None:
        """μ(n) = μ(parent) · w(schema) · c(n) · a(n) · gain(engaged), top-down over the WM."""
        if not self.magnitudes_stale:
            return
        wm = self.wm
        table = wm.table
        for node_id in wm.preorder():
            node = wm[node_id]
            if node.parent is None:
                node.magnitude = self.attention.root_magnitude
            else:
                node.magnitude = magnitude(
                    wm[node.parent].magnitude,
                    node.weight,
                    node.cue,
                    node.awaited,
                    node.engaged,
                    self.attention,
                )
            if node.slot != NONE:
                table.magnitude[node.slot] = node.magnitude
        self.magnitudes_stale = False

    def method(self, node_id: int) -> Method | None:
        """The method a task node was allocated with (``None`` for primitives and groups)."""
        return self._methods.get(node_id)

    def pending_alternatives(self, group_id: int) -> Candidates:
        """The instances of a group that is not expanded yet (empty once it is)."""
        return list(self._alternatives.get(group_id, ()))

    def open_choices(self, node_id: int) -> tuple[int, ...]:
        """Groups above ``node_id`` with no committed instance: each is a one-winner choice."""
        return tuple(g for g in self.group_path.get(node_id, ()) if g not in self.committed)

    def _touch(self, node_ids: Iterable[int]) -> None:
        heap, queued, records = self._heap, self._queued, self.wm.record_map
        for node_id in node_ids:
            if node_id not in queued:
                node = records.get(node_id)
                if node is not None:
                    queued.add(node_id)
                    heapq.heappush(heap, (node.depth, node_id))

    def _evaluate(self, node: WMNode) -> None:
        if node.state in _ENDED:
            return
        if node.failure:
            self._fail(node, node.failure)
            return
        parent = self.wm.record_map[node.parent] if node.parent is not None else None
        parent_active = parent is None or parent.state in _ACTIVE
        facts, retired = self.facts, self.retired
        node.releaser_holds = node.releaser_test(facts, retired)
        test = node.postcondition_test
        node.postcondition_holds = test is not None and test(facts, retired)
        suppressed = node.group is not None and self.committed.get(node.group, node.id) != node.id
        active = parent_active and (node.releaser_holds or node.engaged) and not suppressed
        if active and node.postcondition_holds:
            self._retire(node)
            return
        if not active:
            state = NodeState.ALLOCATED
        elif node.kind is NodeKind.BEHAVIOUR:
            state = NodeState.RUNNING if node.holding else NodeState.ENABLED
        else:
            state = NodeState.RUNNING if node.engaged else NodeState.ENABLED
        changed = state is not node.state
        node.state = state
        if node.slot != NONE:
            self.wm.table.candidate[node.slot] = state is NodeState.ENABLED
        if active and not node.expanded and node.kind in (NodeKind.TASK, NodeKind.GROUP):
            self._expand(node)
        elif changed:
            self._touch(node.children)

    # ----------------------------------------------------------------------- allocation

    def _allocate(
        self, parent: int, task: Term, releaser: Condition, candidates: Candidates
    ) -> int:
        if len(candidates) == 1:
            term, method = candidates[0]
            return self._make(parent, term, method, releaser, None).id
        group = self.wm.add(NodeKind.GROUP, task, parent, releaser, None, {})
        self._register(group)
        if not candidates:
            arms = ", ".join(self.arms) or "none"
            group.failure = f"no schema or primitive for {group.task} (arms: {arms})"
        else:
            self._alternatives[group.id] = candidates
        return group.id

    def _instances(self, task: Term) -> Candidates:
        arm_variable = self._arm_variable(task)
        if arm_variable is None:
            terms = [task]
        else:
            terms = [substitute(task, {arm_variable: Const(arm)}) for arm in self.arms]
        found: Candidates = []
        for term in terms:
            methods = self.ltm.methods(term)
            if methods:
                found.extend((method.head, method) for method in methods)
                continue
            primitive = self.ltm.primitive(term)
            if primitive is not None:
                found.append((primitive.task, None))
        return found

    def _arm_variable(self, task: Term) -> str | None:
        if not self.arms:
            return None
        seen: list[str] = []
        for var in variables(task):
            if var.name in seen or var.name == "_":
                continue
            seen.append(var.name)
            if all(
                self.ltm.arm_of(substitute(task, {var.name: Const(arm)})) == arm
                for arm in self.arms
            ):
                return var.name
        return None

    def _make(
        self,
        parent: int,
        term: Term,
        method: Method | None,
        releaser: Condition,
        group: int | None,
    ) -> WMNode:
        concrete = self.ltm.is_concrete(term)
        kind = NodeKind.BEHAVIOUR if concrete else NodeKind.TASK
        postcondition = method.postcondition if method is not None else None
        bindings = method.bindings if method is not None else {}
        node = self.wm.add(kind, term, parent, releaser, postcondition, bindings, group)
        self._methods[node.id] = method
        self._register(node)
        if concrete:
            self._make_behaviour(node, method)
        return node

    def _register(self, node: WMNode) -> None:
        parent_path = self.group_path.get(node.parent, ()) if node.parent is not None else ()
        self.group_path[node.id] = (
            (*parent_path, node.group) if node.group is not None else parent_path
        )
        functor = node.term.functor if isinstance(node.term, Compound) else node.task
        node.weight = self.attention.weight(node.task, functor)
        node.cue = self.cues.get(node.task, 1.0)
        for condition in (node.releaser, node.postcondition):
            if condition is None:
                continue
            for atom in atoms(condition):
                self._readers[atom].add(node.id)
            if reads_done(condition):
                self._done_readers.add(node.id)
        self.events.allocated.append((node.id, node.parent, node.kind, node.task))
        self.magnitudes_stale = True
        self._touch((node.id,))

    def _make_behaviour(self, node: WMNode, method: Method | None) -> None:
        term = node.term
        primitive = self.ltm.primitive(term)
        arm = self.ltm.arm_of(term)
        objects = self._objects(term, method)
        node.arm = arm
        node.resources = ((Resource.arm(arm),) if arm is not None else ()) + tuple(
            Resource.object(o) for o in objects
        )
        if primitive is not None:
            target = primitive.target.name if isinstance(primitive.target, Const) else None
            action = primitive.kind.value
        else:
            uses = [o for o in self._object_names(method.uses if method else ()) if o in objects]
            target = uses[0] if uses else (objects[0] if objects else None)
            action = _verb(term, self.ltm)
        postcondition = node.postcondition if node.postcondition is not None else TrueCond()
        if arm is not None:
            node.spec = BehaviourSpec(
                node.id,
                node.task,
                arm,
                objects,
                primitive.kind if primitive else None,
                action,
                target,
                primitive.ref if primitive else None,
                postcondition,
            )
        node.slot = self.wm.table.add(
            node.id,
            self._arm_index.get(arm, 0) if arm is not None else 0,
            self._object_index.get(target, NONE) if target is not None else NONE,
            node.magnitude,
        )
        if any(isinstance(v, Var) for v in variables(term)):
            node.failure = f"behaviour {node.task} is not ground"
        elif arm is None:
            node.failure = f"behaviour {node.task} names no arm"
        elif arm not in self._arm_index:
            node.failure = f"the {arm} arm is not available"

    def _objects(self, term: Term, method: Method | None) -> tuple[str, ...]:
        found: dict[str, None] = {}
        args: list[Term] = list(term.args) if isinstance(term, Compound) else []
        uses = list(method.uses) if method is not None else []
        primitive = self.ltm.primitive(term)
        targets = [primitive.target] if primitive is not None else []
        for name in self._object_names([*args, *uses, *targets]):
            found[name] = None
        return tuple(found)

    def _object_names(self, terms: Iterable[Term]) -> list[str]:
        return [t.name for t in terms if isinstance(t, Const) and t.name in self._object_index]

    def _expand(self, node: WMNode) -> None:
        node.expanded = True
        if node.kind is NodeKind.GROUP:
            for term, method in self._alternatives.pop(node.id, []):
                self._make(node.id, term, method, TrueCond(), node.id)
            return
        method = self._methods.get(node.id)
        body = method.body if method is not None else ()
        found = [self._instances(item.task) for item in body]
        steps = [
            Step(item.task, item.releaser, tuple(m.postcondition for _, m in c if m is not None))
            for item, c in zip(body, found, strict=True)
        ]
        for item, candidates, depth in zip(body, found, awaited_depths(steps), strict=True):
            child = self.wm[self._allocate(node.id, item.task, item.releaser, candidates)]
            child.awaited = depth

    # ------------------------------------------------------------- retirement and failure

    def _retire(self, node: WMNode) -> None:
        top = self.wm[node.group] if node.group is not None else node
        for done in (node, top) if top is not node else (node,):
            done.state = NodeState.DONE
            self.events.retired.append((done.id, done.task, done.postcondition))
        self.retired[node.task] = node.term
        self._touch(self._done_readers)
        if top.id == self.root_task:
            self.outcome = RunOutcome.DONE
        parent = self.wm[top.parent] if top.parent is not None else None
        if (
            node.postcondition is not None
            and parent is not None
            and parent.kind is NodeKind.TASK
            and parent.id != self.root_task
        ):
            made = frozenset(a for a in atoms(node.postcondition) if a in self.facts)
            self._achieved.setdefault(parent.id, []).append((node.task, node.postcondition, made))
            for atom in made:
                self._achieved_readers[atom].add(parent.id)
        self._deallocate(top)
        if parent is not None and parent.kind is NodeKind.TASK and parent.id != self.root_task:
            self._check_exhausted(parent)

    def _fail(self, node: WMNode, reason: str) -> None:
        if node.state is NodeState.FAILED:
            return
        if node.kind is NodeKind.TASK:
            lost = self._lost_context(node)
            if lost is not None and self._restart(node, _lost_str(lost)):
                return
        node.state = NodeState.FAILED
        node.failure = reason
        node.engaged = False
        self.magnitudes_stale = True
        self.events.failed.append((node.id, node.task, reason))
        self._release(node)
        if node.slot != NONE:
            self.wm.table.candidate[node.slot] = False
        self._deallocate(node, keep_root=True)
        if node.id == self.root_task:
            self.outcome = RunOutcome.FAILED
        elif node.group is not None:
            group = self.wm[node.group]
            if self.committed.get(group.id) == node.id:
                del self.committed[group.id]
            members = [self.wm[m] for m in group.children]
            if all(m.state is NodeState.FAILED for m in members):
                self._fail(group, f"every alternative failed (last: {reason})")
            else:
                self._touch(group.children)
        elif node.parent is not None and node.parent != ROOT:
            if self.keep_going and node.parent == self.root_task:
                self.abandoned.append((node.id, node.task, reason))
            else:
                self._fail(self.wm[node.parent], f"{node.task} failed: {reason}")

    # ------------------------------------------------------------------------ restarts

    def _lost_context(self, node: WMNode) -> tuple[str, Condition] | None:
        """A retired step of ``node`` a fact of whose postcondition, true when it retired, is
        false now while a remaining step reads that fact in its releaser, as (step,
        postcondition); None if there is none. The root task never restarts."""
        for step, postcondition, made in self._achieved.get(node.id, ()):
            lost = made - self.facts
            if not lost:
                continue
            for child_id in node.children:
                child = self.wm[child_id]
                if child.state is not NodeState.DONE and lost & set(atoms(child.releaser)):
                    return step, postcondition
        return None

    def _restart_lost(self) -> None:
        """Restart (or, past the budget, fail) active tasks whose context was just lost."""
        while self._lost_check:
            node_id = self._lost_check.pop()
            if node_id not in self.wm:
                continue
            node = self.wm[node_id]
            if node.state not in _ACTIVE or (
                node.postcondition is not None
                and holds(node.postcondition, self.facts, self.retired)
            ):
                continue
            lost = self._lost_context(node)
            if lost is not None and not self._restart(node, _lost_str(lost)):
                self._fail(node, f"{_lost_str(lost)} {self._restarts.get(node.id, 0) + 1} times")

    def _check_exhausted(self, node: WMNode) -> None:
        """A task all of whose steps retired while its postcondition does not hold (a pour that
        poured nothing) starts over, or past the budget fails: it must not wait forever."""
        if (
            node.state not in _ACTIVE
            or not node.expanded
            or node.children
            or node.postcondition is None
            or holds(node.postcondition, self.facts, self.retired)
        ):
            return
        what = f"every step is done but {condition_str(node.postcondition)} does not hold"
        if not self._restart(node, what):
            self._fail(node, f"{what} ({self._restarts.get(node.id, 0) + 1} times)")

    def _restart(self, node: WMNode, what: str) -> bool:
        """Start ``node`` over from its first step because of ``what``; False once its restarts
        are used up."""
        count = self._restarts.get(node.id, 0)
        if count >= self.max_restarts:
            return False
        self._restarts[node.id] = count + 1
        self.restarted.append((node.id, node.task, what))
        self._deallocate(node, keep_root=True)
        self._forget_achieved(node.id)
        node.expanded = False
        node.engaged = False
        node.state = NodeState.ALLOCATED
        if node.group is not None and self.committed.get(node.group) == node.id:
            del self.committed[node.group]
            self._touch(self.wm[node.group].children)
        self.magnitudes_stale = True
        self._touch((node.id,))
        return True

    def _forget_achieved(self, node_id: int) -> None:
        for _, _, made in self._achieved.pop(node_id, ()):
            for atom in made:
                self._achieved_readers[atom].discard(node_id)

    def _release(self, node: WMNode) -> None:
        if node.holding:
            node.holding = False
            self.wm.table.running[node.slot] = False

    def _deallocate(self, node: WMNode, keep_root: bool = False) -> None:
        ids = list(self.wm.preorder(node.id))
        for node_id in ids[1:] if keep_root else ids:
            record = self.wm[node_id]
            if record.holding and record.arm is not None:
                self.events.stop.append((record.id, record.arm, record.task))
                self._release(record)
            for condition in (record.releaser, record.postcondition):
                if condition is not None:
                    for atom in atoms(condition):
                        self._readers[atom].discard(node_id)
            self._done_readers.discard(node_id)
            self._forget_achieved(node_id)
            self._restarts.pop(node_id, None)
            self._methods.pop(node_id, None)
            self._alternatives.pop(node_id, None)
            self.committed.pop(node_id, None)
            self.group_path.pop(node_id, None)
        self.events.deallocated.extend(self.wm.remove_subtree(node.id, keep_root=keep_root))
        self.magnitudes_stale = True


def _lost_str(lost: tuple[str, Condition]) -> str:
    step, postcondition = lost
    return f"{condition_str(postcondition)} (made by {step}) was lost"


def _verb(term: Term, ltm: LTM) -> str:
    """A leaf's action verb: its first constant argument that is no arm or object, else its name.

    ``subtask(left,take,tomato)`` -> ``take``; ``take(left,tomato)`` -> ``take``.
    """
    if isinstance(term, Compound):
        for arg in term.args:
            if isinstance(arg, Const) and arg.name not in ltm.arms and arg.name not in ltm.objects:
                return arg.name
        return term.functor
    return term_str(term)

"""``alive``: the special behaviour keeping the working memory in step with the LTM and world.

Paper Sec. II-B: alive "continuously updates the WM by allocating and deallocating hierarchical
tasks/behaviours according to their denotations in the LTM". Here, every cycle (allocation
in :mod:`sas.wm.allocation`, retirement, failure and restarts in :mod:`sas.wm.retirement`,
the inputs, enabling and commitment in this module):

* **Allocation is lazy.** The root task is allocated at start; an abstract node's children (its
  method's body items, each with its releaser) are allocated the first time the node is
  enabled. A task whose arm variable is unbound gets one instance per arm, and a task matched by
  several methods one instance per method; such instances are siblings under an *alternatives
  group* node and compete. A two-arm task gets one instance per ordered pair of arms; a member
  that needs two arms is held back while one that needs one can still do the job
  (:mod:`sas.wm.allocation`).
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

Conditions are re-evaluated incrementally: each distinct releaser and postcondition is compiled
once and its truth updated when a fact or ``done(...)`` it reads changes
(:mod:`sas.wm.condition_index`); only nodes whose condition's truth changed, and nodes whose
parent changed state, are re-evaluated.
"""

from __future__ import annotations

import heapq
from collections.abc import Iterable

from sas.attention.magnitude import magnitude
from sas.language.ast import Term, TrueCond
from sas.language.printer import condition_str
from sas.ltm import Method
from sas.wm.alive_state import ACTIVE, ENDED, AliveEvents, Candidates, RunOutcome
from sas.wm.allocation import Allocation
from sas.wm.conditions import holds
from sas.wm.node import NodeKind, NodeState, WMNode
from sas.wm.retirement import Retirement
from sas.wm.table import NONE
from sas.wm.tree import ROOT
from sas.world.protocol import BehaviourStatus

__all__ = ["Alive", "AliveEvents", "RunOutcome"]


class Alive(Allocation, Retirement):
    """Allocation, enabling, retirement and failure of WM nodes (see the module docstring)."""

    # ------------------------------------------------------------------------ inputs

    def allocate_root(self, task: Term) -> None:
        """Allocate the root task under ``alive`` (its releaser is ``true``)."""
        self.root_task = self._allocate(ROOT, task, TrueCond(), self._instances(task))

    def apply_facts(self, added: Iterable[str], removed: Iterable[str]) -> None:
        """Take in changed facts; nodes that read them are re-evaluated by :meth:`settle`."""
        added, removed = tuple(added), tuple(removed)
        self.facts.update(added)
        self.facts.difference_update(removed)
        self._touch(self.conditions.facts_changed((*added, *removed)))
        for fact in removed:
            self._lost_check.update(self._achieved_readers.get(fact, ()))

    def started(self, node_id: int) -> None:
        """Behaviour ``node_id`` started on its arm: it and its ancestors are engaged."""
        node = self.wm[node_id]
        node.holding = True
        node.state = NodeState.RUNNING
        self.wm.table.running[node.slot] = True
        self.wm.table.set_candidate(node.slot, False)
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

    def _outranked(self, node: WMNode) -> bool:
        """A sibling in its group that has not failed ranks before it (one arm first)."""
        if node.rank == (0, 0) or node.group is None:
            return False
        return any(
            sibling.rank < node.rank and sibling.state is not NodeState.FAILED
            for sibling in (self.wm[m] for m in self.wm[node.group].children)
        )

    def _evaluate(self, node: WMNode) -> None:
        if node.state in ENDED:
            return
        if node.failure:
            self._fail(node, node.failure)
            return
        parent = self.wm.record_map[node.parent] if node.parent is not None else None
        parent_active = parent is None or parent.state in ACTIVE
        value = self.conditions.value
        node.releaser_holds = value[node.releaser_slot]
        post = node.postcondition_slot
        node.postcondition_holds = post != NONE and value[post]
        suppressed = node.group is not None and (
            self.committed.get(node.group, node.id) != node.id or self._outranked(node)
        )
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
            self.wm.table.set_candidate(node.slot, state is NodeState.ENABLED)
        if active and not node.expanded and node.kind in (NodeKind.TASK, NodeKind.GROUP):
            self._expand(node)
        elif changed:
            self._touch(node.children)

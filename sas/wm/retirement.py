"""Retirement, failure and restarts: how nodes leave the WM (see :mod:`sas.wm.alive`).

A node whose postcondition holds retires with its subtree; a failure climbs to the nearest
alternatives group or to the root task; a task whose context was lost, or all of whose steps
retired without its postcondition, starts over up to ``max_restarts`` times.
"""

from __future__ import annotations

from sas.language.ast import Condition
from sas.language.printer import condition_str
from sas.wm.alive_state import ACTIVE, AliveState, RunOutcome
from sas.wm.conditions import atoms, holds
from sas.wm.node import NodeKind, NodeState, WMNode
from sas.wm.table import NONE
from sas.wm.tree import ROOT


class Retirement(AliveState):
    """Retiring, failing, restarting and deallocating WM nodes."""

    def _retire(self, node: WMNode) -> None:
        top = self.wm[node.group] if node.group is not None else node
        for done in (node, top) if top is not node else (node,):
            done.state = NodeState.DONE
            self.events.retired.append((done.id, done.task, done.postcondition))
        self.retired[node.task] = node.term
        self._touch(self.conditions.retired_changed())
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
            self.wm.table.set_candidate(node.slot, False)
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
            if node.state not in ACTIVE or (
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
            node.state not in ACTIVE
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
            for slot in (record.releaser_slot, record.postcondition_slot):
                if slot != NONE:
                    self.conditions.remove(node_id, slot)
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

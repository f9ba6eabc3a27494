"""A plain evaluator of the WM's conditions, to check the compiled one against.

:class:`PlainConditions` has the interface of :class:`sas.wm.condition_index.ConditionIndex`
but compiles nothing and shares nothing: every node reading a changed fact, and every node
reading ``done(...)`` after a retirement, is handed back to be re-evaluated, and a condition's
truth is :func:`sas.wm.conditions.holds` worked out when it is read. An executive built while
``sas.wm.alive_state.ConditionIndex`` is replaced by it (:func:`plain_conditions`) is the
executive as it was before the conditions were compiled: the same run must give the same trace.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterable, Iterator, Mapping
from collections.abc import Set as AbstractSet
from unittest import mock

from sas.language.ast import Condition, Term
from sas.wm import alive_state
from sas.wm.conditions import atoms, holds, reads_done


class _Truth:
    """Truth of a slot's condition, worked out when read."""

    def __init__(self, owner: PlainConditions) -> None:
        self._owner = owner

    def __getitem__(self, slot: int) -> bool:
        owner = self._owner
        condition = owner.conditions[slot]
        assert condition is not None, f"slot {slot} is free"
        return holds(condition, owner.facts, owner.retired)


class PlainConditions:
    """Readers by atom and of ``done(...)``, truth by :func:`holds` (see the module docstring)."""

    def __init__(self, facts: AbstractSet[str], retired: Mapping[str, Term]) -> None:
        self.facts = facts
        self.retired = retired
        self.conditions: list[Condition | None] = []
        self.value = _Truth(self)
        self._readers: dict[str, set[int]] = {}
        self._done_readers: set[int] = set()
        self._node_of: dict[int, int] = {}

    def add(self, node_id: int, condition: Condition) -> int:
        """A slot of its own for this node's condition."""
        slot = len(self.conditions)
        self.conditions.append(condition)
        self._node_of[slot] = node_id
        for atom in atoms(condition):
            self._readers.setdefault(atom, set()).add(node_id)
        if reads_done(condition):
            self._done_readers.add(node_id)
        return slot

    def remove(self, node_id: int, slot: int) -> None:
        """Forget the condition of ``slot`` (alive removes a node's conditions together)."""
        condition = self.conditions[slot]
        assert condition is not None and self._node_of.pop(slot) == node_id
        self.conditions[slot] = None
        for atom in atoms(condition):
            self._readers[atom].discard(node_id)
        self._done_readers.discard(node_id)  # a node's conditions go together

    def facts_changed(self, facts: Iterable[str]) -> set[int]:
        """Every node that reads one of ``facts``."""
        return {n for fact in facts for n in self._readers.get(fact, ())}

    def retired_changed(self) -> set[int]:
        """Every node that reads ``done(...)``."""
        return set(self._done_readers)


@contextlib.contextmanager
def plain_conditions() -> Iterator[None]:
    """Executives built inside evaluate their conditions with :class:`PlainConditions`."""
    with mock.patch.object(alive_state, "ConditionIndex", PlainConditions):
        yield

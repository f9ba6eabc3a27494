"""First-argument-style indexing of heads, so a lookup unifies only with plausible heads.

Heads are grouped by functor/arity; inside a group, each argument position maps the constant
(or string, or compound functor/arity) written there to the heads that have it, and keeps the
heads with a variable there apart. A query picks the position whose candidates are fewest, so a
file with thousands of ``subtask(A,take,O)``-like heads still resolves each subtask in a few
unifications (linear checks), and the candidates come back in file order.
"""

from __future__ import annotations

import heapq
from collections.abc import Hashable
from typing import Generic, TypeVar

from sas.language.ast import Compound, Const, Str, Term, Var

Entry = TypeVar("Entry")


def task_key(task: Term) -> tuple[str, int] | None:
    """Index key ``(functor, arity)`` of a task; None for a variable or a string."""
    if isinstance(task, Const):
        return (task.name, 0)
    if isinstance(task, Compound):
        return (task.functor, len(task.args))
    return None


def _argument_key(term: Term) -> Hashable | None:
    if isinstance(term, Var):
        return None
    if isinstance(term, Const):
        return ("c", term.name)
    if isinstance(term, Str):
        return ("s", term.value)
    return ("f", term.functor, len(term.args))


class _Group(Generic[Entry]):
    """The heads of one functor/arity."""

    def __init__(self, arity: int) -> None:
        self.entries: list[Entry] = []
        self.by_key: list[dict[Hashable, list[int]]] = [{} for _ in range(arity)]
        self.open: list[list[int]] = [[] for _ in range(arity)]

    def add(self, head: Term, entry: Entry) -> None:
        number = len(self.entries)
        self.entries.append(entry)
        if isinstance(head, Compound):
            for position, arg in enumerate(head.args):
                key = _argument_key(arg)
                if key is None:
                    self.open[position].append(number)
                else:
                    self.by_key[position].setdefault(key, []).append(number)

    def candidates(self, task: Term) -> list[Entry]:
        best: tuple[list[int], list[int]] | None = None
        if isinstance(task, Compound):
            for position, arg in enumerate(task.args):
                key = _argument_key(arg)
                if key is None:
                    continue
                pair = (self.by_key[position].get(key, []), self.open[position])
                if best is None or len(pair[0]) + len(pair[1]) < len(best[0]) + len(best[1]):
                    best = pair
        if best is None:
            return list(self.entries)
        return [self.entries[number] for number in heapq.merge(*best)]


class HeadIndex(Generic[Entry]):
    """Entries (schemata or primitives) by their head, returned in insertion (file) order."""

    def __init__(self) -> None:
        self._groups: dict[tuple[str, int], _Group[Entry]] = {}

    def add(self, head: Term, entry: Entry) -> None:
        key = task_key(head)
        if key is None:
            raise ValueError(f"a head must be a name or a compound term, not {head!r}")
        if key not in self._groups:
            self._groups[key] = _Group(key[1])
        self._groups[key].add(head, entry)

    def candidates(self, task: Term) -> list[Entry]:
        """Entries whose head may unify with ``task`` (a superset of those that do)."""
        key = task_key(task)
        group = self._groups.get(key) if key is not None else None
        return group.candidates(task) if group is not None else []

"""Which arguments of a task are its arms: one arm for most tasks, two for a two-arm task.

A task names **two arms** with an argument ``both(Leader, Follower)``: a two-arm leaf such as
``subtask(both(A,B),handover,O)`` (``A`` gives, ``B`` receives) or
``subtask(both(A,B),carry,O,T)``, and any abstract task above it, ``pass(both(A,B),O,T)``. The
leader comes first. Grouping the two arms in one argument keeps a two-arm leaf from unifying
with a one-arm leaf of the same arity (``subtask(A,put,O,T)``) and makes the pair visible in the
text. Every other task is a one-arm task and keeps the rule of
:meth:`~sas.ltm.repository.LTM.arm_of` (the first declared arm among its arguments): an LTM
without ``both(...)`` behaves exactly as before.

:func:`arms_needed` says how many arms a task's cheapest method needs (a method needs the most
any of its body items needs); :func:`impossible_item` finds, for a run with fewer arms, the use
of a two-arm task that makes the run impossible, so that it can be shown with its position.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from sas.language.ast import BodyItem, Compound, Schema, Term
from sas.ltm.index import task_key

#: Functor/arity of a task.
Key = tuple[str, int]

#: The functor of the argument that names two arms.
PAIR_FUNCTOR = "both"


def arm_pair(task: Term) -> tuple[Term, Term] | None:
    """The (leader, follower) of the first ``both(L,F)`` argument of ``task``, bound or not;
    None for a one-arm task."""
    if not isinstance(task, Compound):
        return None
    for arg in task.args:
        pair = both_arms(arg)
        if pair is not None:
            return pair
    return None


def both_arms(term: Term) -> tuple[Term, Term] | None:
    """(leader, follower) if ``term`` is ``both(L,F)`` itself (a pair primitive's arm), else
    None."""
    if isinstance(term, Compound) and term.functor == PAIR_FUNCTOR and len(term.args) == 2:
        return term.args[0], term.args[1]
    return None


def arms_needed(
    key: Key, task: Term, by_key: Mapping[Key, Sequence[Schema]], memo: dict[Key, int]
) -> int:
    """How many arms the cheapest method of ``task`` (of functor/arity ``key``) needs: 2 for a
    two-arm task, else the fewest over its schemata of the most any body item needs (1 for a
    leaf or a primitive)."""
    if arm_pair(task) is not None:
        return 2
    if key in memo:
        return memo[key]
    memo[key] = 1  # a cycle (reported by the checks) needs no more than what it adds
    need = min(
        (
            max((_item_need(item, by_key, memo) for item in s.body), default=1)
            for s in by_key.get(key, ())
        ),
        default=1,
    )
    memo[key] = need
    return need


def _item_need(item: BodyItem, by_key: Mapping[Key, Sequence[Schema]], memo: dict[Key, int]) -> int:
    key = task_key(item.task)
    return 1 if key is None else arms_needed(key, item.task, by_key, memo)


def impossible_item(
    key: Key, by_key: Mapping[Key, Sequence[Schema]], memo: dict[Key, int]
) -> BodyItem | None:
    """The use of a two-arm task on the way down from ``key`` through the first schema that
    needs two arms at each level; None if ``key`` needs one arm."""
    seen: set[Key] = set()
    while key not in seen:
        seen.add(key)
        for schema in by_key.get(key, ()):
            items = [i for i in schema.body if _item_need(i, by_key, memo) > 1]
            if not items:
                continue
            item = items[0]
            item_key = task_key(item.task)
            if item_key is None or arm_pair(item.task) is not None:
                return item
            key = item_key
            break
        else:
            return None
    return None

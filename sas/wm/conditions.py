"""Truth of releasers and postconditions against the world's facts and the executive's state.

A ground dotted atom holds when the world reports it (``left.hand.free``); ``done(Task)`` holds
when the executive has retired an instance of ``Task`` (for a task with variables: one that
unifies with it); ``!``, ``&``, ``|`` and ``true`` are as usual. An atom with an unbound variable
never holds.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Mapping
from collections.abc import Set as AbstractSet

from sas.language.ast import And, Atom, Condition, Const, Done, Not, Or, Term, TrueCond
from sas.ltm import ground_atom, term_str, unify


def atom_key(atom: Atom) -> str | None:
    """The ground dotted string of an atom, or ``None`` if a part is still a variable."""
    if all(isinstance(part, Const) for part in atom.parts):
        return ground_atom(atom)
    return None


def holds(condition: Condition, facts: AbstractSet[str], retired: Mapping[str, Term]) -> bool:
    """Whether ``condition`` holds given ``facts`` and the ``retired`` tasks (string -> term)."""
    if isinstance(condition, TrueCond):
        return True
    if isinstance(condition, Atom):
        key = atom_key(condition)
        return key is not None and key in facts
    if isinstance(condition, Done):
        text = term_str(condition.task)
        if text in retired:
            return True
        return any(unify(condition.task, task) is not None for task in retired.values())
    if isinstance(condition, Not):
        return not holds(condition.operand, facts, retired)
    if isinstance(condition, And):
        return all(holds(c, facts, retired) for c in condition.operands)
    if isinstance(condition, Or):
        return any(holds(c, facts, retired) for c in condition.operands)
    raise TypeError(f"not a condition: {condition!r}")


#: A compiled condition: truth given the facts and the retired tasks (string -> term).
Predicate = Callable[[AbstractSet[str], Mapping[str, Term]], bool]


def compile_condition(condition: Condition) -> Predicate:
    """A fast predicate equal to ``holds(condition, ...)``: atoms are ground once, here.

    The executive evaluates releasers and postconditions every time a fact they read changes,
    so each node keeps its conditions compiled.
    """
    if isinstance(condition, TrueCond):
        return _always
    if isinstance(condition, Atom):
        key = atom_key(condition)
        if key is None:
            return _never
        return lambda facts, retired: key in facts
    if isinstance(condition, Done):
        return lambda facts, retired: holds(condition, facts, retired)
    if isinstance(condition, Not):
        operand = compile_condition(condition.operand)
        return lambda facts, retired: not operand(facts, retired)
    if isinstance(condition, And | Or):
        parts = tuple(compile_condition(c) for c in condition.operands)
        if len(parts) == 2:
            first, second = parts
            if isinstance(condition, And):
                return lambda facts, retired: first(facts, retired) and second(facts, retired)
            return lambda facts, retired: first(facts, retired) or second(facts, retired)
        if isinstance(condition, And):
            return lambda facts, retired: all(p(facts, retired) for p in parts)
        return lambda facts, retired: any(p(facts, retired) for p in parts)
    raise TypeError(f"not a condition: {condition!r}")


def _always(facts: AbstractSet[str], retired: Mapping[str, Term]) -> bool:
    return True


def _never(facts: AbstractSet[str], retired: Mapping[str, Term]) -> bool:
    return False


def inputs(condition: Condition) -> Iterator[str | Done]:
    """What a condition reads, in reading order: its ground atoms and its ``done(...)`` terms."""
    if isinstance(condition, Atom):
        key = atom_key(condition)
        if key is not None:
            yield key
    elif isinstance(condition, Done):
        yield condition
    elif isinstance(condition, Not):
        yield from inputs(condition.operand)
    elif isinstance(condition, And | Or):
        for operand in condition.operands:
            yield from inputs(operand)


def atoms(condition: Condition) -> Iterator[str]:
    """The ground atoms a condition reads (its truth can change only when one of them does)."""
    return (key for key in inputs(condition) if isinstance(key, str))


def made_true(condition: Condition) -> Iterator[str]:
    """The ground atoms a postcondition makes true: those it asserts, not those it negates."""
    if isinstance(condition, Atom):
        key = atom_key(condition)
        if key is not None:
            yield key
    elif isinstance(condition, And | Or):
        for operand in condition.operands:
            yield from made_true(operand)


def facts_made(postconditions: Iterable[Condition]) -> frozenset[str]:
    """The ground atoms any of ``postconditions`` makes true (:func:`made_true`)."""
    return frozenset(atom for condition in postconditions for atom in made_true(condition))


def reads_done(condition: Condition) -> bool:
    """Whether a condition reads the executive's ``done(...)`` state."""
    if isinstance(condition, Done):
        return True
    if isinstance(condition, Not):
        return reads_done(condition.operand)
    if isinstance(condition, And | Or):
        return any(reads_done(c) for c in condition.operands)
    return False

"""Which arm may work at which object, told by the world as facts: ``right.cheese.workable``.

A world that divides the table among the arms (the paper's left, central and right areas, Sec.
IV: "the objects in the first two areas can be handled by only one arm") refuses a behaviour of
an arm at an object outside its areas. It also says so beforehand, so that the executive can
plan with it (:mod:`sas.executive.lookahead`): for an object that some arm may not work at, the
fact ``A.O.workable`` holds for each arm ``A`` that may. An object no such fact names is one
every arm may work at, so worlds where every arm reaches everything report nothing.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping


def workable_fact(arm: str, obj: str) -> str:
    """The fact that ``arm`` may work at ``obj``."""
    return f"{arm}.{obj}.workable"


def workable_facts(allowed: Mapping[str, Iterable[str]], arms: Iterable[str]) -> frozenset[str]:
    """The facts to report, from the arms allowed at each object (object -> arms): none for an
    object every one of ``arms`` may work at."""
    every = frozenset(arms)
    found: list[str] = []
    for obj, names in allowed.items():
        chosen = frozenset(names)
        if not every <= chosen:
            found += [workable_fact(arm, obj) for arm in sorted(chosen & every)]
    return frozenset(found)


def workable_arms(facts: Iterable[str], obj: str, arms: Iterable[str]) -> tuple[str, ...]:
    """The arms among ``arms`` that may work at ``obj``, as the facts tell: every one if no
    fact names the object."""
    known = frozenset(facts)
    listed = tuple(arms)
    told = tuple(arm for arm in listed if workable_fact(arm, obj) in known)
    return told or listed

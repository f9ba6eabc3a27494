"""The checks of two-arm tasks (:mod:`sas.ltm.arms`): different arms, and enough arms to run.

* Where a two-arm task is written (a schema head or a body item), its two arms must be two
  different arms: ``both(A,A)`` or ``both(left,left)`` is an error at the task, and so is a
  ``both(...)`` whose constants are not declared arms. The working memory never allocates an
  instance with one arm twice.
* A learned two-arm leaf's ``pair`` primitive names its two arms as ``both(L,F)``, two different
  ones; no other kind of primitive names two (:func:`primitive_arms`).
* A run with fewer arms than its task needs (a two-arm leaf in ``sas run --arms left``) is
  impossible: :func:`arm_shortage` gives the error at the use of the two-arm task, before the
  run starts.
"""

from __future__ import annotations

from collections.abc import Iterator

from sas.language.ast import Const, Primitive, PrimitiveKind, Term, Var
from sas.language.printer import term_str
from sas.ltm.arms import both_arms, impossible_item
from sas.ltm.diagnostics import Diagnostic, Severity, SourceLines
from sas.ltm.index import task_key
from sas.ltm.repository import LTM


def same_arm_errors(ltm: LTM, lines: SourceLines) -> Iterator[Diagnostic]:
    """An error at every two-arm task written with one arm in both places."""
    written = [s.head for s in ltm.schemas] + [i.task for s in ltm.schemas for i in s.body]
    for task in written:
        pair = ltm.arm_pair(task)
        if pair is None:
            continue
        first, second = pair
        if _same(first, second):
            yield lines.at(
                task.span,
                Severity.ERROR,
                f"the two arms of {term_str(task)} must be different arms, not "
                f"{term_str(first)} twice",
            )
        for term in pair:
            if isinstance(term, Const) and ltm.arms and term.name not in ltm.arms:
                yield lines.at(
                    term.span,
                    Severity.ERROR,
                    f"'{term.name}' in {term_str(task)} is no arm (arms: {', '.join(ltm.arms)})",
                )


def primitive_arms(primitive: Primitive) -> tuple[tuple[Term, ...], list[tuple[Term, str]]]:
    """The arm terms of ``primitive`` (both of a ``pair``, else its one arm) and what is wrong
    with them, each at its term."""
    pair = both_arms(primitive.arm)
    if primitive.kind is PrimitiveKind.PAIR:
        if pair is None:
            message = (
                "a pair primitive runs on two arms: its arm must be both(Leader,Follower), "
                f"not {term_str(primitive.arm)}"
            )
            return (primitive.arm,), [(primitive.arm, message)]
        if _same(*pair):
            message = (
                "the two arms of a pair primitive must be different arms, not "
                f"{term_str(pair[0])} twice"
            )
            return pair, [(primitive.arm, message)]
        return pair, []
    if pair is not None:
        message = (
            f"a {primitive.kind.value} primitive runs on one arm; only a pair primitive "
            "names both(Leader,Follower)"
        )
        return pair, [(primitive.arm, message)]
    return (primitive.arm,), []


def _same(first: Term, second: Term) -> bool:
    if isinstance(first, Var) and isinstance(second, Var):
        return first.name == second.name and first.name != "_"
    return isinstance(first, Const) and first == second


def arm_shortage(ltm: LTM, task: Term, arms: tuple[str, ...]) -> Diagnostic | None:
    """Why running ``task`` with only ``arms`` is impossible (at the two-arm task it needs, with
    its source position), or None if it is possible."""
    needed = ltm.arms_needed(task)
    if needed <= len(arms):
        return None
    have = ", ".join(arms) or "none"
    lines = SourceLines(ltm.sources)
    key = task_key(task)
    item = None
    if key is not None and ltm.arm_pair(task) is None:
        item = impossible_item(key, ltm.schemas_by_key(), {})
    if item is None:
        return lines.at(
            getattr(task, "span", None),
            Severity.ERROR,
            f"{term_str(task)} needs {needed} arms; this run has {len(arms)} ({have})",
        )
    return lines.at(
        item.task.span,
        Severity.ERROR,
        f"{term_str(item.task)} needs two arms, so {term_str(task)} cannot run with "
        f"{len(arms)} ({have})",
    )

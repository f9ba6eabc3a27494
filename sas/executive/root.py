"""Choosing the root task of a run: parse it from text, or find the LTM's top-level task."""

from __future__ import annotations

from sas.errors import InputError, SasError
from sas.language import parser as language_parser
from sas.language.ast import Compound, Const, Term
from sas.ltm import LTM, term_str
from sas.ltm.repository import task_key


def parse_task(text: str) -> Term:
    """The task term written in ``text`` (``pizza``, ``add(left,tomato)``, ``add(A,oil)``)."""
    try:
        return language_parser.parse_task(text, "<task>")
    except SasError as error:
        raise InputError(f"not a task term: {text!r} ({error})") from error


def top_level_tasks(ltm: LTM) -> tuple[Term, ...]:
    """Heads of the schemata that no body item names (by functor and arity), in file order."""
    named = {task_key(item.task) for schema in ltm.schemas for item in schema.body}
    tops: dict[str, Term] = {}
    for schema in ltm.schemas:
        if task_key(schema.head) not in named:
            tops.setdefault(term_str(schema.head), schema.head)
    return tuple(tops.values())


def default_task(ltm: LTM) -> Term:
    """The LTM's only top-level task; :class:`InputError` naming the choices if not unique."""
    tops = [t for t in top_level_tasks(ltm) if isinstance(t, Const | Compound)]
    if len(tops) == 1:
        return tops[0]
    names = ", ".join(term_str(t) for t in tops) or "none"
    raise InputError(f"cannot tell which task to run (top-level tasks: {names}); pass --task")


def check_task(ltm: LTM, task: Term) -> None:
    """:class:`InputError` unless some schema or primitive matches ``task`` and every constant
    of ``task`` is an arm, an object or a name the LTM uses."""
    known = set(ltm.arms) | set(ltm.objects)
    for schema in ltm.schemas:
        known.update(_constants(schema.head))
        for item in schema.body:
            known.update(_constants(item.task))
    for primitive in ltm.primitives:
        known.update(_constants(primitive.task))
    unknown = sorted(set(_constants(task)) - known)
    if unknown:
        raise InputError(
            f"task {term_str(task)} names {', '.join(unknown)}, which is no arm, object or "
            f"name of the LTM (arms: {', '.join(ltm.arms)}; objects: {', '.join(ltm.objects)})"
        )
    if ltm.methods(task) or ltm.primitive(task) is not None:
        return
    names = ", ".join(term_str(t) for t in top_level_tasks(ltm)) or "none"
    raise InputError(f"no schema matches task {term_str(task)} (top-level tasks: {names})")


def _constants(term: Term) -> list[str]:
    if isinstance(term, Const):
        return [term.name]
    if isinstance(term, Compound):
        return [name for arg in term.args for name in _constants(arg)]
    return []

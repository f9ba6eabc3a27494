"""``sas show FILE TASK``: print the decomposition tree of a task with releasers and postconditions.

TASK is a task as written in the language (``pizza``, ``add(left,tomato)``). Each node shows the
task, its releaser (``when``) and its postcondition (``until``); a leaf shows ``leaf`` and the
objects it uses, a primitive its kind, arm, target and parameter reference. A task with several
methods lists each one (they are alternatives that compete in the working memory). Variables left
open by a schema (an arm to be chosen) appear renamed apart, e.g. ``A_1``.
"""

from __future__ import annotations

import argparse
from typing import Any

from sas.errors import InputError
from sas.language.ast import Condition, Term, TrueCond
from sas.language.parser import parse_task
from sas.language.printer import condition_str, string_literal, term_str
from sas.ltm.repository import LTM


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "show",
        help="print the decomposition tree of a task",
        description="Print the decomposition tree of TASK with releasers and postconditions.",
    )
    parser.add_argument("file", metavar="FILE", help=".schema file (its includes are followed)")
    parser.add_argument("task", metavar="TASK", help="task to expand, e.g. pizza or add(left,oil)")
    parser.set_defaults(handler=run)


def tree_lines(ltm: LTM, task: Term) -> list[str]:
    """The lines of the decomposition tree of ``task`` (root first)."""
    if not ltm.methods(task) and ltm.primitive(task) is None:
        raise InputError(f"no schema or primitive matches the task {term_str(task)}")
    lines: list[str] = []
    _node(ltm, task, TrueCond(), "", "", lines)
    return lines


def _node(
    ltm: LTM, task: Term, releaser: Condition, lead: str, indent: str, lines: list[str]
) -> None:
    when = "" if isinstance(releaser, TrueCond) else f"  when {condition_str(releaser)}"
    primitive = ltm.primitive(task)
    if primitive is not None:
        lines.append(
            f"{lead}{term_str(task)}{when}  primitive {primitive.kind.value} "
            f"arm {term_str(primitive.arm)} target {term_str(primitive.target)} "
            f"{string_literal(primitive.ref)}"
        )
        return
    methods = ltm.methods(task)
    if not methods:
        lines.append(f"{lead}{term_str(task)}{when}  (no schema matches)")
        return
    for number, method in enumerate(methods, start=1):
        label = f"  [method {number} of {len(methods)}]" if len(methods) > 1 else ""
        until = f"  until {condition_str(method.postcondition)}"
        if method.is_leaf:
            uses = ", ".join(term_str(t) for t in method.uses)
            extra = f"  leaf{' uses ' + uses if uses else ''}"
            lines.append(f"{lead}{term_str(method.head)}{when}{until}{extra}{label}")
            continue
        lines.append(f"{lead}{term_str(method.head)}{when}{until}{label}")
        for position, item in enumerate(method.body):
            last = position == len(method.body) - 1
            _node(
                ltm,
                item.task,
                item.releaser,
                indent + ("└── " if last else "├── "),
                indent + ("    " if last else "│   "),
                lines,
            )


def run(args: argparse.Namespace) -> int:
    ltm = LTM.load(args.file)
    for line in tree_lines(ltm, parse_task(args.task)):
        print(line)
    return 0

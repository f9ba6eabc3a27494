"""The learned LTM: what a teaching session leaves behind, in the schema language itself.

A learned LTM is a readable, diffable ``.schema`` file plus one sidecar of primitive parameters
(``<name>.primitives.npz``, the versioned format of :mod:`sas.primitives.storage`), both written
atomically, the sidecar first, so a schema file never names parameters that are not there
(reading one back is :mod:`sas.ltm.learned`).
The ``.schema`` file holds:

* the declarations and the abstract (non-leaf) schemata of the task taught, unchanged;
* for every subtask that acquired segments, a schema of the *ground* subtask whose body is its
  segments and hand actions in demonstration order, each with the paper's chaining releaser
  (Sec. III-C): the first item of a subtask is enabled by ``true`` if it is a FOA, otherwise
  after the arm's previous item in the demonstration, ``done(previous)``; every later item after
  its predecessor in the subtask. Postcondition and ``uses`` are the abstract leaf's;
* one ``primitive(segment(Subtask,N), Kind, Arm, Target, "ref")`` per item, binding the leaf to
  its learned parameters: ``<ref>.position`` (LinearDS or DMP, positions relative to the target
  object's position) and ``<ref>.orientation`` (EulerDMP, robot base frame) in the sidecar; a
  grasp or release has no parameters;
* for a two-arm leaf learned from a two-hand demonstration (:mod:`sas.teaching.pairing`), one
  item bound to ``primitive(segment(Leaf,1), pair, both(L,F), O, "ref")`` whose paired primitive
  is the sidecar's ``<ref>`` (:mod:`sas.primitives.paired`); its releaser is ``true``, as a
  FOA's (the leaf's own releaser, in its parent's body, gates it).

Leaf schemata of the abstract task that a learned subtask instantiates are left out (else they
would compete with it as alternative methods); untaught ones stay. Teaching again on top of a
learned LTM (another arm, another topping) keeps what it had and replaces what is retaught, so two
one-arm sessions merge into one LTM that both arms can execute.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from sas.errors import InputError
from sas.language.ast import (
    ArmsDecl,
    BodyItem,
    Compound,
    Condition,
    Const,
    Done,
    ObjectsDecl,
    Primitive,
    PrimitiveKind,
    Schema,
    Statement,
    Term,
    TrueCond,
)
from sas.language.printer import statement_str, term_str
from sas.ltm import LTM
from sas.ltm.arms import arm_pair
from sas.ltm.learned import abstract_view, is_learned, save_learned_ltm, sidecar_path
from sas.ltm.unify import substitute, unify, variable_names
from sas.primitives.base import Primitive as MotionPrimitive
from sas.primitives.paired import PairedPrimitive
from sas.teaching.arm_manager import HandAction, Segment
from sas.teaching.learning import LearnedMotion
from sas.teaching.pairing import PairEpisode

Item = Segment | HandAction | PairEpisode


@dataclass(frozen=True, eq=False)
class TaughtSubtask:
    """A ground subtask, the items it acquired in demonstration order, and its parent task."""

    term: Term
    items: tuple[Item, ...]
    parent: str | None = None


@dataclass(frozen=True, eq=False)
class Teaching:
    """One session's outcome: its arm, the task taught, its subtasks (first-taught first) and
    learned motions.

    ``motions`` maps a segment's index (per arm) to its primitives; ``source`` names the
    demonstration for the file's header. A teaching of two-arm episodes (its items are
    :class:`~sas.teaching.pairing.PairEpisode` s, its ``arm`` the first leader) has no motions:
    each episode carries its paired primitive.
    """

    arm: str
    task: Term
    subtasks: tuple[TaughtSubtask, ...]
    motions: Mapping[int, LearnedMotion]
    source: str


def _ref(subtask: Term, number: int) -> str:
    text = re.sub(r"[^A-Za-z0-9_]+", ".", term_str(subtask)).strip(".")
    return f"{text}.{number}"


def _leaf(subtask: Term, number: int) -> Compound:
    return Compound("segment", (subtask, Const(str(number))))


def _target(item: Item) -> str | None:
    return item.target if isinstance(item, Segment) else item.object


def _arm_term(item: Item, arm: str) -> Term:
    """The primitive's arm: ``both(L,F)`` for a two-arm episode, else the teaching's arm."""
    if isinstance(item, PairEpisode):
        return Compound("both", tuple(Const(a) for a in item.arms))
    return Const(arm)


@dataclass(frozen=True)
class _Learned:
    statements: tuple[Statement, ...]
    comments: Mapping[int, str]
    parameters: Mapping[str, MotionPrimitive]


def _subtask_statements(
    ltm: LTM, teaching: Teaching
) -> tuple[list[Statement], dict[int, str], dict[str, MotionPrimitive], dict[str, PairedPrimitive]]:
    statements: list[Statement] = []
    comments: dict[int, str] = {}
    parameters: dict[str, MotionPrimitive] = {}
    pairs: dict[str, PairedPrimitive] = {}
    leaf_of: dict[tuple[str, int], Term] = {}
    order = sorted(
        (
            (item.index, subtask, k)
            for subtask in teaching.subtasks
            for k, item in enumerate(subtask.items)
        ),
        key=lambda entry: entry[0],
    )
    previous_leaf: dict[int, Term | None] = {}
    last: Term | None = None
    for index, subtask, k in order:
        previous_leaf[index] = last
        last = _leaf(subtask.term, k + 1)
        leaf_of[(term_str(subtask.term), k)] = last
    for subtask in teaching.subtasks:
        methods = ltm.methods(subtask.term)
        if not methods:
            raise InputError(f"the task has no schema for {term_str(subtask.term)}")
        method = methods[0]
        body: list[BodyItem] = []
        kinds: dict[str, int] = {}
        for k, item in enumerate(subtask.items):
            leaf = _leaf(subtask.term, k + 1)
            releaser: Condition
            if k > 0:
                releaser = Done(leaf_of[(term_str(subtask.term), k - 1)])
            elif (
                item.kind in (PrimitiveKind.FOA, PrimitiveKind.PAIR)
                or previous_leaf[item.index] is None
            ):
                releaser = TrueCond()
            else:
                releaser = Done(previous_leaf[item.index])  # type: ignore[arg-type]
            body.append(BodyItem(leaf, releaser))
            kinds[item.kind.value] = kinds.get(item.kind.value, 0) + 1
        summary = ", ".join(f"{count} {kind.upper()}" for kind, count in kinds.items())
        comments[len(statements)] = (
            f" {term_str(subtask.term)}: {len(subtask.items)} items ({summary}), "
            f"learned from {teaching.source}"
        )
        head = subtask.term
        if not isinstance(head, Compound | Const):
            raise InputError(f"cannot learn the subtask {term_str(head)}: not a task term")
        statements.append(Schema(head, tuple(body), method.postcondition, method.uses))
        for k, item in enumerate(subtask.items):
            target = _target(item)
            if target is None:
                raise InputError(
                    f"item {item.index} of {term_str(subtask.term)} has no target object"
                )
            ref = _ref(subtask.term, k + 1)
            statements.append(
                Primitive(
                    _leaf(subtask.term, k + 1),
                    item.kind,
                    _arm_term(item, teaching.arm),
                    Const(target),
                    ref,
                )
            )
            if isinstance(item, PairEpisode):
                pairs[ref] = item.motion
            elif isinstance(item, Segment):
                motion = teaching.motions[item.index]
                parameters[f"{ref}.position"] = motion.position
                parameters[f"{ref}.orientation"] = motion.orientation
    return statements, comments, parameters, pairs


def learned_text(
    base: LTM, teachings: Sequence[Teaching], sidecar_name: str
) -> tuple[str, dict[str, MotionPrimitive], dict[str, PairedPrimitive]]:
    """The ``.schema`` text, the sidecar's primitives and its paired primitives (by ref) of
    ``teachings`` on top of ``base``.

    ``base`` is the task's LTM: an abstract one, or a learned one being extended (its learned
    subtasks are kept unless retaught).
    """
    abstract = abstract_view(base)
    new_statements: list[Statement] = []
    new_comments: dict[int, str] = {}
    parameters: dict[str, MotionPrimitive] = {}
    pairs: dict[str, PairedPrimitive] = {}
    taught: list[Term] = []
    for teaching in teachings:
        statements, comments, learned, paired = _subtask_statements(abstract, teaching)
        offset = len(new_statements)
        new_statements += statements
        new_comments.update({offset + k: text for k, text in comments.items()})
        parameters.update(learned)
        pairs.update(paired)
        taught += [subtask.term for subtask in teaching.subtasks]
    taught_text = {term_str(term) for term in taught}
    kept: list[Statement] = []
    for schema in base.schemas:
        if is_learned(schema, base) and term_str(schema.head) not in taught_text:
            kept.append(schema)
            for item in schema.body:
                primitive = base.primitive(item.task)
                assert primitive is not None
                kept.append(primitive)
    known = taught_text | {term_str(head) for head in _heads(kept)}
    reachable: list[Term] = []
    for teaching in teachings:
        reachable += [t for t in reachable_leaves(abstract, teaching.task) if t not in reachable]
    untaught = [term for term in reachable if term_str(term) not in known]
    covered = [*taught, *_heads(kept), *untaught]
    abstract_schemas = [
        schema
        for schema in abstract.schemas
        if not (schema.is_leaf and any(unify(schema.head, t) is not None for t in covered))
    ]
    ground_leaves: list[Statement] = []
    for term in untaught:
        method = abstract.methods(term)[0]
        if isinstance(term, Compound | Const):
            ground_leaves.append(Schema(term, (), method.postcondition, method.uses))
    lines = [
        "% A learned LTM, written by sas teach: the abstract task with its subtasks bound to the",
        "% segments demonstrated for them (paper Sec. III-C). Primitive parameters:",
        f"% {sidecar_name} (sas-primitives format; positions relative to the target object).",
        "",
        statement_str(ArmsDecl(abstract.arms)),
        statement_str(ObjectsDecl(abstract.objects)),
        "",
    ]
    for schema in abstract_schemas:
        lines += [statement_str(schema), ""]
    if ground_leaves:
        lines += ["% Not demonstrated yet (leaves of the task, for each arm)."]
        lines += [statement_str(s) for s in ground_leaves] + [""]
    if kept:
        lines += ["% Kept from the learned LTM this session extended."]
        lines += [statement_str(s) for s in kept] + [""]
    for k, statement in enumerate(new_statements):
        if k in new_comments:
            if lines[-1]:
                lines.append("")
            lines.append("%" + new_comments[k])
        lines.append(statement_str(statement))
    return "\n".join(lines).rstrip("\n") + "\n", parameters, pairs


def reachable_leaves(ltm: LTM, task: Term) -> list[Term]:
    """The ground leaves below ``task``, for every arm (as the WM would allocate them).

    Unbound variables of a body item (the arm of ``add(A,tomato)``) take every declared arm.
    """
    leaves: list[Term] = []
    seen: set[str] = set()
    queue = [task]
    while queue:
        term = queue.pop(0)
        for ground in _instances(term, ltm.arms):
            key = term_str(ground)
            methods = ltm.methods(ground)
            if key in seen or not methods:
                continue
            seen.add(key)
            if all(method.is_leaf for method in methods):
                leaves.append(ground)
            else:
                queue += [item.task for method in methods for item in method.body]
    return leaves


def _instances(term: Term, arms: Sequence[str]) -> list[Term]:
    """``term`` for every way of binding its variables to arms, but never one arm twice in a
    ``both(L,F)`` (the WM makes no such instance)."""
    names = variable_names(term)
    if not names:
        return [term]
    found = []
    for combo in itertools.product(arms, repeat=len(names)):
        ground = substitute(term, {name: Const(a) for name, a in zip(names, combo, strict=True)})
        pair = arm_pair(ground)
        if pair is None or pair[0] != pair[1]:
            found.append(ground)
    return found


def _heads(statements: Sequence[Statement]) -> list[Term]:
    return [s.head for s in statements if isinstance(s, Schema)]


def write_learned_ltm(
    path: str | Path,
    base: LTM,
    teachings: Sequence[Teaching],
    base_parameters: Mapping[str, MotionPrimitive] | None = None,
) -> LTM:
    """Write the learned ``.schema`` and its sidecar atomically; returns the checked LTM.

    ``base`` is the task's LTM (abstract, or learned with its parameters ``base_parameters``
    when extending it). The text is parsed and checked before anything is written: on an error
    nothing is written. The sidecar is written first.
    """
    target = Path(path)
    sidecar = sidecar_path(target)
    text, learned, pairs = learned_text(base, teachings, sidecar.name)
    retaught = {_ref_prefix(name) for name in learned}
    parameters = {
        k: v for k, v in (base_parameters or {}).items() if _ref_prefix(k) not in retaught
    }
    parameters.update(learned)
    return save_learned_ltm(target, text, parameters, pairs)


def _ref_prefix(name: str) -> str:
    """``left.take.tomato.1.position`` -> ``left.take.tomato`` (the subtask's part)."""
    return name.rsplit(".", 2)[0]

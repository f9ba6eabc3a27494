"""Typed, immutable syntax of the schema language (the LTM's denotations, paper Eq. (3)).

Every node carries the :class:`Span` it was parsed from; spans are excluded from equality and
hashing, so two files that differ only in layout give equal trees.

A file is a sequence of statements::

    include "base.schema".
    arms left, right.
    objects pizza, tomato, oil, cheese, basil.
    schema(add(A,O), <(subtask(A,take,O), A.hand.free), (subtask(A,pour,O), A.O.taken)>, O.used).
    schema(subtask(A,take,O), <>, A.O.taken).
    schema(subtask(A,pour,O), <>, O.used, uses(pizza)).
    primitive(seg(left,tomato,1), foa, left, tomato, "add_tomato/1").

Conditions (releasers and postconditions) are ``true``, dotted state atoms read from the world
(``A.hand.free``), ``done(Task)`` (the executive's own state: that task instance has retired,
used for the paper's chaining of learned segments), negation ``!C``, conjunction ``C & C``,
disjunction ``C | C`` and parentheses.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Span:
    """Where a node was written: 1-based line and column of its first and last character."""

    file: str
    line: int
    column: int
    end_line: int
    end_column: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


# ---------------------------------------------------------------------------------------- terms


@dataclass(frozen=True)
class Var:
    """A logic variable: a capitalised name such as ``A`` or ``Object`` (``_`` is anonymous)."""

    name: str
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class Const:
    """A constant: a lowercase name (``left``, ``tomato``, ``take``) or a non-negative integer."""

    name: str
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class Str:
    """A double-quoted string, used for references to stored primitive parameters."""

    value: str
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class Compound:
    """A compound term ``functor(arg, ...)`` with at least one argument."""

    functor: str
    args: tuple[Term, ...]
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)


Term = Var | Const | Str | Compound


# ----------------------------------------------------------------------------------- conditions


@dataclass(frozen=True)
class TrueCond:
    """The condition that always holds (``true``)."""

    span: Span | None = field(default=None, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class Atom:
    """A dotted state atom read from the world, e.g. ``A.O.taken``: parts are names or variables."""

    parts: tuple[Var | Const, ...]
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class Done:
    """``done(Task)``: the executive has retired that task (chaining of learned segments)."""

    task: Term
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class Not:
    """Negation ``!C``."""

    operand: Condition
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class And:
    """Conjunction ``C1 & C2 & ...`` (two or more operands)."""

    operands: tuple[Condition, ...]
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class Or:
    """Disjunction ``C1 | C2 | ...`` (two or more operands)."""

    operands: tuple[Condition, ...]
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)


Condition = TrueCond | Atom | Done | Not | And | Or


# ----------------------------------------------------------------------------------- statements


@dataclass(frozen=True)
class BodyItem:
    """One subtask of a schema with its releaser: ``(Task, Releaser)``."""

    task: Term
    releaser: Condition
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class Schema:
    """``schema(Head, <Body>, Postcondition[, uses(Obj, ...)])``.

    An empty body makes a leaf: a concrete behaviour the world can execute. ``uses`` names extra
    exclusive objects that the leaf needs besides those in its head (a pour needs the pizza).
    The order of ``body`` carries no sequencing: only releasers order subtasks.
    """

    head: Const | Compound
    body: tuple[BodyItem, ...]
    postcondition: Condition
    uses: tuple[Term, ...] = ()
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)

    @property
    def is_leaf(self) -> bool:
        return not self.body


class PrimitiveKind(enum.Enum):
    """Kinds of learned segments (paper Sec. III-B): far-object, near-object, hand commands, and
    the paired motion of a two-arm leaf (:mod:`sas.primitives.paired`, arm ``both(L,F)``)."""

    FOA = "foa"
    NOA = "noa"
    GRASP = "grasp"
    RELEASE = "release"
    PAIR = "pair"


@dataclass(frozen=True)
class Primitive:
    """``primitive(Task, Kind, Arm, Target, "ref")``: a leaf bound to a learned primitive.

    ``ref`` names the primitive's parameters in the learned LTM's sidecar file.
    """

    task: Term
    kind: PrimitiveKind
    arm: Term
    target: Term
    ref: str
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class Include:
    """``include "path".``: load another file, relative to the including one."""

    path: str
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class ArmsDecl:
    """``arms left, right.``: the arms a task may use."""

    names: tuple[str, ...]
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class ObjectsDecl:
    """``objects pizza, tomato.``: the objects of the scene."""

    names: tuple[str, ...]
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)


Statement = Include | ArmsDecl | ObjectsDecl | Schema | Primitive


@dataclass(frozen=True)
class Comment:
    """A ``%`` comment kept so that ``sas fmt`` can write it back; ``text`` excludes the ``%``."""

    text: str
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class SchemaFile:
    """A parsed file: its statements in order, and its comments."""

    path: str
    statements: tuple[Statement, ...]
    comments: tuple[Comment, ...] = ()

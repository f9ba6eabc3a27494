"""The Long Term Memory: the behavioural repertoire the executive allocates from (paper Sec. II).

An :class:`LTM` holds the declared arms and objects, the schemata (denotations of abstract tasks
and of leaves, Eq. (3)) and the primitives (leaves bound to learned segments). It answers the
questions the working memory asks while it expands a task:

* :meth:`LTM.methods` - every schema whose head unifies with a task, in file order. Several
  such schemata are **alternative methods**: the WM allocates one competing sibling instance per
  method, exactly like the per-arm instances of a task whose arm is unbound, and contention
  scheduling decides which runs.
* :meth:`LTM.primitive`, :meth:`LTM.is_concrete`, :meth:`LTM.arm_of`, :meth:`LTM.arms_of`,
  :meth:`LTM.objects_of` for concrete behaviours (leaf schemata ``<>`` and primitives);
  :meth:`LTM.arm_pair` and :meth:`LTM.arms_needed` for two-arm tasks (:mod:`sas.ltm.arms`).

Variable scope: a schema's head variables are bound by unification with the task. A variable in
a body item that the head does not bind is *local to that item* (``add(A,tomato)`` in a ``pizza``
body leaves the arm open); :class:`Method` renames such variables apart (``A`` -> ``A_1`` for the
first item) so that siblings never share them and they never clash with the task's variables.

Schemata and primitives are indexed by functor/arity, so a lookup costs the unifications with
the few heads of that name only.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

from sas.language.ast import (
    ArmsDecl,
    BodyItem,
    Compound,
    Condition,
    Const,
    ObjectsDecl,
    Primitive,
    PrimitiveKind,
    Schema,
    SchemaFile,
    Term,
    Var,
)
from sas.ltm.arms import Key, arm_pair, arms_needed, both_arms
from sas.ltm.diagnostics import Diagnostic
from sas.ltm.index import HeadIndex, task_key
from sas.ltm.unify import substitute, unify, variable_names

__all__ = ["LTM", "Method", "task_key"]

#: Prefix of the internal names that rename a schema's head variables apart from a task's
#: variables during matching; ``%`` cannot start a variable in the language.
_HEAD_PREFIX = "%"


@dataclass(frozen=True)
class Method:
    """One way to decompose a task: a schema whose head unified with it.

    ``head`` is the unified task; ``bindings`` maps the schema's head variables to terms of the
    task; ``body`` holds the children with the bindings applied and their local variables renamed
    apart; ``postcondition`` and ``uses`` have the bindings applied.
    """

    schema: Schema
    head: Term
    bindings: Mapping[str, Term]
    body: tuple[BodyItem, ...]
    postcondition: Condition
    uses: tuple[Term, ...]

    @property
    def is_leaf(self) -> bool:
        return not self.body


@dataclass(frozen=True)
class _Prepared:
    """A schema's head with variables renamed to internal names, and its per-item locals."""

    head: Term
    head_variables: tuple[str, ...]
    local_variables: tuple[tuple[str, ...], ...]


def _rename_head(head: Term, names: Iterable[str]) -> Term:
    return substitute(head, {name: Var(_HEAD_PREFIX + name) for name in names})


def _caller_bindings(
    task: Term, head_names: Sequence[str], unifier: dict[str, Term]
) -> tuple[dict[str, Term], Term]:
    """The head's variables in the task's terms, and the unified task.

    A head variable the unification left unbound (``add(A,f(X))`` against ``add(left,O)``:
    ``O = f(X)``) gets a fresh name that no variable of the task uses, so no internal name
    leaks and no task variable is captured.
    """
    taken = set(variable_names(task))
    fresh: dict[str, Term] = {}
    for name in head_names:
        internal = _HEAD_PREFIX + name
        if internal not in unifier:
            new_name = name
            while new_name in taken:
                new_name += "_"
            taken.add(new_name)
            fresh[internal] = Var(new_name)
    if fresh:
        unifier = {key: substitute(value, fresh) for key, value in unifier.items()} | fresh
    bindings = {name: unifier[_HEAD_PREFIX + name] for name in head_names}
    return bindings, substitute(task, unifier)


class LTM:
    """A repertoire of schemata and primitives (see the module docstring); loaded and checked
    by :func:`sas.ltm.checked.load_ltm`."""

    def __init__(
        self,
        files: Sequence[SchemaFile],
        sources: Mapping[str, str] | None = None,
        diagnostics: Sequence[Diagnostic] = (),
    ) -> None:
        """Index the statements of ``files`` (already parsed, includes expanded, in order)."""
        arms: dict[str, None] = {}
        objects: dict[str, None] = {}
        schemas: list[Schema] = []
        primitives: list[Primitive] = []
        for tree in files:
            for statement in tree.statements:
                if isinstance(statement, ArmsDecl):
                    arms.update(dict.fromkeys(statement.names))
                elif isinstance(statement, ObjectsDecl):
                    objects.update(dict.fromkeys(statement.names))
                elif isinstance(statement, Schema):
                    schemas.append(statement)
                elif isinstance(statement, Primitive):
                    primitives.append(statement)
        #: The parsed files in file order (an included file at its include's place).
        self.files: tuple[SchemaFile, ...] = tuple(files)
        self.arms: tuple[str, ...] = tuple(arms)
        self.objects: tuple[str, ...] = tuple(objects)
        self.schemas: tuple[Schema, ...] = tuple(schemas)
        self.primitives: tuple[Primitive, ...] = tuple(primitives)
        #: Every diagnostic found when the LTM was loaded (only warnings if it loaded).
        self.diagnostics: tuple[Diagnostic, ...] = tuple(diagnostics)
        self.sources: Mapping[str, str] = dict(sources or {})
        self._arm_set = frozenset(self.arms)
        self._object_set = frozenset(self.objects)
        self._schema_index: HeadIndex[tuple[Schema, _Prepared]] = HeadIndex()
        for schema in self.schemas:
            self._schema_index.add(schema.head, (schema, self._prepare(schema)))
        self._by_key: dict[Key, list[Schema]] = {}
        for schema in self.schemas:
            key = task_key(schema.head)
            if key is not None:
                self._by_key.setdefault(key, []).append(schema)
        #: Whether some schema names two arms, ``both(A,B)`` (:mod:`sas.ltm.arms`).
        self.has_two_arm_tasks = any(
            arm_pair(task) is not None
            for schema in self.schemas
            for task in (schema.head, *(item.task for item in schema.body))
        )
        self._needs: dict[Key, int] = {}
        self._primitive_index: HeadIndex[tuple[Primitive, Term]] = HeadIndex()
        for primitive in self.primitives:
            head = _rename_head(primitive.task, variable_names(primitive.task))
            self._primitive_index.add(primitive.task, (primitive, head))
        self._primitive_of: dict[Term, Primitive | None] = {}
        self._methods_of: dict[Term, tuple[Method, ...]] = {}

    @staticmethod
    def _prepare(schema: Schema) -> _Prepared:
        head_names = variable_names(schema.head)
        bound = set(head_names)
        local = tuple(
            tuple(name for name in variable_names(item.task) if name not in bound)
            for item in schema.body
        )
        return _Prepared(_rename_head(schema.head, head_names), tuple(head_names), local)

    # ----------------------------------------------------------------------------- queries
    def _matches(self, task: Term) -> list[tuple[Schema, _Prepared, dict[str, Term]]]:
        matches = []
        for schema, prepared in self._schema_index.candidates(task):
            unifier = unify(prepared.head, task)
            if unifier is not None:
                matches.append((schema, prepared, unifier))
        return matches

    def schemas_for(self, task: Term) -> tuple[Schema, ...]:
        """The schemata whose head unifies with ``task``, in file order."""
        return tuple(schema for schema, _, _ in self._matches(task))

    def methods(self, task: Term) -> tuple[Method, ...]:
        """All alternative methods for ``task`` in file order (include order first); () if none.

        Kept per task, as :meth:`primitive`: allocation asks for a task's methods again when it
        is concrete or makes its behaviour (its objects, its ``uses``)."""
        found = self._methods_of.get(task)
        if found is None:
            found = self._methods_of[task] = tuple(
                self._method(s, p, task, u) for s, p, u in self._matches(task)
            )
        return found

    def _method(
        self, schema: Schema, prepared: _Prepared, task: Term, unifier: dict[str, Term]
    ) -> Method:
        bindings, head = _caller_bindings(task, prepared.head_variables, unifier)
        taken = set(variable_names(head))
        body = []
        for index, (item, local_names) in enumerate(
            zip(schema.body, prepared.local_variables, strict=True), start=1
        ):
            renaming = dict(bindings)
            for name in local_names:
                fresh = f"{name}_{index}"
                while fresh in taken:
                    fresh += "_"
                taken.add(fresh)
                renaming[name] = Var(fresh)
            body.append(substitute(item, renaming))
        return Method(
            schema,
            head,
            bindings,
            tuple(body),
            substitute(schema.postcondition, bindings),
            tuple(substitute(term, bindings) for term in schema.uses),
        )

    def expand(self, task: Term) -> tuple[BodyItem, ...]:
        """Children of the first method for ``task`` (bindings applied); () if none."""
        methods = self.methods(task)
        return methods[0].body if methods else ()

    def primitive(self, task: Term) -> Primitive | None:
        """The first primitive whose task unifies with ``task``, with the bindings applied.

        Kept per task: allocation asks for the same tasks several times (is it concrete, its
        arms, its objects, its spec), and a learned LTM has many primitives of one functor
        (``segment/2``) to unify with."""
        if task in self._primitive_of:
            return self._primitive_of[task]
        found = self._find_primitive(task)
        self._primitive_of[task] = found
        return found

    def _find_primitive(self, task: Term) -> Primitive | None:
        for primitive, head in self._primitive_index.candidates(task):
            unifier = unify(head, task)
            if unifier is not None:
                names = variable_names(primitive.task)
                bindings, unified = _caller_bindings(task, names, unifier)
                return Primitive(
                    unified,
                    primitive.kind,
                    substitute(primitive.arm, bindings),
                    substitute(primitive.target, bindings),
                    primitive.ref,
                    primitive.span,
                )
        return None

    def is_concrete(self, task: Term) -> bool:
        """True for a concrete behaviour: a primitive matches, or every method is a leaf."""
        if self.primitive(task) is not None:
            return True
        schemas = self.schemas_for(task)
        return bool(schemas) and all(schema.is_leaf for schema in schemas)

    def arm_of(self, task: Term) -> str | None:
        """The declared arm among the task's arguments (or its primitive's arm), if ground."""
        primitive = self.primitive(task)
        arm = primitive.arm if primitive is not None else None
        if isinstance(arm, Const) and arm.name in self._arm_set:
            return arm.name
        if isinstance(task, Compound):
            for arg in task.args:
                if isinstance(arg, Const) and arg.name in self._arm_set:
                    return arg.name
        return None

    def arm_pair(self, task: Term) -> tuple[Term, Term] | None:
        """The two arms (leader, follower) of a two-arm task's ``both(L,F)``, bound or not; None
        for a one-arm task."""
        return arm_pair(task)

    def arms_of(self, task: Term) -> tuple[str, ...]:
        """The arms of a ground task: both of a two-arm task (leader first; the same arm twice
        if written so, which :func:`sas.ltm.checks.check` reports), else ``(arm_of(task),)``;
        () if it names none (or a ``both(...)`` that is not two declared arms)."""
        pair = self.arm_pair(task)
        primitive = self.primitive(task) if pair is None else None
        if primitive is not None and primitive.kind is PrimitiveKind.PAIR:
            pair = both_arms(primitive.arm)
        if pair is not None:
            names = tuple(t.name for t in pair if isinstance(t, Const) and t.name in self._arm_set)
            return names if len(names) == 2 else ()
        arm = self.arm_of(task)
        return () if arm is None else (arm,)

    def arms_needed(self, task: Term) -> int:
        """How many arms the cheapest method of ``task`` needs (2 if every method leads to a
        two-arm task, else 1)."""
        key = task_key(task)
        return 1 if key is None else arms_needed(key, task, self._by_key, self._needs)

    def schemas_by_key(self) -> Mapping[Key, Sequence[Schema]]:
        """Functor/arity -> its schemata in file order."""
        return self._by_key

    def objects_of(self, task: Term, uses: Sequence[Term] | None = None) -> tuple[str, ...]:
        """Declared objects among the task's arguments, ``uses`` (default: its first method's)
        and its primitive's target (ground ones only), without repeats, in that order."""
        found: dict[str, None] = {}
        candidates: list[Term] = list(task.args) if isinstance(task, Compound) else []
        if uses is None:
            methods = self.methods(task)
            uses = methods[0].uses if methods else ()
        candidates.extend(uses)
        primitive = self.primitive(task)
        if primitive is not None:
            candidates.append(primitive.target)
        for term in candidates:
            if isinstance(term, Const) and term.name in self._object_set:
                found[term.name] = None
        return tuple(found)

"""Static checks of an LTM: every problem found before the executive ever runs the task.

Each check reports :class:`~sas.ltm.diagnostics.Diagnostic` values at exact source positions:

* unknown subtask - a body item (or a ``done(Task)``) that no schema or primitive head unifies
  with; an **arity mismatch** when the functor exists with other arities;
* unbound variable - a releaser may use the head's variables and those of its own subtask (local
  to the item); a postcondition, ``uses`` and a primitive's arm and target only the head's;
* cyclic decomposition - a task that can decompose into itself (reported at the item that closes
  the cycle);
* duplicate - the same schema twice (or two primitives with the same head) up to renaming
  variables; two schemata with one head and different bodies are alternative methods;
* a name declared both as an arm and as an object;
* unknown arm or object - when the files declare ``arms``/``objects``: the first part of a state
  atom, the ``uses`` objects and a primitive's arm and target must be declared, and a constant
  in a subtask must be declared or be a word some head uses (``take`` in ``subtask(A,take,O)``);
* unreachable postcondition (warning) - a postcondition atom that no leaf below the schema makes
  true (a leaf's postcondition is what it makes true; a primitive's effect is in the scene file,
  so a subtree with a primitive is assumed able to make anything true);
* two-arm tasks written with one arm twice (:mod:`sas.ltm.arm_checks`);
* releaser nothing makes true (warning) - a releaser atom whose shape (variables as wildcards)
  matches no atom of any postcondition in the LTM and no fact the scene declares (its fact
  bindings, arms' starting facts and verbs' effects; :data:`~sas.ltm.shapes.DEFAULT_DECLARED`
  without a scene); the warning lists what is declared. A typo such as ``A.cup.takn`` would
  otherwise leave its subtask waiting for ever.

All checks are linear in the size of the files (each body item is unified only with the heads of
its functor/arity; the descendant-atom sets are capped at :data:`MAX_TRACKED_ATOMS` shapes;
releaser atoms are looked up in a hash index of the postcondition shapes, see
:class:`~sas.ltm.shapes.ShapeIndex`).
"""

from __future__ import annotations

from collections.abc import Iterator

from sas.language.ast import (
    And,
    Atom,
    BodyItem,
    Compound,
    Condition,
    Const,
    Done,
    Not,
    ObjectsDecl,
    Or,
    Primitive,
    Schema,
    Term,
)
from sas.language.printer import condition_str, term_str
from sas.ltm.arm_checks import primitive_arms, same_arm_errors
from sas.ltm.diagnostics import Diagnostic, Severity, SourceLines
from sas.ltm.index import task_key
from sas.ltm.loader import LoadedFiles
from sas.ltm.repository import LTM
from sas.ltm.shapes import (
    DEFAULT_DECLARED,
    AtomShape,
    ShapeIndex,
    atom_shape,
    declared_shapes,
    unreachable_atoms,
)
from sas.ltm.unify import canonical_schema_str, canonical_str, variable_names, variables

#: Beyond this many distinct atom shapes below a schema, it is assumed to make anything true.
MAX_TRACKED_ATOMS = 64


def check(
    loaded: LoadedFiles, declared: tuple[str, ...] = DEFAULT_DECLARED
) -> tuple[LTM | None, list[Diagnostic]]:
    """Build the LTM of ``loaded`` and run every check; (None, diagnostics) on syntax errors.
    ``declared``: the fact templates the world makes true by itself (the scene's)."""
    diagnostics = list(loaded.diagnostics)
    if any(d.is_error for d in diagnostics):
        return None, _sorted(diagnostics, loaded)
    ltm = LTM(loaded.files, loaded.sources)
    checker = _Checker(ltm, SourceLines(loaded.sources), declared)
    diagnostics.extend(checker.run())
    diagnostics = _sorted(diagnostics, loaded)
    ltm.diagnostics = tuple(diagnostics)
    return ltm, diagnostics


def _sorted(diagnostics: list[Diagnostic], loaded: LoadedFiles) -> list[Diagnostic]:
    order = {file: index for index, file in enumerate(loaded.sources)}
    return sorted(diagnostics, key=lambda d: (order.get(d.file, len(order)), d.line, d.column))


def _conditions(condition: Condition) -> Iterator[Condition]:
    """``condition`` and all its sub-conditions."""
    stack = [condition]
    while stack:
        node = stack.pop()
        yield node
        if isinstance(node, Not):
            stack.append(node.operand)
        elif isinstance(node, And | Or):
            stack.extend(reversed(node.operands))


def _subterms(term: Term) -> Iterator[Term]:
    """The arguments of ``term`` at every depth (not ``term`` itself)."""
    stack = list(term.args) if isinstance(term, Compound) else []
    while stack:
        current = stack.pop()
        yield current
        if isinstance(current, Compound):
            stack.extend(current.args)


class _Checker:
    """One run of every check over one LTM; findings accumulate in ``found``."""

    def __init__(self, ltm: LTM, lines: SourceLines, declared: tuple[str, ...]) -> None:
        self.ltm = ltm
        self.world_facts = declared
        self.lines = lines
        self.found: list[Diagnostic] = []
        #: For each schema (by position), its body items with the schemata each one matches.
        self.children: list[list[tuple[BodyItem, int]]] = []
        #: Schemata below which a primitive, an unknown subtask or a cycle sits: their
        #: descendants' atoms are not tracked (they may make anything true).
        self.untracked: set[int] = set()
        self.position = {id(schema): i for i, schema in enumerate(ltm.schemas)}
        self.arities: dict[str, set[int]] = {}
        for head in [s.head for s in ltm.schemas] + [p.task for p in ltm.primitives]:
            key = task_key(head)
            if key is not None:
                self.arities.setdefault(key[0], set()).add(key[1])
        self.declared = bool(ltm.arms or ltm.objects)
        self.known_names = frozenset(ltm.arms) | frozenset(ltm.objects)
        #: Constants written in heads (``take``, ``pour``): the vocabulary of subtasks.
        self.head_words = frozenset(
            term.name
            for head in [s.head for s in ltm.schemas] + [p.task for p in ltm.primitives]
            for term in _subterms(head)
            if isinstance(term, Const)
        )

    def error(self, node: object, message: str) -> None:
        self.found.append(self.lines.at(getattr(node, "span", None), Severity.ERROR, message))

    def warning(self, node: object, message: str) -> None:
        self.found.append(self.lines.at(getattr(node, "span", None), Severity.WARNING, message))

    def run(self) -> list[Diagnostic]:
        self._check_declarations()
        self._check_duplicates()
        for schema in self.ltm.schemas:
            self._check_schema(schema)
        for primitive in self.ltm.primitives:
            self._check_primitive(primitive)
        post_order = self._check_cycles()
        self._check_postconditions(post_order)
        self._check_releasers()
        self.found.extend(same_arm_errors(self.ltm, self.lines))
        return self.found

    # -------------------------------------------------------------------- declarations
    def _check_declarations(self) -> None:
        """A name cannot be both an arm and an object (resources would be ambiguous)."""
        arms = frozenset(self.ltm.arms)
        for tree in self.ltm.files:
            for statement in tree.statements:
                if isinstance(statement, ObjectsDecl):
                    for name in statement.names:
                        if name in arms:
                            self.error(
                                statement, f"'{name}' is declared both as an arm and an object"
                            )

    # ---------------------------------------------------------------------- duplicates
    def _check_duplicates(self) -> None:
        """The same schema twice (head, body, postcondition and uses, up to renaming variables),
        or two primitives of one head: a schema with the same head and another body is an
        alternative method."""
        for kind, keyed in (
            ("schema", [(canonical_schema_str(s), s.head) for s in self.ltm.schemas]),
            ("primitive", [(canonical_str(p.task), p.task) for p in self.ltm.primitives]),
        ):
            first: dict[str, Term] = {}
            for key, head in keyed:
                if key in first:
                    where = first[key].span
                    self.error(
                        head,
                        f"duplicate {kind} head {term_str(head)} (the same as the one at {where}"
                        " up to renaming variables)",
                    )
                else:
                    first[key] = head

    # ----------------------------------------------------------------- per statement
    def _check_schema(self, schema: Schema) -> None:
        head_names = set(variable_names(schema.head))
        head_text = term_str(schema.head)
        edges: list[tuple[BodyItem, int]] = []
        index = self.position[id(schema)]
        for item in schema.body:
            allowed = head_names | set(variable_names(item.task))
            self._check_bound(item.releaser, allowed, f"by the head {head_text} or its subtask")
            self._check_condition(item.releaser)
            matched = self._resolve(item.task)
            if matched is None:
                self.untracked.add(index)
            else:
                edges.extend((item, self.position[id(child)]) for child in matched)
        self.children.append(edges)
        self._check_bound(schema.postcondition, head_names, f"by the head {head_text}")
        self._check_condition(schema.postcondition)
        for term in schema.uses:
            self._check_bound(term, head_names, f"by the head {head_text}")
            if isinstance(term, Const) and self.declared and term.name not in self.ltm.objects:
                self.error(term, f"unknown object '{term.name}' in uses{self._declared_list()}")

    def _check_arguments(self, task: Term) -> None:
        """A constant in a subtask must be an arm, an object or a word some head uses (``take``):
        anything else (``add(A,tomatoo)``) would match a general head and go unnoticed."""
        if not self.declared or not isinstance(task, Compound):
            return
        stack = list(task.args)
        while stack:
            term = stack.pop()
            if isinstance(term, Compound):
                stack.extend(term.args)
            elif (
                isinstance(term, Const)
                and not term.name.isdigit()
                and term.name not in self.known_names
                and term.name not in self.head_words
            ):
                self.error(
                    term,
                    f"unknown arm or object '{term.name}' in subtask {term_str(task)}"
                    f"{self._declared_list()}",
                )

    def _check_primitive(self, primitive: Primitive) -> None:
        names = set(variable_names(primitive.task))
        task_text = term_str(primitive.task)
        arms, problems = primitive_arms(primitive)
        for node, message in problems:
            self.error(node, f"{message} (primitive {task_text})")
        for term, what, declared in (
            *((arm, "arm", self.ltm.arms) for arm in arms),
            (primitive.target, "object", self.ltm.objects),
        ):
            self._check_bound(term, names, f"by the primitive's task {task_text}")
            if isinstance(term, Const) and self.declared and term.name not in declared:
                self.error(
                    term, f"unknown {what} '{term.name}' in primitive{self._declared_list()}"
                )

    def _check_bound(self, node: Term | Condition, allowed: set[str], by: str) -> None:
        reported: set[str] = set()
        for var in variables(node):
            if var.name not in allowed and var.name not in reported:
                reported.add(var.name)
                self.error(var, f"variable {var.name} is not bound {by}")

    def _check_condition(self, condition: Condition) -> None:
        for node in _conditions(condition):
            if isinstance(node, Done):
                self._resolve(node.task)
            elif isinstance(node, Atom) and self.declared:
                first = node.parts[0]
                if isinstance(first, Const) and first.name not in self.known_names:
                    self.error(
                        first,
                        f"unknown arm or object '{first.name}' in state atom "
                        f"{condition_str(node)}{self._declared_list()}",
                    )

    def _declared_list(self) -> str:
        return f" (arms: {', '.join(self.ltm.arms) or 'none'}; objects: " + (
            f"{', '.join(self.ltm.objects) or 'none'})"
        )

    def _resolve(self, task: Term) -> tuple[Schema, ...] | None:
        """The schemata ``task`` matches; None (after reporting) if unknown or a primitive."""
        schemas = self.ltm.schemas_for(task)
        if schemas:
            self._check_arguments(task)
            return schemas
        if self.ltm.primitive(task) is not None:
            self._check_arguments(task)
            return None
        key = task_key(task)
        text = term_str(task)
        if key is None:
            self.error(task, f"subtask {text} must be a name or a compound term")
        elif key[0] in self.arities and key[1] not in self.arities[key[0]]:
            defined = " or ".join(str(a) for a in sorted(self.arities[key[0]]))
            self.error(
                task,
                f"arity mismatch: {key[0]} is used with {key[1]} argument(s) but defined with "
                f"{defined}",
            )
        else:
            self.error(task, f"unknown subtask {text}: no schema or primitive head matches it")
        return None

    # -------------------------------------------------------------------------- cycles
    def _check_cycles(self) -> list[int]:
        """Report each back edge of a depth-first walk; return the schemata in post-order."""
        white, grey, black = 0, 1, 2
        colour = [white] * len(self.ltm.schemas)
        order: list[int] = []
        on_stack: list[int] = []
        for root in range(len(self.ltm.schemas)):
            if colour[root] != white:
                continue
            colour[root] = grey
            on_stack.append(root)
            stack: list[tuple[int, int]] = [(root, 0)]
            while stack:
                node, next_edge = stack[-1]
                edges = self.children[node]
                if next_edge == len(edges):
                    stack.pop()
                    on_stack.pop()
                    colour[node] = black
                    order.append(node)
                    continue
                stack[-1] = (node, next_edge + 1)
                item, child = edges[next_edge]
                if colour[child] == white:
                    colour[child] = grey
                    on_stack.append(child)
                    stack.append((child, 0))
                elif colour[child] == grey:
                    self._report_cycle(item, [*on_stack[on_stack.index(child) :], child])
        return order

    def _report_cycle(self, item: BodyItem, path: list[int]) -> None:
        for index in path:
            self.untracked.add(index)
        chain = " -> ".join(term_str(self.ltm.schemas[i].head) for i in path)
        self.error(item.task, f"cyclic decomposition: {chain}")

    # ---------------------------------------------------------------- postconditions
    def _check_postconditions(self, post_order: list[int]) -> None:
        """Warn about postcondition atoms no leaf below a schema makes true."""
        makes: list[set[AtomShape] | None] = [None] * len(self.ltm.schemas)  # None: anything
        for index in post_order:
            schema = self.ltm.schemas[index]
            if schema.is_leaf:
                makes[index] = {
                    atom_shape(n) for n in _conditions(schema.postcondition) if isinstance(n, Atom)
                }
                continue
            shapes: set[AtomShape] | None = set()
            if index not in self.untracked:
                for _, child in self.children[index]:
                    below = makes[child]
                    if below is None or len(shapes or ()) + len(below) > MAX_TRACKED_ATOMS:
                        shapes = None
                        break
                    assert shapes is not None
                    shapes |= below
            else:
                shapes = None
            makes[index] = shapes
            if shapes is not None:
                for atom in unreachable_atoms(schema.postcondition, shapes):
                    self.warning(
                        atom,
                        f"postcondition {condition_str(atom)} of {term_str(schema.head)}: "
                        "no descendant can make it true",
                    )

    # ---------------------------------------------------------------------- releasers
    def _check_releasers(self) -> None:
        """Warn about releaser atoms that no postcondition (nor the world) can make true."""
        made = ShapeIndex(declared_shapes(self.world_facts))
        listed = ", ".join(self.world_facts) or "nothing"
        for schema in self.ltm.schemas:
            for node in _conditions(schema.postcondition):
                if isinstance(node, Atom):
                    made.add(atom_shape(node))
        known: dict[AtomShape, bool] = {}
        for schema in self.ltm.schemas:
            for item in schema.body:
                for node in _conditions(item.releaser):
                    if not isinstance(node, Atom):
                        continue
                    shape = atom_shape(node)
                    if shape not in known:
                        known[shape] = made.matches(shape)
                    if not known[shape]:
                        self.warning(
                            node,
                            f"nothing makes '{condition_str(node)}' true: no postcondition in "
                            f"the LTM mentions it and the scene does not declare it (declared: "
                            f"{listed}; a typo?)",
                        )

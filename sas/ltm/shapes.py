"""Atom shapes: atoms with their variables generalised away, and an index that matches them.

The checks (:mod:`sas.ltm.checks`) ask whether some postcondition, or the world (what the
scene declares: its fact bindings, its arms' starting facts, its verbs' effects), can make a
releaser's atom true, by shape: ``A.O.taken`` -> ``(None, None, "taken")``, where ``None``
matches anything.
"""

from __future__ import annotations

from sas.language.ast import And, Atom, Condition, Const, Or
from sas.predicates.template import DEFAULT_FACTS, FactTemplate

#: An atom with its variables generalised away: ``A.O.taken`` -> ``(None, None, "taken")``.
AtomShape = tuple[str | None, ...]

#: What a world declares when no scene is given: the fact shapes of the default bindings
#: (:data:`~sas.predicates.binding.DEFAULT_FACTS`), ``{A}.hand.free`` and ``{A}.{O}.taken``.
DEFAULT_DECLARED: tuple[str, ...] = tuple(DEFAULT_FACTS)


def declared_shapes(templates: tuple[str, ...]) -> tuple[AtomShape, ...]:
    """The shapes of fact templates such as ``{A}.{O}.taken`` (a malformed one matches
    nothing)."""
    shapes = []
    for text in templates:
        try:
            shapes.append(FactTemplate.parse(text).shape)
        except ValueError:
            continue
    return tuple(shapes)


#: Atoms of at most this many parts are indexed by every subset of their parts (2**n keys);
#: longer ones, which the language allows but no task uses, are compared one by one.
MAX_INDEXED_PARTS = 6


def atom_shape(atom: Atom) -> AtomShape:
    return tuple(part.name if isinstance(part, Const) else None for part in atom.parts)


def shapes_match(a: AtomShape, b: AtomShape) -> bool:
    return len(a) == len(b) and all(
        x is None or y is None or x == y for x, y in zip(a, b, strict=False)
    )


class ShapeIndex:
    """Atom shapes, answering "does any stored shape match this one?" (a ``None`` part matches
    anything, on either side) in time independent of how many are stored.

    A stored shape ``p`` of ``n`` parts is filed under ``(n, Q, p restricted to Q)`` for every
    subset ``Q`` of its positions; a query ``s`` matches when, on the positions ``Q`` where ``s``
    is a constant, some ``p`` holds there ``s``'s constant or ``None``: one of ``2**|Q|`` keys.
    """

    def __init__(self, shapes: tuple[AtomShape, ...] = ()) -> None:
        self._keys: set[tuple[int, int, AtomShape]] = set()
        self._long: dict[int, set[AtomShape]] = {}
        for shape in shapes:
            self.add(shape)

    def add(self, shape: AtomShape) -> None:
        n = len(shape)
        if n > MAX_INDEXED_PARTS:
            self._long.setdefault(n, set()).add(shape)
            return
        for mask in range(1 << n):
            self._keys.add((n, mask, tuple(shape[i] for i in range(n) if mask >> i & 1)))

    def matches(self, shape: AtomShape) -> bool:
        n = len(shape)
        if n > MAX_INDEXED_PARTS:
            return any(shapes_match(shape, p) for p in self._long.get(n, ()))
        positions = [i for i in range(n) if shape[i] is not None]
        mask = sum(1 << i for i in positions)
        for wild in range(1 << len(positions)):
            key = tuple(None if wild >> k & 1 else shape[i] for k, i in enumerate(positions))
            if (n, mask, key) in self._keys:
                return True
        return False


def unreachable_atoms(condition: Condition, shapes: set[AtomShape]) -> list[Atom]:
    """The atoms that keep ``condition`` from ever being made true by atoms of ``shapes``."""
    if isinstance(condition, Atom):
        shape = atom_shape(condition)
        return [] if any(shapes_match(shape, s) for s in shapes) else [condition]
    if isinstance(condition, And):
        return [atom for op in condition.operands for atom in unreachable_atoms(op, shapes)]
    if isinstance(condition, Or):
        parts = [unreachable_atoms(op, shapes) for op in condition.operands]
        return [atom for part in parts for atom in part] if all(parts) else []
    return []

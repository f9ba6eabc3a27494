"""Fact shapes as templates (``{A}.{O}.taken``), and the default bindings' shapes.

Kept apart from the predicates (and numpy) so that the checker (:mod:`sas.ltm.shapes`), which
the ``sas`` command loads for ``sas check``, reads fact shapes without loading the library.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass

#: A name part of a fact shape, and a {Variable} part.
NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
VARIABLE = re.compile(r"\{([A-Za-z_][A-Za-z0-9_]*)\}")


#: The bindings of a scene that declares none: holding and a free hand, as the shipped worlds
#: have always named them.
DEFAULT_FACTS: Mapping[str, Mapping[str, str]] = {
    "{A}.hand.free": {"predicate": "hand_free"},
    "{A}.{O}.taken": {"predicate": "held"},
}


@dataclass(frozen=True)
class FactTemplate:
    """A dotted fact shape such as ``{A}.{O}.taken``: parts that are constants or variables."""

    text: str
    parts: tuple[tuple[bool, str], ...]  # (is a variable, name)

    @classmethod
    def parse(cls, text: str) -> FactTemplate:
        """The template of ``text``; :class:`ValueError` saying why it is no fact shape."""
        parts: list[tuple[bool, str]] = []
        for part in text.split("."):
            variable = VARIABLE.fullmatch(part)
            if variable is not None:
                parts.append((True, variable.group(1)))
            elif NAME.fullmatch(part):
                parts.append((False, part))
            else:
                raise ValueError(
                    f"{text!r} is no fact shape: each dotted part is a name or a {{Variable}}"
                )
        return cls(text, tuple(parts))

    @property
    def variables(self) -> tuple[str, ...]:
        seen: list[str] = []
        for is_variable, name in self.parts:
            if is_variable and name not in seen:
                seen.append(name)
        return tuple(seen)

    @property
    def shape(self) -> tuple[str | None, ...]:
        """The shape the checker matches atoms with: variables are ``None``."""
        return tuple(None if is_variable else name for is_variable, name in self.parts)

    def ground(self, values: Mapping[str, str]) -> str:
        """The fact with every variable replaced by its value."""
        return ".".join(values[name] if is_var else name for is_var, name in self.parts)

    def match(self, fact: str) -> dict[str, str] | None:
        """The variables' values if ``fact`` has this shape, else ``None``."""
        pieces = fact.split(".")
        if len(pieces) != len(self.parts):
            return None
        values: dict[str, str] = {}
        for piece, (is_variable, name) in zip(pieces, self.parts, strict=True):
            if not is_variable:
                if piece != name:
                    return None
            elif values.setdefault(name, piece) != piece:
                return None
        return values

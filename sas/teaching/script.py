"""Scripts of the synthetic teacher: what a demonstration does, step by step.

Comma-separated, case-insensitive steps (``then`` also separates): ``take O`` (a verbal cue naming
O, reach, close the hand on O), ``pour on T`` (carry the held bottle to T, tilt it there, untilt
and leave), ``put it back`` (carry the held bottle back to where it was taken, open, withdraw,
return home), ``point at O`` (a pointing gesture at O, as a command). Example:
``"take tomato, pour on pizza, put it back"``.
"""

from __future__ import annotations

import enum
import re
from dataclasses import dataclass

from sas.errors import InputError


class Verb(enum.Enum):
    """What one step of a script does."""

    TAKE = "take"
    POUR = "pour"
    PUT_BACK = "put back"
    POINT = "point"


@dataclass(frozen=True)
class ScriptStep:
    """One step: a verb and the object it concerns (None for ``put it back``)."""

    verb: Verb
    object: str | None


_STEP_FORMS = (
    (re.compile(r"take (?:the )?(\w+)"), Verb.TAKE),
    (re.compile(r"pour(?: it)? (?:on|over|onto) (?:the )?(\w+)"), Verb.POUR),
    (re.compile(r"put (?:it|the \w+|\w+) back"), Verb.PUT_BACK),
    (re.compile(r"point at (?:the )?(\w+)"), Verb.POINT),
)


def parse_script(text: str) -> tuple[ScriptStep, ...]:
    """Steps of a script such as ``"take tomato, pour on pizza, put it back"``."""
    steps = []
    for clause in re.split(r",|\bthen\b", text.lower()):
        words = " ".join(clause.split())
        if not words:
            continue
        for pattern, verb in _STEP_FORMS:
            match = pattern.fullmatch(words)
            if match:
                steps.append(ScriptStep(verb, match.group(1) if match.groups() else None))
                break
        else:
            raise InputError(
                f"script step {words!r} not understood (steps: 'take O', 'pour on T', "
                f"'put it back', 'point at O')"
            )
    if not steps:
        raise InputError("the script is empty")
    return tuple(steps)


def pizza_script() -> str:
    """The whole pizza task for one arm, toppings in an order the pizza task allows."""
    return ", ".join(
        f"take {name}, pour on pizza, put it back" for name in ("tomato", "oil", "cheese", "basil")
    )

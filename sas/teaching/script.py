"""Scripts of the synthetic teacher: what a demonstration does, step by step.

Comma-separated, case-insensitive steps (``then`` also separates), each one motion template
(:mod:`sas.scene.templates`) on named objects, or a pointing gesture:

* ``take O`` (or ``grasp O``): a verbal cue naming O, reach, close the hand on O;
* ``pour on T`` (``over``, ``onto``): carry the held object to T, tilt it there, untilt;
* ``put it back``: carry the held object back to where it was taken, open, withdraw, go home;
* ``put O on T`` (``place``, ``stack``; ``O`` may be left out or be ``it``): set the held
  object down on T's top;
* ``put O in T`` (``into``; ``drop``, ``place``): lower the held object into container T;
* ``release`` (``let go``): open the hand where it is;
* ``slide O to T`` (``push``; ``along``, ``towards``): close on O and slide it along the table
  up to T;
* ``point at O``: a pointing gesture at O, as a command;
* ``VERB O [T]``: the template a scene's verb declares (``drop ball in bin`` with the tidy
  scene's ``drop``), its objects in the order of the leaf ``subtask(A,VERB,O,T)``.

Example: ``"take tomato, pour on pizza, put it back"``. Without a script, the teacher derives
one from the task itself (:mod:`sas.teaching.derive`).
"""

from __future__ import annotations

import enum
import re
from collections.abc import Mapping
from dataclasses import dataclass

from sas.errors import InputError
from sas.scene.templates import MotionTemplate, TemplateKind


class Verb(enum.Enum):
    """What one step of a script does: a motion template, or pointing."""

    TAKE = "take"
    POUR = "pour"
    PUT_BACK = "put back"
    PLACE_ON = "place on"
    PLACE_INTO = "place into"
    RELEASE = "release"
    SLIDE = "slide"
    HANDOVER = "hand over"
    LIFT = "lift"
    CARRY = "carry"
    POINT = "point"

    @classmethod
    def of(cls, kind: TemplateKind) -> Verb:
        """The step that performs template ``kind``."""
        return _OF_KIND[kind]


_OF_KIND = {
    TemplateKind.GRASP: Verb.TAKE,
    TemplateKind.POUR_OVER: Verb.POUR,
    TemplateKind.PUT_BACK: Verb.PUT_BACK,
    TemplateKind.PLACE_ON: Verb.PLACE_ON,
    TemplateKind.PLACE_INTO: Verb.PLACE_INTO,
    TemplateKind.RELEASE: Verb.RELEASE,
    TemplateKind.SLIDE: Verb.SLIDE,
    TemplateKind.HANDOVER: Verb.HANDOVER,
    TemplateKind.LIFT: Verb.LIFT,
    TemplateKind.CARRY: Verb.CARRY,
}


@dataclass(frozen=True)
class ScriptStep:
    """One step: a verb, the object it is about (``take O``, ``slide O``, ``point at O``; the
    held object of a place if the step names it), the one it goes to (``T``) and the scene
    verb's template it performs, with its parameters (None: the scene's first verb of that
    kind, else the kind's defaults)."""

    verb: Verb
    object: str | None = None
    target: str | None = None
    template: MotionTemplate | None = None

    @property
    def names(self) -> tuple[str, ...]:
        """The objects the step names."""
        return tuple(n for n in (self.object, self.target) if n is not None)

    def text(self) -> str:
        """The step as a script says it."""
        if self.verb is Verb.TAKE:
            return f"take {self.object}"
        if self.verb is Verb.POUR:
            return f"pour on {self.target}"
        if self.verb is Verb.PUT_BACK:
            return "put it back"
        if self.verb is Verb.PLACE_ON:
            return f"put {self.object or 'it'} on {self.target}"
        if self.verb is Verb.PLACE_INTO:
            return f"put {self.object or 'it'} in {self.target}"
        if self.verb is Verb.RELEASE:
            return "release"
        if self.verb is Verb.SLIDE:
            return f"slide {self.object} to {self.target}"
        if self.verb is Verb.HANDOVER:
            return f"hand {self.object} over"
        if self.verb is Verb.LIFT:
            return f"lift {self.object}"
        if self.verb is Verb.CARRY:
            return f"carry {self.object or 'it'} onto {self.target}"
        return f"point at {self.object}"


_THE = r"(?:the )?"
_HELD = r"(?:(?:it|the \w+|(?!the\b)(\w+)) )?"
_STEP_FORMS: tuple[tuple[re.Pattern[str], Verb, tuple[str, ...]], ...] = (
    (re.compile(rf"(?:take|grasp) {_THE}(\w+)"), Verb.TAKE, ("object",)),
    (re.compile(rf"pour(?: it)? (?:on|over|onto) {_THE}(\w+)"), Verb.POUR, ("target",)),
    (re.compile(r"put (?:it|the \w+|\w+) back"), Verb.PUT_BACK, ()),
    (
        re.compile(rf"(?:put|place|stack|set) {_HELD}(?:on|onto|on top of) {_THE}(\w+)"),
        Verb.PLACE_ON,
        ("object", "target"),
    ),
    (
        re.compile(rf"(?:put|place|drop|lower) {_HELD}(?:in|into|inside) {_THE}(\w+)"),
        Verb.PLACE_INTO,
        ("object", "target"),
    ),
    (re.compile(r"release|let go|open(?: the hand)?"), Verb.RELEASE, ()),
    (
        re.compile(rf"(?:slide|push) {_THE}(\w+) (?:to|along|towards|up to) {_THE}(\w+)"),
        Verb.SLIDE,
        ("object", "target"),
    ),
    (re.compile(rf"point at {_THE}(\w+)"), Verb.POINT, ("object",)),
)
_FILLERS = frozenset({"the", "it", "on", "onto", "in", "into", "to", "at", "over", "along"})


def parse_script(
    text: str, verbs: Mapping[str, MotionTemplate] | None = None
) -> tuple[ScriptStep, ...]:
    """Steps of a script such as ``"take tomato, pour on pizza, put it back"``; ``verbs`` are
    the scene's verbs with a template (``drop``: ``place_into``), for ``VERB O [T]`` steps."""
    steps = []
    for clause in re.split(r",|\bthen\b", text.lower()):
        words = " ".join(clause.split())
        if not words:
            continue
        step = _step(words) or _verb_step(words, verbs or {})
        if step is None:
            known = f" or a verb of the scene: {', '.join(sorted(verbs))}" if verbs else ""
            raise InputError(
                f"script step {words!r} not understood (steps: 'take O', 'pour on T', "
                f"'put it back', 'put O on T', 'put O in T', 'release', 'slide O to T', "
                f"'point at O'{known})"
            )
        steps.append(step)
    if not steps:
        raise InputError("the script is empty")
    return tuple(steps)


def _step(words: str) -> ScriptStep | None:
    for pattern, verb, roles in _STEP_FORMS:
        match = pattern.fullmatch(words)
        if match:
            named = dict(zip(roles, match.groups(), strict=True))
            return ScriptStep(verb, named.get("object"), named.get("target"))
    return None


def _verb_step(words: str, verbs: Mapping[str, MotionTemplate]) -> ScriptStep | None:
    first, *rest = words.split(" ")
    template = verbs.get(first)
    if template is None:
        return None
    kind = template.kind
    names = [word for word in rest if word not in _FILLERS]
    if len(names) > 2:
        return None
    verb = Verb.of(kind)
    if kind is TemplateKind.GRASP:
        return ScriptStep(verb, names[0], None, template) if len(names) == 1 else None
    if kind.needs_target:
        if not names:
            return None
        held = names[0] if len(names) == 2 else None
        if kind is TemplateKind.SLIDE and held is None:
            return None
        return ScriptStep(verb, held, names[-1], template)
    return ScriptStep(verb, names[0] if names else None, None, template)


def pizza_script() -> str:
    """The whole pizza task for one arm, toppings in an order the pizza task allows."""
    return ", ".join(
        f"take {name}, pour on pizza, put it back" for name in ("tomato", "oil", "cheese", "basil")
    )

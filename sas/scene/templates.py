"""Motion templates: how the synthetic teacher demonstrates a leaf verb (``[actions.VERB]``'s
``template``).

A template is one of a few kinds of demonstrated motion, with its parameters. The teacher
(:mod:`sas.teaching.plan`) performs it on the leaf's objects: the *subject* ``O`` (the leaf's
first object, ``red`` in ``subtask(A,put,red,base)``) and the *target* ``T`` (the template's
``target`` if it names one, else the leaf's second object, else the first object it ``uses``).
Heights come from the objects' shapes: a carried object is set down with its bottom on its
support's top, or on a container's floor.

* ``grasp``: reach ``O`` with a cue naming it, line the open hand up, descend, close;
* ``place_on``: carry the held object onto ``T``'s top (``gap_m`` above it), open, withdraw,
  go home;
* ``place_into``: carry the held object over container ``T``, lower it straight down until the
  hand is ``hand_over_m`` above the container's centre (inside its proximity sphere, over its
  rim: a palm does not fit into a bin), or, if the scene gives ``gap_m``, until the object's
  bottom is ``gap_m`` above the floor; open (the object falls in), withdraw, go home;
* ``pour_over``: lift the held object, bring it over ``T``, tilt it by ``tilt_deg`` with the
  hand ``height_m`` above ``T``'s centre and ``side_m`` to the arm's side for ``pour_s``,
  untilt and stay over ``T`` (the pizza's pour);
* ``put_back``: carry the held object back to where it was taken, open, withdraw, go home;
* ``release``: open the hand where it is (what it held falls onto whatever is under it),
  withdraw, go home;
* ``slide``: reach ``O``, close on it, slide it along the table without lifting it until its
  side is ``gap_m`` from ``T``'s, open, withdraw, go home (not a pick and place: the object
  never leaves the table).

Two-arm templates, for two-arm leaves (``subtask(both(A,B),VERB,O,...)``: ``A`` the leader, ``B``
the follower), performed with both hands in one demonstration (:mod:`sas.teaching.pair_motions`):

* ``handover``: the giver ``A``, holding ``O``, brings it to the action's meeting point
  (``meet_m``) while the receiver ``B`` comes to meet it; ``B`` closes on ``O`` while ``A`` holds
  it, then ``A`` opens and withdraws;
* ``lift``: both hands reach ``O``, one at each side, and close on it;
* ``carry``: the leader carries the object both hold onto ``T`` (``gap_m`` above its top), the
  follower keeping its grip; both open, withdraw and go home.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from sas.io.typed import Fields


class TemplateKind(enum.Enum):
    """The kinds of demonstrated motion (see the module docstring)."""

    GRASP = "grasp"
    PLACE_ON = "place_on"
    PLACE_INTO = "place_into"
    POUR_OVER = "pour_over"
    PUT_BACK = "put_back"
    RELEASE = "release"
    SLIDE = "slide"
    HANDOVER = "handover"
    LIFT = "lift"
    CARRY = "carry"

    @property
    def two_arm(self) -> bool:
        """Whether both hands perform it (a two-arm leaf's template)."""
        return self in (TemplateKind.HANDOVER, TemplateKind.LIFT, TemplateKind.CARRY)

    @property
    def needs_target(self) -> bool:
        """Whether the motion goes to a target object ``T``."""
        return self in (
            TemplateKind.PLACE_ON,
            TemplateKind.PLACE_INTO,
            TemplateKind.POUR_OVER,
            TemplateKind.SLIDE,
            TemplateKind.CARRY,
        )

    @property
    def needs_held(self) -> bool:
        """Whether the motion starts with an object in the hand."""
        return self in (
            TemplateKind.PLACE_ON,
            TemplateKind.PLACE_INTO,
            TemplateKind.POUR_OVER,
            TemplateKind.PUT_BACK,
            TemplateKind.RELEASE,
            TemplateKind.HANDOVER,
            TemplateKind.CARRY,
        )

    @property
    def grasps(self) -> bool:
        """Whether the motion closes the hand on its subject ``O``."""
        return self in (TemplateKind.GRASP, TemplateKind.SLIDE, TemplateKind.LIFT)


@dataclass(frozen=True)
class Parameter:
    """A template's number: its default and range, in the unit its name ends with."""

    default: float
    low: float
    high: float
    doc: str


#: Each kind's parameters (besides ``target``).
PARAMETERS: dict[TemplateKind, dict[str, Parameter]] = {
    TemplateKind.GRASP: {},
    TemplateKind.PLACE_ON: {
        "gap_m": Parameter(0.005, 0.0, 0.1, "the object's bottom above the support's top")
    },
    TemplateKind.PLACE_INTO: {
        "hand_over_m": Parameter(0.09, 0.0, 1.0, "the hand above the container's centre"),
        "gap_m": Parameter(0.01, 0.0, 0.5, "instead: the object's bottom above the floor"),
    },
    TemplateKind.POUR_OVER: {
        "tilt_deg": Parameter(112.0, 0.0, 180.0, "how far the object is tilted"),
        "height_m": Parameter(0.075, 0.0, 1.0, "the hand above the target's centre"),
        "side_m": Parameter(0.04, 0.0, 1.0, "the hand to the arm's side of the target"),
        "pour_s": Parameter(1.5, 0.0, 60.0, "how long it stays tilted"),
    },
    TemplateKind.PUT_BACK: {},
    TemplateKind.RELEASE: {},
    TemplateKind.SLIDE: {
        "gap_m": Parameter(0.02, 0.0, 0.5, "between the two footprints when it stops")
    },
    TemplateKind.HANDOVER: {},
    TemplateKind.LIFT: {},
    TemplateKind.CARRY: {
        "gap_m": Parameter(0.005, 0.0, 0.1, "the object's bottom above the target's top")
    },
}


@dataclass(frozen=True)
class MotionTemplate:
    """A verb's template: its kind, the object it goes to if fixed (``target``; "" takes it
    from the leaf) and its parameters (every one of its kind's, defaults filled in)."""

    kind: TemplateKind
    target: str = ""
    params: Mapping[str, float] = field(default_factory=dict)

    def value(self, name: str) -> float:
        """Parameter ``name`` (its default if the scene gave none)."""
        if name in self.params:
            return self.params[name]
        return PARAMETERS[self.kind][name].default


def read_template(spec: Fields, key: str = "template") -> MotionTemplate:
    """The template at ``key`` of action table ``spec``: a kind's name, or a table with its
    ``motion``, ``target`` and parameters (every key checked)."""
    kinds = tuple(k.value for k in TemplateKind)
    if isinstance(spec.data.get(key), str):
        return MotionTemplate(TemplateKind(spec.string(key, None, kinds)))
    table = spec.table(key)
    kind = TemplateKind(table.string("motion", None, kinds))
    target = table.string("target", "") if kind.needs_target else ""
    params = {
        name: table.number(name, p.default, p.low, p.high)
        for name, p in PARAMETERS[kind].items()
        if table.has(name)
    }
    table.done()
    return MotionTemplate(kind, target, params)


def template_to_data(template: MotionTemplate) -> dict[str, Any]:
    """``template`` as the table it is read from."""
    data: dict[str, Any] = {"motion": template.kind.value}
    if template.target:
        data["target"] = template.target
    return data | dict(template.params)

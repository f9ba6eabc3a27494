"""The predicate library: named, typed tests of a :class:`~sas.predicates.state.PhysicalState`.

A predicate has roles (the things it is about: an arm, an object, an area), parameters (its
tolerances, numbers with defaults and ranges) and a test, a pure function of the state, its
roles' names and its parameters. A scene binds a fact shape to one by name
(:mod:`sas.predicates.binding`). The shipped ones:

* ``held(arm, object)``: the arm holds the object;
* ``hand_free(arm)``: the arm holds nothing;
* ``on(object, support)``: resting on the support: over its footprint, above it, its bottom
  within ``gap_m`` of the support's top (or touching it, its bottom not below that top by more
  than ``gap_m``: a bin touching a ball inside it is not on the ball), not held, slower than
  ``rest_m_s``;
* ``inside(object, container)``: the container is an open one (walls and a floor) and the
  object's centre is within its walls (``margin_m``), below its rim and above its floor;
* ``in_area(object, area)``: over the area;
* ``upright(object)``: its axis within ``tolerance_deg`` of vertical;
* ``at_origin(object)``: not held, within ``tolerance_m`` of where it was last taken from;
* ``poured_onto(object, onto)``: held, tilted at least ``tilt_deg`` from upright, its spout
  (``spout_m`` along its axis from its centre; default its half height) over ``onto`` (within
  ``over_m`` of its centre, horizontally; default over its footprint) and above its centre. A
  pour is this held for a time: the binding's ``for_s``, ``latched`` (the pizza's ``O.used``);
* ``near(object, other)``: centres within ``distance_m``.

A user adds one with :func:`register_predicate` (docs/teaching.md has an example).
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from sas.arrays import length
from sas.predicates.state import PhysicalState, ShapeKind

#: The parameters' values by name; ``None`` where a default is taken from the geometry.
Params = Mapping[str, float | None]
#: A predicate's test: (state, role -> name, parameters) -> holds.
Test = Callable[[PhysicalState, Mapping[str, str], Params], bool]


class RoleKind(enum.Enum):
    """What a role names: an arm, an object or an area of the scene."""

    ARM = "arm"
    OBJECT = "object"
    AREA = "area"


@dataclass(frozen=True)
class Parameter:
    """A tolerance of a predicate: its default (``None``: worked out from the geometry) and
    the range a binding's value must lie in."""

    name: str
    default: float | None
    low: float = 0.0
    high: float = 10.0
    doc: str = ""


@dataclass(frozen=True)
class Predicate:
    """A named test with its roles (in order) and parameters."""

    name: str
    roles: tuple[tuple[str, RoleKind], ...]
    parameters: tuple[Parameter, ...]
    test: Test
    doc: str = ""
    #: The test reads nothing of the state but what each arm holds (``held_by``): a monitor
    #: keeps its results while no hand takes or lets go of anything.
    holding_only: bool = False
    #: The role whose object must be in some hand for the test to hold (``poured_onto``'s
    #: ``object``): a monitor asks the test only while a hand holds it, an exact pre-test from
    #: what the hands hold, read once per update for every fact (``None``: no such role).
    held_role: str | None = None

    @property
    def role_names(self) -> tuple[str, ...]:
        return tuple(role for role, _ in self.roles)

    def defaults(self) -> dict[str, float | None]:
        return {p.name: p.default for p in self.parameters}


#: Every predicate a scene may bind, by name.
PREDICATES: dict[str, Predicate] = {}


def register_predicate(
    name: str,
    roles: Mapping[str, RoleKind | str],
    parameters: tuple[Parameter, ...] = (),
    replace: bool = False,
    holding_only: bool = False,
    held_role: str | None = None,
) -> Callable[[Test], Test]:
    """Register the decorated test as predicate ``name`` (before any scene naming it is read).

    ``roles`` maps each role to what it names (``"arm"``, ``"object"`` or ``"area"``), in the
    order a binding fills them from its fact's variables. ``holding_only`` says the test reads
    nothing but ``state.held_by`` (:attr:`Predicate.holding_only`); ``held_role`` names a role
    whose object the test is false for unless some arm holds it (:attr:`Predicate.held_role`).
    A second predicate of the same name, or a ``held_role`` that is not one of its object
    roles, is a :class:`ValueError` (the first unless ``replace``).
    """

    def register(test: Test) -> Test:
        if name in PREDICATES and not replace:
            raise ValueError(f"a predicate {name!r} is already registered")
        kinds = tuple((role, RoleKind(kind)) for role, kind in roles.items())
        if held_role is not None and (held_role, RoleKind.OBJECT) not in kinds:
            raise ValueError(f"{name}: held_role {held_role!r} is not one of its object roles")
        doc = (test.__doc__ or "").strip()
        PREDICATES[name] = Predicate(name, kinds, parameters, test, doc, holding_only, held_role)
        return test

    return register


def predicate(name: str) -> Predicate:
    """The registered predicate ``name``; :class:`KeyError` naming the known ones if none."""
    if name not in PREDICATES:
        raise KeyError(f"no predicate {name!r} (predicates: {', '.join(sorted(PREDICATES))})")
    return PREDICATES[name]


def _number(params: Params, key: str) -> float:
    value = params[key]
    if value is None:
        raise ValueError(f"parameter {key} has no value")
    return value


def holder(state: PhysicalState, name: str) -> str | None:
    """The arm holding object ``name``, if any."""
    for arm in state.arms:
        if state.held_by(arm) == name:
            return arm
    return None


@register_predicate("held", {"arm": "arm", "object": "object"}, holding_only=True)
def held(state: PhysicalState, of: Mapping[str, str], params: Params) -> bool:
    """The arm holds the object."""
    return state.held_by(of["arm"]) == of["object"]


@register_predicate("hand_free", {"arm": "arm"}, holding_only=True)
def hand_free(state: PhysicalState, of: Mapping[str, str], params: Params) -> bool:
    """The arm holds nothing."""
    return state.held_by(of["arm"]) is None


@register_predicate(
    "on",
    {"object": "object", "support": "object"},
    (
        Parameter("gap_m", 0.01, doc="largest gap between the object's bottom and the top"),
        Parameter("rest_m_s", 0.05, doc="fastest an object at rest moves"),
    ),
)
def on(state: PhysicalState, of: Mapping[str, str], params: Params) -> bool:
    """The object rests on the support (see the module docstring)."""
    name, support = of["object"], of["support"]
    if name == support:
        return False
    position, base = state.position(name), state.position(support)
    if position[2] <= base[2]:  # the cheapest test first: the facts are asked every step
        return False
    base_rotation = state.rotation(support)
    base_shape = state.geometry(support)
    if not base_shape.covers(base_rotation.T @ (position - base)) or holder(state, name):
        return False
    bottom = position[2] - state.geometry(name).vertical_half_m(state.rotation(name))
    top = base[2] + base_shape.vertical_half_m(base_rotation)
    gap = _number(params, "gap_m")
    resting = abs(bottom - top) <= gap or (bottom >= top - gap and state.touching(name, support))
    return bool(resting and length(state.velocity(name)) <= _number(params, "rest_m_s"))


@register_predicate(
    "inside",
    {"object": "object", "container": "object"},
    (Parameter("margin_m", 0.0, doc="how far beyond the walls and the rim still counts"),),
)
def inside(state: PhysicalState, of: Mapping[str, str], params: Params) -> bool:
    """The object's centre is within the container's walls, below its rim, above its floor."""
    name, container = of["object"], of["container"]
    shape = state.geometry(container)
    if name == container or shape.kind is not ShapeKind.CONTAINER:
        return False
    local = state.rotation(container).T @ (state.position(name) - state.position(container))
    hx, hy, hz = shape.half_m
    margin = _number(params, "margin_m")
    within = (
        abs(local[0]) <= hx - shape.wall_m + margin and abs(local[1]) <= hy - shape.wall_m + margin
    )
    return bool(within and -hz + shape.wall_m <= local[2] <= hz + margin)


@register_predicate("in_area", {"object": "object", "area": "area"})
def in_area(state: PhysicalState, of: Mapping[str, str], params: Params) -> bool:
    """The object is over the area."""
    return state.regions[of["area"]].contains(state.position(of["object"]))


@register_predicate(
    "upright",
    {"object": "object"},
    (Parameter("tolerance_deg", 10.0, 0.0, 180.0, "largest tilt of the axis from vertical"),),
)
def upright(state: PhysicalState, of: Mapping[str, str], params: Params) -> bool:
    """The object's axis is within the tolerance of vertical."""
    cos_tilt = float(state.rotation(of["object"])[2, 2])
    return cos_tilt >= math.cos(math.radians(_number(params, "tolerance_deg")))


@register_predicate(
    "at_origin",
    {"object": "object"},
    (Parameter("tolerance_m", 0.02, doc="farthest from its origin that still counts"),),
)
def at_origin(state: PhysicalState, of: Mapping[str, str], params: Params) -> bool:
    """The object is back where it was taken from, and let go."""
    name = of["object"]
    off = float(np.linalg.norm(state.position(name) - state.origin(name)))
    return holder(state, name) is None and off <= _number(params, "tolerance_m")


#: How far above the least tilt's cosine poured_onto's cosine skips arccos: far beyond the
#: rounding of either (a 1e-9 cosine is at least a 1e-9 rad angle).
_COS_MARGIN = 1e-9


@register_predicate(
    "poured_onto",
    {"object": "object", "onto": "object"},
    (
        Parameter("tilt_deg", 100.0, 0.0, 180.0, "least tilt of the axis from upright"),
        Parameter("spout_m", None, doc="spout's distance from the centre along the axis"),
        Parameter("over_m", None, doc="spout's largest horizontal distance from the target"),
    ),
    held_role="object",
)
def poured_onto(state: PhysicalState, of: Mapping[str, str], params: Params) -> bool:
    """The held object is tilted with its spout over the target (see the module docstring)."""
    name, target = of["object"], of["onto"]
    if name == target or holder(state, name) is None:
        return False
    rotation = state.rotation(name)
    # the tilt first: one entry of the rotation, and a held bottle is upright most of the time;
    # its cosine well above the least tilt's is less tilted for any rounding of arccos, which
    # is asked only near it (radians as np.deg2rad works them out: x * (pi / 180))
    cos_tilt = min(max(float(rotation[2, 2]), -1.0), 1.0)
    least = math.radians(_number(params, "tilt_deg"))
    if cos_tilt > math.cos(least) + _COS_MARGIN or not float(np.arccos(cos_tilt)) >= least:
        return False
    axis = rotation[:, 2]
    spout_m = params["spout_m"]
    if spout_m is None:
        spout_m = state.geometry(name).half_m[2]
    spout = state.position(name) + spout_m * axis
    base = state.position(target)
    over_m = params["over_m"]
    if over_m is None:
        over = state.geometry(target).covers(state.rotation(target).T @ (spout - base))
    else:
        over = length(spout[:2] - base[:2]) <= over_m
    return bool(over and spout[2] > base[2])


@register_predicate(
    "near",
    {"object": "object", "other": "object"},
    (Parameter("distance_m", 0.10, doc="farthest apart the centres may be"),),
)
def near(state: PhysicalState, of: Mapping[str, str], params: Params) -> bool:
    """The two objects' centres are within the distance."""
    first, second = of["object"], of["other"]
    gap = float(np.linalg.norm(state.position(first) - state.position(second)))
    return first != second and gap <= _number(params, "distance_m")

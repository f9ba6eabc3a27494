"""Scenes as data: areas, objects, arms and what each action verb does, read from TOML.

A scene file (``ltm/pizza.scene.toml`` is the shipped one) describes a table top in the robot's
base frame (base at the origin facing +x, left arm on +y, metres)::

    table_height_m = 0.75
    speed_m_s = 0.25                       # hand speed of the symbolic world
    separation_m = 0.08                    # least distance between drawn object positions
    hover_m = 0.10                         # the hand works this far above an object
    approach_m = 0.10                      # a FOA ends this short of its target's work point
    at_m = 0.02                            # "the hand is at the object" tolerance

    [areas.central]
    min_m = [0.35, -0.12]                  # x, y box on the table
    max_m = [0.55, 0.12]
    capacity = 1                           # optional: at most this many objects

    [arms.left]
    home_m = [0.25, 0.30, 0.95]
    reaches = ["left", "central", "right"]
    facts = ["{A}.hand.free"]              # facts that hold for this arm at the start

    [objects.pizza]
    areas = ["central"]

    [actions.take]                         # effects of a leaf whose verb is take
    duration_s = 1.5                       # time spent at the target, on top of the travel
    moves_to = "target"                    # target | origin (where the subject was taken from)
    adds = ["{A}.{O}.taken"]
    removes = ["{A}.hand.free"]

    [actions.grasp]                        # a learned primitive: closes the hand where it is
    duration_s = 0.5
    moves_to = "hand"
    closes = true                          # {G}: the object the hand is at, else FAILURE
    adds = ["{A}.{G}.taken"]
    removes = ["{A}.hand.free"]

    [actions.noa]
    moves_to = "target"
    holding_adds = ["{H}.used"]            # at the end, at the target, holding {H}
    holding_targets = ["pizza"]            # only at these targets (empty: any)

    [facts."{A}.{O}.taken"]                # a fact shape bound to a predicate
    predicate = "held"                     # of the library (sas.predicates), roles filled
                                           # by the shape's variables; docs/robot.md

In effect templates ``{A}`` is the arm, ``{O}`` the subject object (the first object of the
behaviour), ``{T}`` its target, ``{H}`` the object the arm holds when the action ends and ``{G}``
the object a closing hand closed on; a template naming ``{H}`` or ``{G}`` when there is none is
skipped. ``moves_to`` is ``target`` (the target's work point, ``hover_m`` above it; a target in
the arm's own hand: the hand stays), ``origin`` (above where the subject was taken from),
``approach`` (towards the target's work point, stopping ``approach_m`` short of it; a target
in the arm's own hand is carried all the way back above its origin) or ``hand`` (no travel).
The hand is *at* an object when it is within ``at_m`` of its work point. Object positions are
drawn from a seed inside their areas (:func:`draw_positions`), so a scene plus a seed fixes a
trial.

The ``[facts]`` bindings (:mod:`sas.predicates.binding`) say which predicate makes each fact
shape true in a world with a physical state (MuJoCo, the teaching world), and which shapes mean
"arm A holds O" and "A's hand is free" (:attr:`Scene.hand_facts`) everywhere.

Every key is checked (:class:`sas.io.typed.Fields`): a key the scene format does not have is
an error naming its path and the known keys, and every number must be finite and in range
(:data:`MAX_COORDINATE_M` and the other limits below).
"""

from __future__ import annotations

import enum
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from sas.errors import InputError
from sas.io.reading import MAX_SCENE_BYTES, read_bounded
from sas.io.typed import Fields
from sas.predicates.binding import FactBindings, HandFacts, bindings_to_data, read_bindings
from sas.resources import shipped_ltm

#: The ranges a scene's numbers must lie in (anything else is a typo or a unit mistake):
#: coordinates within 100 m of the base, distances up to 10 m, durations up to a day, hand
#: speeds from 1 mm/s to 100 m/s, areas of at most 10,000 objects.
MAX_COORDINATE_M = 100.0
MAX_DISTANCE_M = 10.0
MAX_DURATION_S = 86_400.0
MIN_SPEED_M_S = 1e-3
MAX_SPEED_M_S = 100.0
MAX_CAPACITY = 10_000


class MoveTarget(enum.Enum):
    """Where an action moves the hand: to its target object's work point, back to the subject's
    origin, towards the target (stopping ``approach_m`` short: a FOA), or nowhere."""

    TARGET = "target"
    ORIGIN = "origin"
    APPROACH = "approach"
    HAND = "hand"


@dataclass(frozen=True)
class Area:
    """An axis-aligned box on the table: x, y bounds in metres."""

    name: str
    min_m: tuple[float, float]
    max_m: tuple[float, float]
    capacity: int | None = None

    def contains(self, position_m: np.ndarray) -> bool:
        """Whether a position (shape (3,), metres) lies over this area."""
        x, y = float(position_m[0]), float(position_m[1])
        return bool(self.min_m[0] <= x <= self.max_m[0] and self.min_m[1] <= y <= self.max_m[1])


@dataclass(frozen=True)
class ArmSpec:
    """An arm of the scene: hand home position (metres, shape (3,)), reachable areas, facts."""

    name: str
    home_m: tuple[float, float, float]
    reaches: tuple[str, ...]
    facts: tuple[str, ...] = ()


@dataclass(frozen=True)
class ObjectSpec:
    """An object and the areas it may be placed in."""

    name: str
    areas: tuple[str, ...]


@dataclass(frozen=True)
class ActionEffect:
    """What a leaf with this verb (or a primitive of this kind) does in the symbolic world:
    travel, wait, change facts.

    ``closes``: the hand closes on the object it is at (``{G}``); with none, or with another
    object than the subject, the action fails. ``holding_adds`` apply when the action ends with
    the hand at its target (one of ``holding_targets``, any if empty) while the arm holds
    another object ``{H}``: a near-object action over the pizza with a bottle in the hand pours
    it.
    """

    verb: str
    duration_s: float = 1.0
    moves_to: MoveTarget = MoveTarget.TARGET
    adds: tuple[str, ...] = ()
    removes: tuple[str, ...] = ()
    closes: bool = False
    holding_adds: tuple[str, ...] = ()
    holding_targets: tuple[str, ...] = ()


@dataclass(frozen=True)
class Scene:
    """A whole scene: table, areas, arms, objects and action effects (see module docstring)."""

    areas: Mapping[str, Area]
    arms: Mapping[str, ArmSpec]
    objects: Mapping[str, ObjectSpec]
    actions: Mapping[str, ActionEffect]
    table_height_m: float = 0.75
    speed_m_s: float = 0.25
    separation_m: float = 0.08
    hover_m: float = 0.10
    approach_m: float = 0.10
    at_m: float = 0.02
    source: str = field(default="", compare=False)
    facts: FactBindings = field(default_factory=FactBindings)

    @property
    def hand_facts(self) -> HandFacts:
        """Which facts mean holding and a free hand (from the ``[facts]`` bindings)."""
        return self.facts.hand_facts

    def area_of(self, position_m: np.ndarray) -> str | None:
        """Name of the area a position lies over, or ``None``."""
        for area in self.areas.values():
            if area.contains(position_m):
                return area.name
        return None


#: A task file's scene is named like it: ``pizza.schema`` -> ``pizza.scene.toml``.
SCENE_SUFFIX = ".scene.toml"


def scene_sibling(schema_file: str | Path) -> Path:
    """Where the scene of ``schema_file`` goes: beside it, named like it (it may not exist)."""
    path = Path(schema_file)
    return path.with_name(path.name.removesuffix(".schema") + SCENE_SUFFIX)


def scene_path_for(
    schema_file: str | Path, scene: str | Path | None = None, fallback: Path | None = None
) -> Path:
    """The scene file of a task file: ``scene`` if given, else the task file's sibling, else the
    shipped scene of that name, else ``fallback``; :class:`InputError` if there is none."""
    if scene is not None:
        return Path(scene)
    sibling = scene_sibling(schema_file)
    shipped = shipped_ltm(sibling.name)
    for candidate in (sibling, shipped, fallback):
        if candidate is not None and candidate.is_file():
            return candidate
    raise InputError(f"no scene file {sibling.name} next to {schema_file} or shipped; pass --scene")


def load_scene(path: str | Path) -> Scene:
    """Read and validate a scene file; :class:`~sas.errors.InputError` if it is malformed."""
    scene_path = Path(path)
    data = read_bounded(scene_path, MAX_SCENE_BYTES, "scene file ")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        line = data[: error.start].count(b"\n") + 1
        raise InputError(
            f"{scene_path}:{line}: not valid UTF-8 (byte 0x{data[error.start]:02x})"
        ) from None
    return scene_from_text(text, str(scene_path))


def scene_from_text(text: str, source: str = "<scene>") -> Scene:
    """Parse scene TOML ``text`` (``source`` names it in error messages)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise InputError(f"{source}: not valid TOML: {error}") from error
    return scene_from_data(data, source)


def scene_to_data(scene: Scene) -> dict[str, Any]:
    """The scene as plain data (the TOML document's structure), e.g. for a trace header."""
    return {
        "table_height_m": scene.table_height_m,
        "speed_m_s": scene.speed_m_s,
        "separation_m": scene.separation_m,
        "hover_m": scene.hover_m,
        "approach_m": scene.approach_m,
        "at_m": scene.at_m,
        "areas": {
            a.name: {"min_m": list(a.min_m), "max_m": list(a.max_m)}
            | ({"capacity": a.capacity} if a.capacity is not None else {})
            for a in scene.areas.values()
        },
        "arms": {
            a.name: {"home_m": list(a.home_m), "reaches": list(a.reaches), "facts": list(a.facts)}
            for a in scene.arms.values()
        },
        "objects": {o.name: {"areas": list(o.areas)} for o in scene.objects.values()},
        "actions": {
            e.verb: {
                "duration_s": e.duration_s,
                "moves_to": e.moves_to.value,
                "adds": list(e.adds),
                "removes": list(e.removes),
                "closes": e.closes,
                "holding_adds": list(e.holding_adds),
                "holding_targets": list(e.holding_targets),
            }
            for e in scene.actions.values()
        },
    } | ({"facts": bindings_to_data(scene.facts)} if len(scene.facts) else {})


def scene_from_data(data: Mapping[str, Any], source: str = "<scene>") -> Scene:
    """Inverse of :func:`scene_to_data`; every key checked (:mod:`sas.io.typed`)."""
    top = Fields(data, source)
    areas = {name: _area(name, spec) for name, spec in top.tables("areas").items()}
    arms = {name: _arm(name, spec, areas) for name, spec in top.tables("arms").items()}
    objects = {}
    for name, spec in top.tables("objects").items():
        objects[name] = ObjectSpec(name, spec.strings("areas"))
        spec.done()
    actions = {verb: _action(verb, spec) for verb, spec in top.tables("actions").items()}
    scene = Scene(
        areas,
        arms,
        objects,
        actions,
        top.number("table_height_m", 0.75, -MAX_COORDINATE_M, MAX_COORDINATE_M),
        top.number("speed_m_s", 0.25, MIN_SPEED_M_S, MAX_SPEED_M_S),
        top.number("separation_m", 0.08, 0.0, MAX_DISTANCE_M),
        top.number("hover_m", 0.10, 0.0, MAX_DISTANCE_M),
        top.number("approach_m", 0.10, 0.0, MAX_DISTANCE_M),
        top.number("at_m", 0.02, 0.0, MAX_DISTANCE_M),
        source,
        read_bindings(top.table("facts")),
    )
    top.done()
    try:
        _validate(scene)
    except ValueError as error:
        raise InputError(f"{source}: malformed scene: {error}") from error
    return scene


def _area(name: str, spec: Fields) -> Area:
    low, high = -MAX_COORDINATE_M, MAX_COORDINATE_M
    min_x, min_y = spec.numbers("min_m", 2, low, high)
    max_x, max_y = spec.numbers("max_m", 2, low, high)
    capacity = spec.integer("capacity", 0, 0, MAX_CAPACITY) if spec.has("capacity") else None
    spec.done()
    return Area(name, (min_x, min_y), (max_x, max_y), capacity)


def _arm(name: str, spec: Fields, areas: Mapping[str, Area]) -> ArmSpec:
    x, y, z = spec.numbers("home_m", 3, -MAX_COORDINATE_M, MAX_COORDINATE_M)
    arm = ArmSpec(name, (x, y, z), spec.strings("reaches", tuple(areas)), spec.strings("facts", ()))
    spec.done()
    return arm


def _action(verb: str, spec: Fields) -> ActionEffect:
    moves = tuple(m.value for m in MoveTarget)
    effect = ActionEffect(
        verb,
        spec.number("duration_s", 1.0, 0.0, MAX_DURATION_S),
        MoveTarget(spec.string("moves_to", "target", moves)),
        spec.strings("adds", ()),
        spec.strings("removes", ()),
        spec.flag("closes", False),
        spec.strings("holding_adds", ()),
        spec.strings("holding_targets", ()),
    )
    spec.done()
    return effect


def _validate(scene: Scene) -> None:
    if not scene.arms:
        raise ValueError("no [arms.*] table")
    for area in scene.areas.values():
        if not (area.min_m[0] <= area.max_m[0] and area.min_m[1] <= area.max_m[1]):
            raise ValueError(f"area {area.name}: min_m must not exceed max_m")
    known = ", ".join(sorted(scene.areas)) or "none"
    for arm in scene.arms.values():
        for name in arm.reaches:
            if name not in scene.areas:
                raise ValueError(f"arm {arm.name} reaches unknown area {name!r} (areas: {known})")
    for obj in scene.objects.values():
        if not obj.areas:
            raise ValueError(f"object {obj.name} has no areas")
        for name in obj.areas:
            if name not in scene.areas:
                raise ValueError(f"object {obj.name} in unknown area {name!r} (areas: {known})")
    for effect in scene.actions.values():
        for name in effect.holding_targets:
            if name not in scene.objects:
                raise ValueError(f"action {effect.verb}: holding target {name!r} is no object")


def draw_positions(scene: Scene, seed: int) -> dict[str, np.ndarray]:
    """Object positions (metres, shape (3,), on the table) drawn from ``seed`` in their areas.

    Objects are placed in declaration order; each picks one of its allowed areas that still has
    capacity, uniformly, then a point in it uniformly, redrawn (up to 200 times) while it lies
    closer than ``separation_m`` to an object already placed.
    """
    rng = np.random.default_rng(seed)
    placed: dict[str, np.ndarray] = {}
    count = dict.fromkeys(scene.areas, 0)
    for obj in scene.objects.values():
        open_areas = [
            a
            for a in obj.areas
            if scene.areas[a].capacity is None or count[a] < (scene.areas[a].capacity or 0)
        ]
        if not open_areas:
            raise InputError(f"scene {scene.source}: no area with room left for {obj.name}")
        area = scene.areas[open_areas[int(rng.integers(len(open_areas)))]]
        position = _draw_in(area, scene, rng, placed)
        placed[obj.name] = position
        count[area.name] += 1
    return placed


def _draw_in(
    area: Area, scene: Scene, rng: np.random.Generator, placed: Mapping[str, np.ndarray]
) -> np.ndarray:
    position = np.zeros(3)
    for _ in range(200):
        x = rng.uniform(area.min_m[0], area.max_m[0])
        y = rng.uniform(area.min_m[1], area.max_m[1])
        position = np.array([x, y, scene.table_height_m])
        if all(np.linalg.norm(position - p) >= scene.separation_m for p in placed.values()):
            break
    return position

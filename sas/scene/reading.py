"""Reading a scene file (``.scene.toml``) into the scene model (:mod:`sas.scene.model`), strictly.

Every key is checked (:class:`sas.io.typed.Fields`): a key the scene format does not have is
an error naming its path and the known keys, and every number must be finite and in range
(:data:`MAX_COORDINATE_M` and the other limits below). The whole scene is then checked
(:mod:`sas.scene.checks`: areas, reach, overlapping fixed objects, room in the areas), so a
scene that cannot be laid out fails here, before any world is built. ``docs/robot.md``
(*The scene file*) lists every key with its unit; ``ltm/pizza.scene.toml`` is the shipped one.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from sas.errors import InputError
from sas.io.reading import MAX_SCENE_BYTES, read_bounded
from sas.io.typed import Fields
from sas.language.ast import PrimitiveKind
from sas.predicates.binding import (
    FactBindings,
    bindings_to_data,
    default_bindings,
    read_bindings,
)
from sas.resources import scene_path_for, shipped_ltm
from sas.scene.checks import check_scene
from sas.scene.model import (
    ActionEffect,
    Area,
    ArmSpec,
    MoveTarget,
    Scene,
    TeachingLayout,
)
from sas.scene.objects import object_to_data, read_object
from sas.scene.templates import read_template, template_to_data

#: The ranges a scene's numbers must lie in (anything else is a typo or a unit mistake):
#: coordinates within 100 m of the base, distances up to 10 m, durations up to a day, hand
#: speeds from 1 mm/s to 100 m/s, areas of at most 10,000 objects.
MAX_COORDINATE_M = 100.0
MAX_DISTANCE_M = 10.0
MAX_DURATION_S = 86_400.0
MIN_SPEED_M_S = 1e-3
MAX_SPEED_M_S = 100.0
MAX_CAPACITY = 10_000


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


def pizza_scene() -> Scene:
    """The shipped pizza scene (``ltm/pizza.scene.toml``), the paper's case: what a world, the
    teacher or the teaching world uses when given no scene."""
    return load_scene(shipped_ltm("pizza.scene.toml"))


def task_scene_of(task_file: str | Path) -> Scene | None:
    """The scene of ``task_file`` (next to it or shipped with its name, as
    :func:`sas.resources.scene_path_for` finds it); ``None`` if it has none (the teaching world
    then takes the pizza scene's bindings)."""
    try:
        path = scene_path_for(task_file)
    except InputError:
        return None
    return load_scene(path)


def scene_from_text(text: str, source: str = "<scene>") -> Scene:
    """Parse scene TOML ``text`` (``source`` names it in error messages)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise InputError(f"{source}: not valid TOML: {error}") from error
    return scene_from_data(data, source)


def scene_to_data(scene: Scene) -> dict[str, Any]:
    """The scene as plain data (the TOML document's structure), e.g. for a trace header."""
    data: dict[str, Any] = {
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
        "objects": {o.name: object_to_data(o) for o in scene.objects.values()},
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
            | ({"template": template_to_data(e.template)} if e.template is not None else {})
            | ({"meet_m": list(e.meet_m)} if e.meet_m is not None else {})
            for e in scene.actions.values()
        },
    }
    data["facts"] = bindings_to_data(scene.facts)
    if len(scene.outcome):
        data["outcome"] = bindings_to_data(scene.outcome)
    if scene.teaching:
        data["teaching"] = {
            t.arm: {"jitter_m": t.jitter_m}
            | ({"mirror": t.mirror} if t.mirror else {})
            | ({"script": t.script} if t.script else {})
            | ({"places": {n: list(p) for n, p in t.places.items()}} if t.places else {})
            for t in scene.teaching.values()
        }
    return data


def scene_from_data(data: Mapping[str, Any], source: str = "<scene>") -> Scene:
    """Inverse of :func:`scene_to_data`; every key checked (:mod:`sas.io.typed`), then the
    whole scene (:func:`sas.scene.checks.check_scene`)."""
    top = Fields(data, source)
    areas = {name: _area(name, spec) for name, spec in top.tables("areas").items()}
    arms = {name: _arm(name, spec, areas) for name, spec in top.tables("arms").items()}
    objects = {name: read_object(name, spec) for name, spec in top.tables("objects").items()}
    facts = read_bindings(top.table("facts")) if top.has("facts") else default_bindings()
    declared = top.tables("actions")
    defaults = primitive_actions(facts)
    # The verbs in the file's order, then the four kinds (as the shipped scenes write them).
    actions = {verb: _action(verb, spec) for verb, spec in declared.items() if verb not in defaults}
    for kind, default in defaults.items():
        spec = declared.get(kind) or Fields(default, "sas's default primitive actions", kind)
        actions[kind] = _action(kind, spec)
    teaching = {arm: _teaching(arm, spec) for arm, spec in top.tables("teaching").items()}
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
        teaching,
        facts,
        read_bindings(top.table("outcome")) if top.has("outcome") else FactBindings(),
    )
    top.done()
    try:
        check_scene(scene)
    except ValueError as error:
        raise InputError(f"{source}: malformed scene: {error}") from error
    return scene


def primitive_actions(facts: FactBindings) -> dict[str, dict[str, Any]]:
    """What each kind of learned primitive (paper Sec. III-B) does in the symbolic world when a
    scene does not declare it: a FOA ends at the approach point, a NOA at the work point (1 s),
    a grasp closes on what the hand is at and a release opens (0.5 s each), adding and removing
    the facts the scene binds to ``held`` and ``hand_free``. A scene's own ``[actions.KIND]``
    replaces the kind's entry whole (the pizza's NOA pours)."""
    hands = facts.hand_facts
    held_by_grasp = hands.holding_fact("{A}", "{G}")
    held_at_release = hands.holding_fact("{A}", "{H}")
    free = hands.free_fact("{A}")
    return {
        PrimitiveKind.FOA.value: {"duration_s": 0.0, "moves_to": MoveTarget.APPROACH.value},
        PrimitiveKind.NOA.value: {"duration_s": 1.0, "moves_to": MoveTarget.TARGET.value},
        PrimitiveKind.GRASP.value: {
            "duration_s": 0.5,
            "moves_to": MoveTarget.HAND.value,
            "closes": True,
            "adds": [held_by_grasp] if held_by_grasp else [],
            "removes": [free] if free else [],
        },
        PrimitiveKind.RELEASE.value: {
            "duration_s": 0.5,
            "moves_to": MoveTarget.HAND.value,
            "adds": [free] if free else [],
            "removes": [held_at_release] if held_at_release else [],
        },
    }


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
    duration_s = spec.number("duration_s", 1.0, 0.0, MAX_DURATION_S)
    moves_to = MoveTarget(spec.string("moves_to", "target", moves))
    meet_m = None
    if moves_to is MoveTarget.MEET or spec.has("meet_m"):
        x, y, z = spec.numbers("meet_m", 3, -MAX_COORDINATE_M, MAX_COORDINATE_M)
        meet_m = (x, y, z)
        if moves_to is not MoveTarget.MEET:
            raise spec.error('only an action with moves_to = "meet" has a meeting point', "meet_m")
    effect = ActionEffect(
        verb,
        duration_s,
        moves_to,
        spec.strings("adds", ()),
        spec.strings("removes", ()),
        spec.flag("closes", False),
        spec.strings("holding_adds", ()),
        spec.strings("holding_targets", ()),
        read_template(spec) if spec.has("template") else None,
        meet_m,
    )
    spec.done()
    return effect


def _teaching(arm: str, spec: Fields) -> TeachingLayout:
    places = spec.table("places")
    layout = TeachingLayout(
        arm,
        {
            name: _xy(places.numbers(name, 2, -MAX_COORDINATE_M, MAX_COORDINATE_M))
            for name in list(places.data)
        },
        spec.number("jitter_m", 0.0, 0.0, MAX_DISTANCE_M),
        spec.string("mirror", ""),
        spec.string("script", ""),
    )
    places.done()
    spec.done()
    return layout


def _xy(values: tuple[float, ...]) -> tuple[float, float]:
    return (values[0], values[1])

"""The one placement sampler: a scene and a seed give one layout, in every world.

The symbolic world, the MuJoCo world and the teacher all take their object positions from
:func:`draw_positions`. Positions are object centres (3,) m: z is the height at which the
object rests on the table. The draw, from ``numpy.random.default_rng(seed)``:

1. the objects that may stand in several areas are shuffled (one permutation), then dealt in
   that order: each goes to the first of its areas (as listed) that still has room (an area
   without a capacity always has room), after the objects that may stand in one area only
   took theirs; the caller may name the area of some objects (``areas_of``: the paper's
   single-arm trials put every bottle in one side area), which the capacity does not limit;
2. each object in declaration order stands at its fixed place (``at_m``, or one the caller
   gives in ``fixed_m``), or is drawn uniformly in its area, x then y, redrawn (up to
   ``max_tries`` times, then an :class:`~sas.errors.InputError`) while it stands closer to an
   object already placed than :func:`sas.scene.checks.least_distance_m` allows.

For the shipped pizza this is the draw the MuJoCo kitchen always made (two bottles a side,
pizza in the central area), so its layouts and traces did not change.

:func:`teaching_positions` gives where the objects stand while one arm demonstrates: the
scene's teaching layout of that arm if it has one (the pizza's: every bottle on the teacher's
side), else the same layout as every world's.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from sas.arrays import FloatArray
from sas.errors import InputError
from sas.scene.checks import least_distance_m
from sas.scene.model import ObjectSpec, Scene

#: How often an object is redrawn in its area before the layout is given up.
MAX_TRIES = 1000


def deal_areas(
    scene: Scene, rng: np.random.Generator, areas_of: Mapping[str, str] | None = None
) -> dict[str, str]:
    """The area of every drawn object (step 1 of the module docstring)."""
    drawn = [obj for obj in scene.objects.values() if obj.at_m is None]
    several = [obj for obj in drawn if len(obj.areas) > 1]
    order = [several[k] for k in rng.permutation(len(several))] if several else []
    wanted = dict(areas_of or {})
    for name, area in wanted.items():
        obj = scene.objects.get(name)
        if obj is None or area not in obj.areas:
            allowed = ", ".join(obj.areas) if obj is not None else "it is no object"
            raise InputError(f"{name} cannot stand in area {area!r} (its areas: {allowed})")
    dealt = {obj.name: obj.areas[0] for obj in drawn if len(obj.areas) == 1}
    dealt.update({name: area for name, area in wanted.items() if name not in dealt})
    count = dict.fromkeys(scene.areas, 0)
    for area in dealt.values():
        count[area] += 1
    for obj in order:
        if obj.name in dealt:
            continue
        room = next((a for a in obj.areas if _has_room(scene, a, count)), None)
        if room is None:
            raise InputError(
                f"scene {scene.source}: no area with room left for {obj.name} "
                f"(its areas: {', '.join(obj.areas)})"
            )
        dealt[obj.name] = room
        count[room] += 1
    return dealt


def all_in_area(scene: Scene, area: str | None) -> dict[str, str]:
    """``areas_of`` putting every object that may stand in ``area`` and in others there (the
    paper's single-arm trials: every bottle in the teaching arm's area); none for ``None``."""
    if area is None:
        return {}
    if area not in scene.areas:
        raise InputError(f"no area {area!r} in the scene (areas: {', '.join(scene.areas)})")
    return {o.name: area for o in scene.objects.values() if len(o.areas) > 1 and area in o.areas}


def draw_positions(
    scene: Scene,
    seed: int,
    areas_of: Mapping[str, str] | None = None,
    fixed_m: Mapping[str, FloatArray] | None = None,
    max_tries: int = MAX_TRIES,
) -> dict[str, FloatArray]:
    """Object centres (3,) m drawn from ``seed`` (module docstring), in declaration order.

    ``fixed_m`` keeps the (x, y) it gives for some objects (z becomes their resting height);
    the others are drawn around them.
    """
    rng = np.random.default_rng(seed)
    dealt = deal_areas(scene, rng, areas_of)
    given = {name: np.asarray(p, dtype=np.float64)[:2] for name, p in (fixed_m or {}).items()}
    unknown = [name for name in given if name not in scene.objects]
    if unknown:
        raise InputError(
            f"no object {', '.join(unknown)} in the scene (objects: {', '.join(scene.objects)})"
        )
    placed: dict[str, FloatArray] = {}
    for obj in scene.objects.values():
        place = given.get(obj.name, obj.at_m)
        if place is not None:
            height = scene.resting_height_m(obj.name)
            placed[obj.name] = np.array([float(place[0]), float(place[1]), height])
    for obj in scene.objects.values():
        if obj.name not in placed:
            placed[obj.name] = _draw_in(scene, obj, dealt[obj.name], rng, placed, max_tries)
    return {name: placed[name] for name in scene.objects}


def _has_room(scene: Scene, area: str, count: Mapping[str, int]) -> bool:
    capacity = scene.areas[area].capacity
    return capacity is None or count[area] < capacity


def _draw_in(
    scene: Scene,
    obj: ObjectSpec,
    area_name: str,
    rng: np.random.Generator,
    placed: Mapping[str, FloatArray],
    max_tries: int,
) -> FloatArray:
    area = scene.areas[area_name]
    height = scene.resting_height_m(obj.name)
    for _ in range(max_tries):
        candidate = np.array(
            [
                rng.uniform(area.min_m[0], area.max_m[0]),
                rng.uniform(area.min_m[1], area.max_m[1]),
                height,
            ]
        )
        if not overlaps(scene, obj.name, candidate, placed):
            return candidate
    raise InputError(
        f"scene {scene.source}: no room for {obj.name} in the {area_name} area after "
        f"{max_tries} tries"
    )


def overlaps(
    scene: Scene, name: str, position_m: FloatArray, placed: Mapping[str, FloatArray]
) -> bool:
    """Whether object ``name`` at ``position_m`` stands too close to an object in ``placed``
    (horizontal distances, :func:`sas.scene.checks.least_distance_m`)."""
    obj = scene.objects[name]
    for other, other_position in placed.items():
        if other == name:
            continue
        distance = float(np.linalg.norm(position_m[:2] - np.asarray(other_position)[:2]))
        if distance < least_distance_m(scene, obj, scene.objects[other]):
            return True
    return False


def teaching_positions(scene: Scene, arm: str, seed: int) -> dict[str, FloatArray]:
    """Object centres (3,) m while ``arm`` demonstrates (module docstring): the scene's
    teaching layout of ``arm``, each free object moved by up to its ``jitter_m`` per seed, else
    :func:`draw_positions`."""
    if arm not in scene.arms:
        raise InputError(f"unknown arm {arm!r} (arms: {', '.join(scene.arms)})")
    layout = scene.teaching.get(arm)
    if layout is None:
        return draw_positions(scene, seed)
    mirrored = bool(layout.mirror)
    if mirrored:
        layout = scene.teaching[layout.mirror]
    rng = np.random.default_rng(seed)
    positions = {}
    for obj in scene.objects.values():
        x, y = layout.places[obj.name]
        if obj.free:
            dx, dy = rng.uniform(-layout.jitter_m, layout.jitter_m, size=2)
            x, y = x + dx, y + dy
        # 0.0 - y, not -y: a place on the middle line stays at +0.0 when mirrored.
        positions[obj.name] = np.array(
            [x, 0.0 - y if mirrored else y, scene.resting_height_m(obj.name)]
        )
    return positions

"""The MuJoCo scene built from the scene model: the bare room (``robots/room.xml``: floor, table,
lights, cameras, the robot) and one body per object of the scene, through ``mujoco.MjSpec``.

Each object with a shape becomes a body at its drawn position: a free body (a free joint named
like it) or one fixed to the world; its shape one geom named like it (an open container: a
floor named like it and four walls ``<name>_wall_<k>``), its parts further geoms
``<name>_<part>``. Geoms that collide have contype 1 / conaffinity 3 (they also touch the
robot's hands, contype 2); parts that do not collide are in geom group 1, and parts shown by
a pour start transparent. The mass is the object's density times its geoms' volume, or its
``mass_kg`` spread over them by volume. Every (arm, graspable object) pair gets a weld, inactive
at start, which a grasp activates (:mod:`sas.sim.kitchen`).

For the shipped pizza this builds the same model the fixed kitchen file did, body for body
and geom for geom, so its traces did not change.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import mujoco
import numpy as np

from sas.arrays import FloatArray
from sas.errors import InputError
from sas.predicates.state import ShapeKind
from sas.resources import robot_file
from sas.robot.description import RobotDescription
from sas.scene import ObjectSpec, Scene, Shape

#: Collision bits of a scene's objects (module docstring).
OBJECT_CONTYPE = 1
OBJECT_CONAFFINITY = 3
#: The geom group of parts that are only seen.
VISUAL_GROUP = 1
_ROOM = "room.xml"
_ROBOT_INCLUDE = 'file="rodyman.xml"'


@dataclass(frozen=True)
class Table:
    """The room's table top: its height and its x, y extent (m)."""

    top_z_m: float
    x_m: tuple[float, float]
    y_m: tuple[float, float]

    def holds(self, position_m: FloatArray) -> bool:
        """Whether the (x, y) of ``position_m`` is over the table top."""
        x, y = float(position_m[0]), float(position_m[1])
        return self.x_m[0] <= x <= self.x_m[1] and self.y_m[0] <= y <= self.y_m[1]


def room_spec(robot: RobotDescription) -> mujoco.MjSpec:
    """The bare room with ``robot`` included."""
    text = robot_file(_ROOM).read_text(encoding="utf-8")
    if _ROBOT_INCLUDE not in text:
        raise InputError(f"{_ROOM} must include the robot with <include {_ROBOT_INCLUDE}/>")
    resolved = f'file="{robot.model_file.resolve()}"'
    return mujoco.MjSpec.from_string(text.replace(_ROBOT_INCLUDE, resolved))


def room_table(spec: mujoco.MjSpec) -> Table:
    """The table of the room (its box geom ``table``, in the world frame)."""
    geom = spec.geom("table")
    body = spec.body("table")
    if geom is None or body is None:
        raise InputError(f"{_ROOM} has no table (a body and a box geom named table)")
    centre = np.asarray(body.pos) + np.asarray(geom.pos)
    half = np.asarray(geom.size)
    return Table(
        float(centre[2] + half[2]),
        (float(centre[0] - half[0]), float(centre[0] + half[0])),
        (float(centre[1] - half[1]), float(centre[1] + half[1])),
    )


def scene_spec(
    robot: RobotDescription, scene: Scene, positions_m: Mapping[str, FloatArray]
) -> tuple[mujoco.MjSpec, Table]:
    """The room with ``robot`` and the objects of ``scene`` at ``positions_m`` (centres, (3,)
    m), and its table; :class:`InputError` for an object without a shape or a scene whose
    table is not the room's."""
    spec = room_spec(robot)
    table = room_table(spec)
    if abs(scene.table_height_m - table.top_z_m) > 1e-9:
        raise InputError(
            f"scene {scene.source}: table_height_m = {scene.table_height_m:g} but the MuJoCo "
            f"room's table top is at {table.top_z_m:g} m"
        )
    shapeless = [name for name, obj in scene.objects.items() if obj.shape is None]
    if shapeless:
        raise InputError(
            f"scene {scene.source}: object {', '.join(shapeless)} has no shape; the MuJoCo "
            f"world builds each object from its shape and size (docs/robot.md, The scene file)"
        )
    for obj in scene.objects.values():
        _add_object(spec, obj, positions_m[obj.name])
    for arm in robot.arms:
        for obj in scene.objects.values():
            if obj.graspable:
                _add_weld(spec, arm.name, arm.hand_body, obj.name)
    return spec, table


def _add_object(spec: mujoco.MjSpec, obj: ObjectSpec, position_m: FloatArray) -> None:
    assert obj.shape is not None
    body = spec.worldbody.add_body(name=obj.name, pos=np.asarray(position_m, dtype=float))
    if obj.free:
        body.add_freejoint(name=obj.name)
    pieces = [(obj.name, obj.shape, (0.0, 0.0, 0.0))]
    pieces += [(f"{obj.name}_{p.name}", p.shape, p.at_m) for p in obj.parts if p.collides]
    density = obj.density_kg_m3
    if obj.mass_kg is not None:
        density = obj.mass_kg / sum(_volume_m3(shape) for _, shape, _ in pieces)
    friction = obj.friction
    for name, shape, at_m in pieces:
        colour = obj.colour if name == obj.name else _part_colour(obj, name)
        for geom_name, kind, size, offset in _geoms(name, shape):
            geom = body.add_geom(
                name=geom_name,
                type=kind,
                size=size,
                pos=np.asarray(at_m) + offset,
                rgba=[*colour, 1.0],
                contype=OBJECT_CONTYPE,
                conaffinity=OBJECT_CONAFFINITY,
                density=density,
            )
            if friction is not None:
                geom.friction = list(friction)
    for part in obj.parts:
        if part.collides:
            continue
        for geom_name, kind, size, offset in _geoms(f"{obj.name}_{part.name}", part.shape):
            body.add_geom(
                name=geom_name,
                type=kind,
                size=size,
                pos=np.asarray(part.at_m) + offset,
                rgba=[*part.colour, 0.0 if part.shown_by else 1.0],
                contype=0,
                conaffinity=0,
                group=VISUAL_GROUP,
            )


def _part_colour(obj: ObjectSpec, geom_name: str) -> tuple[float, float, float]:
    return next(p.colour for p in obj.parts if f"{obj.name}_{p.name}" == geom_name)


def _geoms(name: str, shape: Shape) -> list[tuple[str, mujoco.mjtGeom, list[float], FloatArray]]:
    """The geoms (name, type, MuJoCo size, offset from the shape's centre) of a shape."""
    zero = np.zeros(3)
    if shape.kind in (ShapeKind.CYLINDER, ShapeKind.PLATE):
        size = [shape.radius_m, shape.height_m / 2, 0.0]
        return [(name, mujoco.mjtGeom.mjGEOM_CYLINDER, size, zero)]
    if shape.kind is ShapeKind.SPHERE:
        return [(name, mujoco.mjtGeom.mjGEOM_SPHERE, [shape.radius_m, 0.0, 0.0], zero)]
    hx, hy, hz = (s / 2 for s in shape.size_m)
    box = mujoco.mjtGeom.mjGEOM_BOX
    if shape.kind is ShapeKind.BOX:
        return [(name, box, [hx, hy, hz], zero)]
    half_wall = shape.wall_m / 2
    wall_hz = hz - half_wall
    wall_z = half_wall
    return [
        (name, box, [hx, hy, half_wall], np.array([0.0, 0.0, -hz + half_wall])),
        (f"{name}_wall_1", box, [half_wall, hy, wall_hz], np.array([hx - half_wall, 0, wall_z])),
        (f"{name}_wall_2", box, [half_wall, hy, wall_hz], np.array([half_wall - hx, 0, wall_z])),
        (f"{name}_wall_3", box, [hx, half_wall, wall_hz], np.array([0, hy - half_wall, wall_z])),
        (f"{name}_wall_4", box, [hx, half_wall, wall_hz], np.array([0, half_wall - hy, wall_z])),
    ]


def _volume_m3(shape: Shape) -> float:
    if shape.kind in (ShapeKind.CYLINDER, ShapeKind.PLATE):
        return math.pi * shape.radius_m**2 * shape.height_m
    if shape.kind is ShapeKind.SPHERE:
        return 4.0 / 3.0 * math.pi * shape.radius_m**3
    x, y, z = shape.size_m
    if shape.kind is ShapeKind.BOX:
        return x * y * z
    w = shape.wall_m
    return x * y * z - (x - 2 * w) * (y - 2 * w) * (z - w)


def _add_weld(spec: mujoco.MjSpec, arm: str, hand_body: str, obj: str) -> None:
    weld = spec.add_equality(
        name=f"{arm}_{obj}",
        type=mujoco.mjtEq.mjEQ_WELD,
        name1=hand_body,
        name2=obj,
        objtype=mujoco.mjtObj.mjOBJ_BODY,
        active=False,
    )
    data = np.zeros(len(weld.data))
    data[6] = 1.0  # identity relative quaternion until a grasp sets the real one
    data[10] = 1.0  # torque scale
    weld.data = data

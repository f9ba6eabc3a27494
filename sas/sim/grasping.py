"""Hand poses for an object standing on the table: a side grasp and a pour over a target.

Conventions (the hand frame of :mod:`sas.robot.description`): x is the approach direction,
y the finger closing direction, z = x cross y. A side grasp holds an upright object (a bottle,
a box, a ball) at its centre with x horizontal and z up, so the object's axis is the hand's z.
Pouring turns the hand about its approach axis by ``tilt_rad``; the object turns with it, and
its mouth (``spout_m`` along its axis from the centre: the scene's ``poured_onto`` binding's)
is put ``mouth_height_m`` above the target's centre.
"""

from __future__ import annotations

import numpy as np

from sas.arrays import FloatArray, length
from sas.errors import InputError
from sas.primitives.rotations import rotation_about_x, rotation_about_z
from sas.robot.ik import HandTarget, UnreachableTargetError, WholeBodyIK

#: Default tilt of a pour (rad): past the kitchen's 100 degree pouring angle.
POUR_TILT_RAD = float(np.deg2rad(115.0))
#: Default height (m) of the bottle's mouth above the pizza's centre while pouring.
POUR_MOUTH_HEIGHT_M = 0.14


def side_grasp_rotation(approach_m: FloatArray) -> FloatArray:
    """Hand rotation (3, 3) grasping an upright object along ``approach_m``'s horizontal part."""
    horizontal = np.array([approach_m[0], approach_m[1], 0.0], dtype=np.float64)
    norm = float(np.linalg.norm(horizontal))
    if norm < 1e-9:
        raise InputError("a side grasp needs an approach direction that is not vertical")
    x_axis = horizontal / norm
    z_axis = np.array([0.0, 0.0, 1.0])
    return np.column_stack([x_axis, np.cross(z_axis, x_axis), z_axis])


def approach_from(origin_m: FloatArray, object_m: FloatArray) -> FloatArray:
    """Horizontal unit approach direction (3,) from ``origin_m`` (e.g. a shoulder) to an object."""
    offset = np.asarray(object_m, dtype=np.float64) - np.asarray(origin_m, dtype=np.float64)
    offset[2] = 0.0
    norm = float(np.linalg.norm(offset))
    if norm < 1e-9:
        raise InputError("the object is straight above or below the approach origin")
    return np.asarray(offset / norm)


def clear_approach(
    origin_m: FloatArray,
    object_m: FloatArray,
    obstacles_m: list[FloatArray],
    corridor_m: float = 0.2,
    max_turn_rad: float = float(np.deg2rad(60.0)),
) -> FloatArray:
    """The horizontal approach (3,) to ``object_m`` whose corridor is clearest of obstacles.

    Candidates turn the direction from ``origin_m`` by up to ``max_turn_rad`` either way (15
    degree steps); each is scored by the smallest horizontal distance from an obstacle centre
    to the segment the hand sweeps (``corridor_m`` back from the object), ties broken toward
    the straight direction. With no obstacles this is :func:`approach_from`.
    """
    straight = approach_from(origin_m, object_m)
    target = np.asarray(object_m, dtype=np.float64)
    best, best_score = straight, -np.inf
    for turn in np.linspace(
        -max_turn_rad, max_turn_rad, 2 * round(np.rad2deg(max_turn_rad) / 15) + 1
    ):
        c, s = np.cos(turn), np.sin(turn)
        direction = np.array(
            [c * straight[0] - s * straight[1], s * straight[0] + c * straight[1], 0.0]
        )
        score = min(
            (_distance_to_segment(o, target - corridor_m * direction, target) for o in obstacles_m),
            default=np.inf,
        )
        score -= 1e-3 * abs(turn)
        if score > best_score:
            best, best_score = direction, score
    return best


def _distance_to_segment(point_m: FloatArray, start_m: FloatArray, end_m: FloatArray) -> float:
    """Horizontal distance (m) from a point to a segment."""
    p, a, b = (np.asarray(v, dtype=np.float64)[:2] for v in (point_m, start_m, end_m))
    # np.clip and np.linalg.norm's numbers without their wrappers: asked for every obstacle
    # and turn at each segment's start
    along = min(max(float((p - a) @ (b - a)) / max(float((b - a) @ (b - a)), 1e-12), 0.0), 1.0)
    return length(p - (a + along * (b - a)))


def pour_hand_pose(
    grasp_rotation: FloatArray,
    pizza_m: FloatArray,
    spout_m: float,
    tilt_rad: float = POUR_TILT_RAD,
    mouth_height_m: float = POUR_MOUTH_HEIGHT_M,
    heading_rad: float = 0.0,
) -> tuple[FloatArray, FloatArray]:
    """Hand position (3,) m and rotation (3, 3) pouring an object held by a side grasp.

    ``grasp_rotation`` is the hand rotation the object was grasped with, upright and at its
    centre; the hand is turned by ``heading_rad`` about the vertical, then by ``tilt_rad``
    about its approach axis, and placed so that the tilted object's mouth (``spout_m`` from its
    centre along its axis) is above ``pizza_m``.
    """
    hand_rotation = rotation_about_z(heading_rad) @ grasp_rotation @ rotation_about_x(tilt_rad)
    bottle_axis = (hand_rotation @ grasp_rotation.T)[:, 2]
    mouth = np.asarray(pizza_m, dtype=np.float64) + np.array([0.0, 0.0, mouth_height_m])
    return mouth - spout_m * bottle_axis, hand_rotation


def reachable_pour_pose(
    ik: WholeBodyIK,
    q0: FloatArray,
    arm: str,
    grasp_rotation: FloatArray,
    pizza_m: FloatArray,
    origin_m: FloatArray,
    spout_m: float,
    obstacles_m: tuple[FloatArray, ...] = (),
    clearance_m: float = 0.1,
    turns_rad: tuple[float, ...] = tuple(np.deg2rad([0.0, 30.0, -30.0, 60.0, -60.0])),
) -> tuple[FloatArray, FloatArray]:
    """A pour pose of ``arm`` that the IK reaches from ``q0`` with no null-space task violated.

    The hand first faces the pizza from ``origin_m`` (the arm's shoulder: the natural way to
    pour), then turns by each of ``turns_rad`` about the vertical; both tilt directions are
    tried. Poses whose hand comes within ``clearance_m`` (horizontally) of an obstacle centre
    are skipped; the first remaining pose that converges is returned,
    :class:`UnreachableTargetError` if none does.
    """
    facing = approach_from(origin_m, pizza_m)
    grasp_x = grasp_rotation[:, 0]
    base = float(np.arctan2(facing[1], facing[0]) - np.arctan2(grasp_x[1], grasp_x[0]))
    for heading in (base + turn for turn in turns_rad):
        for tilt in (POUR_TILT_RAD, -POUR_TILT_RAD):
            position, rotation = pour_hand_pose(
                grasp_rotation, pizza_m, spout_m, tilt, heading_rad=heading
            )
            if any(np.linalg.norm((position - o)[:2]) < clearance_m for o in obstacles_m):
                continue
            report = ik.solve(q0, {arm: HandTarget(position, rotation)}).report
            if report.converged and not report.violations:
                return position, rotation
    raise UnreachableTargetError(
        f"no pour pose of the {arm} arm over {np.round(pizza_m, 3)} reached"
    )

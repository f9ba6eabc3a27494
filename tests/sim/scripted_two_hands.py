"""The shipped handover task's two-arm parts done by a script in MuJoCo, for the tests: a
handover of the cup over the central area (the receiver closes 5 cm above the giver's grip,
from the other side, then the giver opens) and a two-handed carry of the tray onto the stand
(both hands at its short ends, the right one coupled to the left), through the whole-body
controller and the kitchen's welds only (no learned primitives)."""

from __future__ import annotations

import numpy as np

from sas.arrays import FloatArray
from sas.sim.grasping import approach_from, side_grasp_rotation
from sas.sim.mujoco_world import MujocoWorld
from tests.sim.scripted_pour import hold

#: Where the two hands meet for a handover (the scene's meet_m), and how far above the giver's
#: grip the receiver closes on the cup's axis (m).
MEET_M = np.array([0.45, 0.0, 1.0])
RECEIVER_ABOVE_M = 0.05
LIFT_M = np.array([0.0, 0.0, 0.12])


def go(world: MujocoWorld, arm: str, position_m: FloatArray, rotation: FloatArray) -> float:
    """Drive ``arm``'s hand to a pose for 2.5 s; returns the hand's distance from it (m)."""
    kitchen, controller = world.kitchen, world.controller
    controller.set_target(arm, position_m, rotation)
    start = kitchen.time_s
    while kitchen.time_s - start < 2.5:
        world.advance(world.control_period_s)
    return float(np.linalg.norm(kitchen.hand_pose(arm).position_m - position_m))


def hand_over_cup(world: MujocoWorld) -> list[tuple[str, ...]]:
    """Left takes the cup, meets right over the central area, right closes, left opens and
    withdraws; returns who held the cup after each of the three grip commands."""
    kitchen = world.kitchen
    cup = kitchen.positions()["cup"]
    taking = side_grasp_rotation(approach_from(world._shoulders["left"], cup))
    giving = side_grasp_rotation(np.array([0.3, -1.0, 0.0]))
    receiving = side_grasp_rotation(np.array([0.3, 1.0, 0.0]))
    go(world, "left", cup + LIFT_M, taking)
    go(world, "left", cup, taking)
    holders = []
    kitchen.set_gripper("left", closed=True)
    holders.append(kitchen.holders("cup"))
    hold(kitchen, world.controller, 0.3)
    go(world, "left", cup + LIFT_M, taking)
    go(world, "left", MEET_M, giving)
    grip = kitchen.positions()["cup"] + np.array([0.0, 0.0, RECEIVER_ABOVE_M])
    go(world, "right", grip + np.array([0.0, -0.12, 0.0]), receiving)
    go(world, "right", grip, receiving)
    kitchen.set_gripper("right", closed=True)
    holders.append(kitchen.holders("cup"))
    hold(kitchen, world.controller, 0.3)
    kitchen.set_gripper("left", closed=False)
    holders.append(kitchen.holders("cup"))
    hold(kitchen, world.controller, 0.3)
    go(world, "left", MEET_M + np.array([-0.1, 0.2, 0.0]), giving)
    return holders


def put_cup_on_mat(world: MujocoWorld) -> None:
    """The right hand, holding the cup 5 cm above its centre, sets it on the mat and lets go."""
    kitchen = world.kitchen
    mat = kitchen.positions()["mat"]
    rotation = kitchen.hand_pose("right").rotation()
    resting = kitchen.scene.resting_height_m("cup") - mat[2] + 0.005
    go(world, "right", mat + np.array([0.0, 0.0, 0.2]), rotation)
    go(world, "right", mat + np.array([0.0, 0.0, resting + RECEIVER_ABOVE_M]), rotation)
    kitchen.set_gripper("right", closed=False)
    hold(kitchen, world.controller, 1.0)
    go(world, "right", mat + np.array([0.0, 0.0, 0.2]), rotation)


def grip_tray(world: MujocoWorld) -> tuple[FloatArray, FloatArray]:
    """Both hands close on the tray's short ends (left on +y, right on -y); returns where the
    left hand gripped (3,) m and its rotation (3, 3)."""
    kitchen, controller = world.kitchen, world.controller
    tray = kitchen.positions()["tray"]
    shape = kitchen.scene.objects["tray"].shape
    assert shape is not None
    side = np.array([0.0, shape.size_m[1] / 2, 0.0])
    left = side_grasp_rotation(np.array([0.0, -1.0, 0.0]))
    right = side_grasp_rotation(np.array([0.0, 1.0, 0.0]))
    controller.set_target("right", tray - side + LIFT_M, right)
    go(world, "left", tray + side + LIFT_M, left)
    controller.set_target("right", tray - side, right)
    go(world, "left", tray + side, left)
    kitchen.set_gripper("left", closed=True)
    kitchen.set_gripper("right", closed=True)
    hold(kitchen, controller, 0.3)
    return tray + side, left


def carry_tray(world: MujocoWorld) -> tuple[tuple[str, ...], list[tuple[float, float]]]:
    """Both hands grip the tray, the right follows the left while it lifts the tray, carries
    it over the stand and lowers it; both open. Returns who held the tray once both closed and
    the coupling errors (m, rad) of every control step of the carry."""
    kitchen, controller = world.kitchen, world.controller
    tray = kitchen.positions()["tray"]
    grip, rotation = grip_tray(world)
    holders = kitchen.holders("tray")
    world.follow("right", "left")
    stand = kitchen.positions()["stand"]
    shift = np.array([stand[0] - tray[0], stand[1] - tray[1], 0.0])
    objects = kitchen.scene.objects
    down = stand[2] + objects["stand"].half_height_m + objects["tray"].half_height_m + 0.005
    errors = []
    for waypoint in (LIFT_M, shift + LIFT_M, shift + np.array([0.0, 0.0, down - tray[2]])):
        controller.set_target("left", grip + waypoint, rotation)
        start = kitchen.time_s
        while kitchen.time_s - start < 2.5:
            world.advance(world.control_period_s)
            errors.append(world.coupling_error("right"))
    world.hold_arm("right")
    world.hold_arm("left")
    kitchen.set_gripper("left", closed=False)
    kitchen.set_gripper("right", closed=False)
    hold(kitchen, controller, 1.0)
    return holders, errors

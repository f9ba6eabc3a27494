"""Counting contacts between the arms and against the objects: the pair-kind table the monitor
looks contacts up in says what the geoms' sides say, and the counts follow MuJoCo's contacts."""

from __future__ import annotations

import itertools

import mujoco
import numpy as np

from sas.execution.withdrawal import Withdrawals
from sas.resources import shipped_ltm
from sas.scene import draw_positions, load_scene
from sas.sim.contacts import (
    ARM_A,
    ARM_B,
    ARM_OBJECT_PAIR,
    ARMS_PAIR,
    OBJECT,
    OTHER_PAIR,
    ArmContactMonitor,
    pair_kinds,
)
from sas.sim.kitchen import KitchenSim
from sas.sim.mujoco_world import MujocoWorld

PIZZA_SCENE = load_scene(shipped_ltm("pizza.scene.toml"))


def _kind_by_sides(first: int, second: int) -> int:
    """The reference rule: the two arms in either order, or an arm and an object."""
    sides = {first, second}
    if sides == {ARM_A, ARM_B}:
        return ARMS_PAIR
    if OBJECT in sides and sides & {ARM_A, ARM_B}:
        return ARM_OBJECT_PAIR
    return OTHER_PAIR


def test_the_pair_table_classifies_every_pair_of_sides() -> None:
    side = np.array([0, ARM_A, ARM_B, OBJECT, ARM_A, OBJECT])
    kinds = pair_kinds(side)
    for i, j in itertools.product(range(len(side)), repeat=2):
        assert kinds[i, j] == _kind_by_sides(int(side[i]), int(side[j])), (i, j)


def _reference(data: mujoco.MjData, side: np.ndarray) -> tuple[int, bool, float]:
    """Arm-against-arm contacts, whether an arm touches an object, and the deepest arm-against-
    arm penetration (0 if none), contact by contact."""
    kinds = [
        _kind_by_sides(int(side[data.contact.geom[k, 0]]), int(side[data.contact.geom[k, 1]]))
        for k in range(data.ncon)
    ]
    depths = [-float(data.contact.dist[k]) for k in range(data.ncon) if kinds[k] == ARMS_PAIR]
    return kinds.count(ARMS_PAIR), ARM_OBJECT_PAIR in kinds, max(depths, default=0.0)


def test_the_counts_follow_the_contacts_step_by_step() -> None:
    kitchen = KitchenSim.build(draw_positions(PIZZA_SCENE, 0), seed=0)
    world = MujocoWorld(kitchen, {}, None)
    world.withdrawals = Withdrawals(world, {})  # the hands are driven here
    model, data = kitchen.model, kitchen.data
    roots = {arm.name: int(model.joint(arm.joints[0]).bodyid[0]) for arm in kitchen.robot.arms}
    objects = tuple(model.body(name).id for name in kitchen.objects)
    probe = ArmContactMonitor(model, roots, objects)
    side = np.zeros(model.ngeom, dtype=np.int64)
    for body_side, arm in zip((ARM_A, ARM_B), roots, strict=True):
        side[np.isin(model.geom_bodyid, probe.bodies[arm])] = body_side
    side[np.isin(model.geom_bodyid, objects)] = OBJECT
    meeting = np.array([0.42, 0.0, 1.05])
    for arm in roots:
        world.set_hand_target(arm, meeting, world.commanded_hand_pose(arm)[1])
    arm_steps = object_steps = 0
    deepest = 0.0
    for _ in range(250):  # mostly the same pairs from step to step: the monitor's shortcut
        world.advance(world.control_period_s)
        count, touching_object, depth = _reference(data, side)
        assert probe.update(data) == count
        deepest = max(deepest, depth)
        assert probe.max_penetration_m == deepest
        arm_steps += count > 0
        object_steps += touching_object
    assert arm_steps > 0  # the hands met
    assert probe.contact_steps == arm_steps
    assert probe.object_contact_steps == object_steps

"""Two hands on one object in MuJoCo: a second grasp welds a held object to the other hand too,
a handover leaves it welded to the receiver only, and two coupled hands carry a tray without
tearing it between their welds (scripted motions on the shipped handover scene)."""

from __future__ import annotations

import numpy as np
import pytest

from sas.resources import shipped_ltm
from sas.scene import load_scene
from sas.sim.kitchen import KitchenSim
from sas.sim.mujoco_world import MujocoWorld
from tests.sim.scripted_two_hands import carry_tray, go, grip_tray, hand_over_cup, put_cup_on_mat


def _world(seed: int) -> MujocoWorld:
    scene = load_scene(shipped_ltm("handover.scene.toml"))
    return MujocoWorld(KitchenSim.build(seed=seed, scene=scene), {})


@pytest.mark.parametrize("seed", [1, 2])
def test_a_handover_passes_the_cup_from_one_weld_to_the_other_without_the_arms_touching(
    seed: int,
) -> None:
    world = _world(seed)
    holders = hand_over_cup(world)
    assert holders == [("left",), ("left", "right"), ("right",)]
    facts = world.facts()
    assert "right.cup.taken" in facts and "left.hand.free" in facts
    assert "left.cup.taken" not in facts
    put_cup_on_mat(world)
    facts = world.facts()
    assert {"cup.on.mat", "left.hand.free", "right.hand.free"} <= facts
    assert world.contacts.episodes == 0


def test_the_cup_stays_in_the_air_while_the_receiver_alone_holds_it() -> None:
    world = _world(1)
    hand_over_cup(world)
    before = world.object_position("cup")
    world.advance(1.0)
    assert np.linalg.norm(world.object_position("cup") - before) < 0.005
    assert world.kitchen.held("right") == "cup"


def test_an_object_collides_with_the_robot_again_only_once_no_hand_holds_it() -> None:
    world = _world(1)
    kitchen = world.kitchen
    model = kitchen.model
    geoms = np.flatnonzero(model.geom_bodyid == model.body("tray").id)
    free = model.geom_conaffinity[geoms].copy()
    grip_tray(world)
    held = model.geom_conaffinity[geoms].copy()
    kitchen.set_gripper("left", closed=False)
    assert (model.geom_conaffinity[geoms] == held).all() and (held != free).all()
    assert kitchen.holders("tray") == ("right",)
    kitchen.set_gripper("right", closed=False)
    assert (model.geom_conaffinity[geoms] == free).all()
    assert kitchen.holders("tray") == ()


def test_two_coupled_hands_carry_the_tray_onto_the_stand_keeping_their_relative_pose() -> None:
    world = _world(3)
    holders, errors = carry_tray(world)
    assert holders == ("left", "right")
    position_m, angle_rad = np.array(errors).max(axis=0)
    assert position_m < 0.003 and angle_rad < np.deg2rad(1.0)
    assert {"tray.on.stand", "left.hand.free", "right.hand.free"} <= world.facts()
    assert world.contacts.episodes == 0


def test_without_coupling_the_still_hand_tears_the_tray_between_the_welds() -> None:
    world = _world(3)
    kitchen = world.kitchen
    grip, rotation = grip_tray(world)
    before = kitchen.hand_pose("right").position_m - kitchen.hand_pose("left").position_m
    go(world, "left", grip + np.array([0.0, 0.0, 0.12]), rotation)
    after = kitchen.hand_pose("right").position_m - kitchen.hand_pose("left").position_m
    assert np.linalg.norm(after - before) > 0.03

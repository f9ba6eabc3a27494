"""While both arms work, an idle arm leaves the pizza's space and waits at its home; the space
over the pizza is what the arms' bodies contend for (sas.execution.shared_area)."""

from __future__ import annotations

import numpy as np

from sas.execution.withdrawal import Withdrawals
from sas.resources import shipped_ltm
from sas.scene import draw_positions, load_scene
from sas.sim.kitchen import KitchenSim
from sas.sim.mujoco_world import MujocoWorld
from sas.sim.work_areas import WorkAreas

SEED = 82  # the pizza at the inner edge of the central area, the oil next to it

PIZZA_SCENE = load_scene(shipped_ltm("pizza.scene.toml"))

PIZZA = "pizza"


def _world(arms: tuple[str, ...]) -> MujocoWorld:
    scene = load_scene(shipped_ltm("pizza.scene.toml"))
    kitchen = KitchenSim.build(draw_positions(PIZZA_SCENE, SEED), seed=SEED)
    return MujocoWorld(kitchen, {}, arms, work_areas=WorkAreas.of_scene(scene, arms))


def _run(world: MujocoWorld, seconds: float) -> None:
    for _ in range(round(seconds / world.control_period_s)):
        world.advance(world.control_period_s)


def test_an_idle_arm_over_the_pizza_leaves_it_and_waits_at_home() -> None:
    world = _world(("left", "right"))
    assert [spot.name for spot in world.shared_area.spots] == [PIZZA]
    homes = dict(world.withdrawals.homes)
    world.withdrawals = Withdrawals(world, {})  # first drive the left hand by hand
    pizza = world.object_position(PIZZA)
    rotation = world.commanded_hand_pose("left")[1]
    world.set_hand_target("left", pizza + np.array([0.0, 0.05, 0.20]), rotation)
    _run(world, 1.5)
    assert world.shared_area.occupied_by("left")
    world.withdrawals = Withdrawals(world, homes)  # now it is an idle arm among two
    _run(world, 3.0)
    assert not world.shared_area.occupied_by("left")
    hand = world.measured_hand_position("left")
    assert float(np.linalg.norm(hand - np.array(homes["left"]))) < 0.02
    assert world.contacts.episodes == 0


def test_a_lone_arm_has_no_shared_space_and_stays_where_it_is() -> None:
    world = _world(("left",))
    assert world.shared_area.spots == () and world.withdrawals.homes == {}
    start = world.measured_hand_position("left")
    _run(world, 0.5)
    assert float(np.linalg.norm(world.measured_hand_position("left") - start)) < 0.01

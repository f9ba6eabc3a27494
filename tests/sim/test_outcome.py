"""Success from physics: where the bottles are after a run, not what the facts say."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from sas.executive import Executive, ExecutiveConfig, run_until_done
from sas.ltm import LTM, load_ltm
from sas.resources import shipped_ltm
from sas.scene import load_scene
from sas.sim.mujoco_world import MujocoWorld
from sas.sim.outcome import physical_failures, required_toppings
from sas.world.factory import WorldRequest, make_world
from tests.experiment.learned_task import seed_with, teach_topping

TABLE_Y_M = (-0.6, 0.6)  # the room's table top


@pytest.fixture(scope="module")
def learned(tmp_path_factory: pytest.TempPathFactory) -> LTM:
    return load_ltm(teach_topping(tmp_path_factory.mktemp("learned"), seed=3))


def _world(ltm: LTM, seed: int) -> MujocoWorld:
    scene = load_scene(shipped_ltm("pizza.scene.toml"))
    world = make_world("mujoco", WorldRequest(ltm, scene, seed, ("left",)))
    assert isinstance(world, MujocoWorld)
    return world


def _tip(world: MujocoWorld, bottle: str, angle_rad: float) -> None:
    """Lay ``bottle`` at ``angle_rad`` from upright about the world x axis, where it stands."""
    model, data = world.kitchen.model, world.kitchen.data
    qpos = model.jnt_qposadr[model.body(bottle).jntadr[0]]
    data.qpos[qpos + 3 : qpos + 7] = [math.cos(angle_rad / 2), math.sin(angle_rad / 2), 0, 0]
    mujoco.mj_forward(model, data)


def test_the_toppings_a_task_needs_are_read_from_its_postcondition() -> None:
    atoms = {"tomato.used", "oil.used", "left.hand.free", "pizza.used"}
    bottles = ("tomato", "oil", "cheese", "basil")
    assert required_toppings(atoms, bottles) == {"tomato", "oil"}


def test_a_run_that_put_its_bottle_back_succeeds(learned: LTM) -> None:
    world = _world(learned, seed_with("tomato", "left"))
    executive = Executive(learned, world, ExecutiveConfig(arms=("left",)), "add(left,tomato)")
    result = run_until_done(executive, executive.config.period_s, 3000)
    assert result.status.value == "done", result.reason
    assert physical_failures(world, {"tomato"}) == ()


def test_an_untouched_scene_fails_for_the_missing_pour_only(learned: LTM) -> None:
    world = _world(learned, 0)
    assert physical_failures(world, {"tomato", "basil"}) == (
        "not poured onto the pizza: basil, tomato",
    )
    assert physical_failures(world, ()) == ()


def test_a_bottle_moved_tipped_or_dropped_fails_with_its_reason(learned: LTM) -> None:
    world = _world(learned, 0)
    start = world.object_position("oil")
    world.move_object("oil", start + np.array([0.05, 0.0, 0.0]))
    (reason,) = physical_failures(world, ())
    assert reason.startswith("oil stands 5.0 cm from where it was taken")

    world = _world(learned, 0)
    _tip(world, "cheese", math.pi / 2)
    reasons = physical_failures(world, ())
    assert any(r.startswith("cheese is not upright") for r in reasons), reasons

    world = _world(learned, 0)
    world.move_object("basil", np.array([0.5, TABLE_Y_M[1] + 0.2, 0.0]))  # beside the table
    reasons = physical_failures(world, ())
    assert any(r.startswith("basil is on the floor") for r in reasons), reasons


def test_an_arm_contact_fails_the_run(learned: LTM) -> None:
    world = _world(learned, 0)
    world.contacts.episodes = 2
    assert physical_failures(world, ()) == ("the arms touched each other (2 contact episodes)",)

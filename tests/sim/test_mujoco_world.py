"""The MuJoCo world executing a learned task: facts from physics, re-targeting, refusals, contacts.

The learned LTM is taught in the test by the real teaching pipeline (one topping, one arm); the
runs assert what the physics says (welds, poured toppings, where the bottle ends up), never
what the executive intended.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from sas.execution.behaviours import PrimitiveMotion
from sas.execution.withdrawal import Withdrawals
from sas.executive import Executive, ExecutiveConfig, run_until_done
from sas.executive.timeline import Timeline
from sas.language.ast import Const, PrimitiveKind, TrueCond
from sas.ltm import LTM, load_ltm, ltm_from_text
from sas.ltm.learned import learned_parameters
from sas.primitives.rotations import rotation_about_z
from sas.resources import shipped_ltm
from sas.scene import load_scene
from sas.sim.factory import from_request
from sas.sim.mujoco_world import MujocoWorld
from sas.world.factory import WorldRequest, make_world
from sas.world.protocol import BehaviourSpec, BehaviourStatus, World
from tests.experiment.learned_task import seed_with, teach_topping

TASK = "add(left,tomato)"

PIZZA = "pizza"


@pytest.fixture(scope="module")
def learned(tmp_path_factory: pytest.TempPathFactory) -> LTM:
    return load_ltm(teach_topping(tmp_path_factory.mktemp("learned"), seed=3))


@pytest.fixture(scope="module")
def tomato_left_seed() -> int:
    return seed_with("tomato", "left")


def _world(ltm: LTM, seed: int, arms: tuple[str, ...] | None = ("left",)) -> MujocoWorld:
    scene = load_scene(shipped_ltm("pizza.scene.toml"))
    world = make_world("mujoco", WorldRequest(ltm, scene, seed, arms))
    assert isinstance(world, MujocoWorld)
    return world


def _spec(
    node_id: int, task: str, arm: str, target: str, kind: PrimitiveKind | None
) -> BehaviourSpec:
    return BehaviourSpec(
        node_id,
        task,
        arm,
        (target,),
        kind,
        kind.value if kind else "take",
        target,
        None,
        TrueCond(),
    )


def _advance_until_done(world: MujocoWorld, arm: str, limit_s: float) -> BehaviourStatus:
    end = world.time_s() + limit_s
    while world.status(arm) is BehaviourStatus.RUNNING and world.time_s() < end:
        world.advance(world.control_period_s)
    return world.status(arm)


def test_the_world_is_registered_and_implements_the_protocol(learned: LTM) -> None:
    world = _world(learned, 0)
    assert isinstance(world, World)
    assert world.arms == ("left",)
    assert world.facts() == {"left.hand.free"}
    changes = world.changes()
    assert set(changes.positions_m) == {"left", PIZZA, "tomato", "oil", "cheese", "basil"}
    assert world.changes().empty  # nothing moved since
    with pytest.raises(Exception, match="fixed rate"):
        world.advance(None)


def test_a_learned_topping_is_executed_and_its_facts_come_from_physics(
    learned: LTM, tomato_left_seed: int
) -> None:
    world = _world(learned, tomato_left_seed)
    start_m = world.object_position("tomato")
    executive = Executive(learned, world, ExecutiveConfig(arms=("left",)), TASK)
    timeline = Timeline()
    result = run_until_done(executive, executive.config.period_s, 3000, timeline.add)
    assert result.status.value == "done", result.reason
    kitchen = world.kitchen
    assert kitchen.used == {"tomato"}  # poured over the pizza, as the physics saw it
    assert kitchen.model.geom_rgba[kitchen.model.geom("pizza_tomato_topping").id, 3] == 1.0
    assert kitchen.held("left") is None and "left.hand.free" in world.facts()
    end_m = world.object_position("tomato")
    assert np.linalg.norm(end_m[:2] - start_m[:2]) < 0.03  # put back where it was taken
    assert kitchen.bottle_tilt_rad("tomato") < np.deg2rad(10.0)  # standing
    tasks = [entry.task for entry in timeline.of_arm("left")]
    subtasks = [t.split("),")[0].split("subtask(")[1] for t in tasks]
    order = [s for k, s in enumerate(subtasks) if k == 0 or s != subtasks[k - 1]]
    assert order == ["left,take,tomato", "left,pour,tomato", "left,place,tomato"]
    assert world.contacts.episodes == 0


def test_taken_is_read_from_the_weld_not_from_the_command(learned: LTM) -> None:
    world = _world(learned, 0)
    world.start(_spec(90, "segment(grasp,1)", "left", "tomato", PrimitiveKind.GRASP))
    status = _advance_until_done(world, "left", 2.0)
    assert status is BehaviourStatus.FAILURE
    assert "closed on nothing" in world.failure_reason("left")
    assert world.facts() == {"left.hand.free"}


def test_a_goal_in_the_target_frame_follows_the_object(learned: LTM, tomato_left_seed: int) -> None:
    """Moving the bottle during the reach moves the segment's frame, and the hand ends at the
    taught goal relative to where the bottle is now, not where it was."""
    world = _world(learned, tomato_left_seed)
    reach = next(p for p in learned.primitives if p.kind is PrimitiveKind.FOA)
    assert reach.target == Const("tomato")
    goal_local = learned_parameters(learned)[f"{reach.ref}.position"].goal
    spec = BehaviourSpec(
        91, "reach", "left", ("tomato",), PrimitiveKind.FOA, "foa", "tomato", reach.ref, TrueCond()
    )
    world.start(spec)
    for _ in range(30):
        world.advance(world.control_period_s)
    behaviour = world.behaviour("left")
    assert isinstance(behaviour, PrimitiveMotion)
    old_goal = behaviour.frame.to_world(goal_local)
    shift = np.array([0.04, -0.03, 0.0])
    world.move_object("tomato", world.object_position("tomato") + shift)
    world.advance(world.control_period_s)
    np.testing.assert_allclose(behaviour.frame.origin_m, world.object_position("tomato"), atol=1e-9)
    assert _advance_until_done(world, "left", 10.0) is BehaviourStatus.SUCCESS
    new_goal = (
        world.object_position("tomato") + rotation_about_z(behaviour.frame.yaw_rad) @ goal_local
    )
    hand = world.measured_hand_position("left")
    assert np.linalg.norm(hand - new_goal) < 0.01
    assert np.linalg.norm(hand - old_goal) > 0.04


def test_a_bottle_in_the_other_arms_area_is_refused_while_both_arms_work(learned: LTM) -> None:
    seed = seed_with("tomato", "right")
    world = _world(learned, seed, arms=None)
    world.start(_spec(92, "segment(take,1)", "left", "tomato", PrimitiveKind.GRASP))
    assert world.status("left") is BehaviourStatus.FAILURE
    assert "right area" in world.failure_reason("left")
    alone = _world(learned, seed, arms=("left",))
    alone.start(_spec(92, "segment(take,1)", "left", "tomato", PrimitiveKind.GRASP))
    assert alone.status("left") is BehaviourStatus.RUNNING  # a lone arm works everywhere


def test_a_leaf_without_learned_primitives_is_refused_with_a_reason(learned: LTM) -> None:
    world = _world(learned, 0)
    world.start(_spec(93, "subtask(left,take,oil)", "left", "oil", None))
    assert world.status("left") is BehaviourStatus.FAILURE
    assert "not learned" in world.failure_reason("left")


def test_arm_against_arm_contacts_are_counted(learned: LTM) -> None:
    world = _world(learned, 0, arms=None)
    world.withdrawals = Withdrawals(world, {})  # the idle arms are driven by hand here
    meeting = np.array([0.42, 0.0, 1.05])
    left_rotation = world.commanded_hand_pose("left")[1]
    right_rotation = world.commanded_hand_pose("right")[1]
    world.set_hand_target("left", meeting, left_rotation)
    world.set_hand_target("right", meeting, right_rotation)
    for _ in range(300):
        world.advance(world.control_period_s)
    assert world.contacts.episodes >= 1 and world.contacts.contact_steps > 0


def test_sas_run_world_mujoco_runs_the_learned_task(
    learned: LTM, tomato_left_seed: int, tmp_path: Path
) -> None:
    from sas.cli.main import main

    source = next(iter(learned.sources))
    video = tmp_path / "run.mp4"
    status = main(
        [
            "run",
            source,
            "--world",
            "mujoco",
            "--arms",
            "left",
            "--seed",
            str(tomato_left_seed),
            "--task",
            TASK,
            "--quiet",
            "--video",
            str(video),
        ]
    )
    assert status == 0
    import imageio.v3 as iio

    frames = iio.imread(video)
    assert frames.shape[0] >= 90  # ~10 s at 10 frames per simulated second
    assert frames.shape[1:] == (480, 640, 3)


def test_from_request_refuses_objects_the_kitchen_lacks() -> None:
    ltm = ltm_from_text(
        "arms left. objects salt.\nschema(subtask(left,take,salt), <>, left.salt.taken).\n",
        "<salt>",
    )
    scene = load_scene(shipped_ltm("pizza.scene.toml"))
    with pytest.raises(Exception, match="no salt"):
        from_request(WorldRequest(ltm, scene, 0, None))

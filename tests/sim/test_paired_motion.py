"""A two-arm behaviour on the MuJoCo robot: the handover, the two-handed lift and the carry of
the shipped handover task, each one PairedMotion of a paired primitive fitted from straight-line
demonstrations (tests/sim/straight_pairs.py), started on both arms through the World protocol
and judged from the physics."""

from __future__ import annotations

import numpy as np
import pytest

from sas.language.ast import PrimitiveKind, TrueCond
from sas.resources import shipped_ltm
from sas.scene import load_scene
from sas.sim.grasping import approach_from, side_grasp_rotation
from sas.sim.kitchen import KitchenSim
from sas.sim.mujoco_world import MujocoWorld
from sas.world.protocol import BehaviourSpec, BehaviourStatus
from tests.sim import straight_pairs
from tests.sim.scripted_pour import hold
from tests.sim.scripted_two_hands import go, put_cup_on_mat

HANDOVER = ("subtask(both(left,right),handover,cup)", "handover", "h", ("cup",))
LIFT = ("subtask(both(left,right),lift,tray)", "lift", "l", ("tray",))
CARRY = ("subtask(both(left,right),carry,tray,stand)", "carry", "c", ("tray", "stand"))


def _world(seed: int) -> MujocoWorld:
    scene = load_scene(shipped_ltm("handover.scene.toml"))
    objects = scene.objects
    rest_m = objects["stand"].half_height_m + objects["tray"].half_height_m + 0.005
    pairs = {
        "h": straight_pairs.handover(),
        "l": straight_pairs.lift_tray(),
        "c": straight_pairs.carry_tray(rest_m),
        "off": straight_pairs.lift_tray(np.array([-0.10, 0.0, 0.05])),
    }
    return MujocoWorld(KitchenSim.build(seed=seed, scene=scene), {}, pairs=pairs)


def _spec(leaf: tuple[str, str, str, tuple[str, ...]], kind: PrimitiveKind | None) -> BehaviourSpec:
    task, action, ref, objects = leaf
    return BehaviourSpec(
        7, task, "left", objects, kind, action, objects[-1], ref, TrueCond(), followers=("right",)
    )


def _run(world: MujocoWorld, leaf: tuple[str, str, str, tuple[str, ...]]) -> float:
    """Start the two-arm leaf, advance until it ends (30 s at most); how long it took (s)."""
    world.start(_spec(leaf, PrimitiveKind.PAIR))
    started = world.time_s()
    while world.status("left") is BehaviourStatus.RUNNING and world.time_s() - started < 30.0:
        world.advance(world.control_period_s)
    return world.time_s() - started


def _take_cup(world: MujocoWorld) -> None:
    """The left hand takes the cup and lifts it (scripted: the one-arm take of the task)."""
    cup = world.object_position("cup")
    rotation = side_grasp_rotation(approach_from(world._shoulders["left"], cup))
    lift = np.array([0.0, 0.0, 0.12])
    go(world, "left", cup + lift, rotation)
    go(world, "left", cup, rotation)
    world.set_gripper("left", closed=True)
    hold(world.kitchen, world.controller, 0.3)
    go(world, "left", cup + lift, rotation)


@pytest.mark.parametrize("seed", [1, 4])
def test_the_handover_and_the_two_handed_carry_run_as_paired_motions(seed: int) -> None:
    world = _world(seed)
    _take_cup(world)
    took_s = _run(world, HANDOVER)
    assert world.status("left") is BehaviourStatus.SUCCESS, world.failure_reason("left")
    assert world.status("right") is BehaviourStatus.SUCCESS
    assert world.kitchen.holders("cup") == ("right",)
    # The receiver took the cup at the meeting point, not where the giver had taken it.
    assert np.linalg.norm(world.taken_from("cup") - straight_pairs.MEET_M) < 0.03
    assert {"right.cup.taken", "left.hand.free"} <= world.facts()
    assert 2.0 < took_s < 8.0
    put_cup_on_mat(world)
    _run(world, LIFT)
    assert world.status("right") is BehaviourStatus.SUCCESS, world.failure_reason("right")
    assert {"left.tray.taken", "right.tray.taken"} <= world.facts()
    _run(world, CARRY)
    assert world.status("left") is BehaviourStatus.SUCCESS, world.failure_reason("left")
    carry = world.behaviour("right")
    assert carry is not None and carry is world.behaviour("left")
    coupling = carry.coupling  # type: ignore[attr-defined]
    assert coupling.samples > 100
    assert coupling.max_m < 0.002 and coupling.max_rad < np.deg2rad(1.0)
    hold(world.kitchen, world.controller, 0.5)
    facts = world.facts()
    assert {"cup.on.mat", "tray.on.stand", "left.hand.free", "right.hand.free"} <= facts
    assert world.contacts.episodes == 0


def test_a_two_arm_leaf_that_is_not_learned_fails_on_both_arms_with_the_reason() -> None:
    world = _world(1)
    world.start(_spec(LIFT, None))
    for arm in ("left", "right"):
        assert world.status(arm) is BehaviourStatus.FAILURE
        assert "not learned" in world.failure_reason(arm)
    world.start(
        _spec(("subtask(both(left,right),lift,tray)", "lift", "x", ("tray",)), PrimitiveKind.PAIR)
    )
    assert "no learned paired primitive 'x'" in world.failure_reason("right")


def test_stopping_either_arm_stops_the_two_arm_behaviour_on_both() -> None:
    world = _world(1)
    world.start(_spec(LIFT, PrimitiveKind.PAIR))
    world.advance(0.5)
    assert world.running_task("left") == world.running_task("right") == LIFT[0]
    with pytest.raises(RuntimeError, match="busy"):
        world.start(_spec(CARRY, PrimitiveKind.PAIR))
    world.stop("right")
    assert world.status("left") is BehaviourStatus.IDLE
    assert world.status("right") is BehaviourStatus.IDLE
    assert world.controller.targets() == {}


def test_a_grasp_that_closes_on_nothing_fails_the_behaviour_with_its_phase_and_arm() -> None:
    world = _world(1)
    _run(world, ("subtask(both(left,right),lift,tray)", "lift", "off", ("tray",)))
    assert world.status("left") is BehaviourStatus.FAILURE
    reason = world.failure_reason("right")
    assert "phase 2" in reason and "closed on nothing" in reason

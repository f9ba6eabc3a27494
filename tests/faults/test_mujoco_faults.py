"""The same faults in the MuJoCo world: the actuator's physics, and one short trial of each kind
on a pizza taught by the synthetic teacher."""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco
import numpy as np
import pytest

from sas.experiment.faults import FaultOutcome, Nominal, nominal_run, run_fault_trial
from sas.faults import FaultInjector, FaultKind, object_dropped, object_moved, object_removed
from sas.faults.actuator import actuator_for
from sas.faults.mujoco_actuator import MujocoActuator
from sas.ltm import LTM, load_ltm
from sas.scene import Scene, load_scene, scene_path_for
from sas.sim.mujoco_world import MujocoWorld
from sas.teaching import TEACH_SEED
from sas.teaching.teach import teach_pizza
from sas.world.factory import WorldRequest, make_world

BOTTLE_HEIGHT_M = 0.18  # the pizza scene's bottles
TABLE_TOP_Z_M = 0.75  # the room's table top


@pytest.fixture(scope="module")
def learned(tmp_path_factory: pytest.TempPathFactory) -> tuple[LTM, Scene]:
    schema = teach_pizza(tmp_path_factory.mktemp("learned"), TEACH_SEED)
    return load_ltm(schema), load_scene(scene_path_for(schema))


@pytest.fixture(scope="module")
def nominal(learned: tuple[LTM, Scene]) -> Nominal:
    ltm, scene = learned
    return nominal_run(ltm, scene, 0, "mujoco")


def world(learned: tuple[LTM, Scene]) -> MujocoWorld:
    ltm, scene = learned
    built = make_world("mujoco", WorldRequest(ltm, scene, 0))
    assert isinstance(built, MujocoWorld)
    return built


def test_the_mujoco_world_gets_its_own_actuator(learned: tuple[LTM, Scene]) -> None:
    assert isinstance(actuator_for(world(learned)), MujocoActuator)


def test_a_moved_bottle_stands_upright_at_rest_where_it_was_put(
    learned: tuple[LTM, Scene],
) -> None:
    faulty = FaultInjector(world(learned), [object_moved("oil", 0.05, (0.45, 0.0, 0.2))])
    faulty.advance(0.1)
    faulty.advance(0.5)
    position = faulty.positions()["oil"]
    assert np.allclose(position, (0.45, 0.0, TABLE_TOP_Z_M + BOTTLE_HEIGHT_M / 2), atol=0.01)
    assert faulty.inner.kitchen.bottle_tilt_rad("oil") < np.deg2rad(3)  # type: ignore[attr-defined]


def test_a_dropped_bottle_falls_out_of_the_hand(learned: tuple[LTM, Scene]) -> None:
    inner = world(learned)
    kitchen = inner.kitchen
    hand = kitchen.hand_pose("left").position_m
    address = kitchen.model.jnt_qposadr[kitchen.model.body("tomato").jntadr[0]]
    kitchen.data.qpos[address : address + 3] = hand  # the bottle in the hand ...
    kitchen.data.qpos[address + 3 : address + 7] = (1.0, 0.0, 0.0, 0.0)
    mujoco.mj_forward(kitchen.model, kitchen.data)
    assert kitchen.set_gripper("left", True) == "tomato"  # ... held by the weld
    faulty = FaultInjector(inner, [object_dropped("tomato", 0.1)])
    assert "left.tomato.taken" in faulty.facts()
    faulty.advance(0.2)
    assert "left.tomato.taken" not in faulty.facts() and "left.hand.free" in faulty.facts()
    assert [f.effect for f in faulty.fired] == ["tomato slipped from the left hand at 0.10 s"]
    faulty.advance(1.0)
    assert faulty.positions()["tomato"][2] < hand[2] - 0.05  # it fell


def test_a_removed_object_leaves_the_table_and_the_executive_s_view(
    learned: tuple[LTM, Scene],
) -> None:
    faulty = FaultInjector(world(learned), [object_removed("basil", 0.05)])
    faulty.advance(0.1)
    assert "basil" not in faulty.positions()
    assert "basil" not in faulty.changes().positions_m
    lying = faulty.inner.positions()["basil"]
    assert lying[2] < 0.2 and lying[0] < 0.0  # on the floor behind the robot


EXPECTED = {
    FaultKind.OBJECT_MOVED: {FaultOutcome.RECOVERED},
    FaultKind.OBJECT_DROPPED: {FaultOutcome.RECOVERED, FaultOutcome.REPORTED},
    FaultKind.ARM_DISABLED: {FaultOutcome.RECOVERED, FaultOutcome.REPORTED},
    FaultKind.UNREACHABLE: {FaultOutcome.REPORTED},
    FaultKind.OBJECT_REMOVED: {FaultOutcome.REPORTED},
}


@pytest.mark.parametrize("kind", list(FaultKind))
def test_each_fault_in_mujoco_is_recovered_or_reported_with_a_reason(
    learned: tuple[LTM, Scene], nominal: Nominal, kind: FaultKind
) -> None:
    ltm, scene = learned
    result = run_fault_trial(ltm, scene, kind, 0, "mujoco", nominal=nominal)
    assert FaultOutcome(result.outcome) in EXPECTED[kind], result
    if result.outcome == FaultOutcome.REPORTED.value:
        assert result.reasons and all(result.reasons)
        assert any(kind_word(kind) in r for r in result.reasons), result.reasons


def kind_word(kind: FaultKind) -> str:
    """A word the reason of a reported fault of ``kind`` must contain."""
    return {
        FaultKind.OBJECT_DROPPED: "",
        FaultKind.ARM_DISABLED: "arm disabled",
        FaultKind.UNREACHABLE: "cannot reach",
        FaultKind.OBJECT_REMOVED: "removed from the scene",
        FaultKind.OBJECT_MOVED: "",
    }[kind]

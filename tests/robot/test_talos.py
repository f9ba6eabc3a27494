"""TALOS, converted at run time from example-robot-data (extra ``talos``), plugs into sas.

Skipped, with the reason shown, when the optional package is not installed.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.robot.controller import WholeBodyController
from sas.robot.description import ARM_DOF, RobotDescription
from sas.robot.model import JointMap, RobotModel, joint_order_mismatches
from sas.robot.talos import TalosNotInstalledError, convert_talos, talos
from sas.sim.kitchen import KitchenSim
from tests.sim.scripted_pour import pick_and_pour

BOTTLES = ("tomato", "oil", "cheese", "basil")  # the pizza scene's bottles


@pytest.fixture(scope="module")
def talos_cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("talos")
    try:
        convert_talos(folder)
    except TalosNotInstalledError as error:
        pytest.skip(str(error))
    return folder


@pytest.fixture(scope="module")
def talos_description(talos_cache: Path) -> RobotDescription:
    return talos(talos_cache)


def test_conversion_is_cached_and_has_no_legs(talos_cache: Path) -> None:
    path = convert_talos(talos_cache)
    stamp = path.stat().st_mtime_ns
    assert convert_talos(talos_cache) == path and path.stat().st_mtime_ns == stamp
    model = mujoco.MjModel.from_xml_path(str(path))
    names = [model.joint(j).name for j in range(model.njnt)]
    assert not [n for n in names if n.startswith("leg_")]
    assert model.nmesh > 0  # visual meshes kept
    assert mujoco.mjtJoint.mjJNT_FREE not in set(model.jnt_type)  # fixed base


def test_description_comes_from_the_model(talos_description: RobotDescription) -> None:
    assert talos_description.torso_joints == ("torso_1_joint", "torso_2_joint")
    for arm in talos_description.arms:
        assert len(arm.joints) == ARM_DOF
        assert arm.joints[0] == f"arm_{arm.name}_1_joint"
        assert arm.gripper_actuators == (f"gripper_{arm.name}_joint",)


def test_loaders_agree_on_talos(talos_description: RobotDescription) -> None:
    robot = RobotModel(talos_description)
    mj_model = mujoco.MjModel.from_xml_path(str(talos_description.model_file))
    assert joint_order_mismatches(robot, mj_model) == []
    joint_map = JointMap.build(robot, mj_model)
    data = mujoco.MjData(mj_model)
    bounds = list(zip(robot.lower_rad, robot.upper_rad, strict=True))

    @settings(max_examples=100)
    @given(st.tuples(*(st.floats(float(lo), float(hi)) for lo, hi in bounds)).map(np.array))
    def check(q: np.ndarray) -> None:
        joint_map.set_qpos(data, q)
        mujoco.mj_kinematics(mj_model, data)
        for frame in ("left_hand_tcp", "right_hand_tcp", "arm_left_4_link", "torso_2_link"):
            position, _ = robot.frame_pose(q, frame)
            np.testing.assert_allclose(position, data.xpos[mj_model.body(frame).id], atol=1e-6)

    check()


def test_scripted_pick_and_pour_with_talos(talos_description: RobotDescription) -> None:
    kitchen = KitchenSim.build(seed=1, robot=talos_description)
    controller = WholeBodyController(kitchen)
    bottle = next(b for b in BOTTLES if kitchen.positions()[b][1] > 0)
    log = pick_and_pour(kitchen, controller, "left", bottle, lift_m=0.15)
    facts = dict(log.facts)
    assert f"left.{bottle}.taken" in facts["closed"] and f"{bottle}.used" not in facts["closed"]
    assert f"{bottle}.used" in facts["poured"]
    assert "left.hand.free" in facts["released"]

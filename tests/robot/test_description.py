"""The robot description is read from the MJCF model and matches the paper's kinematics."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sas.errors import InputError
from sas.robot.description import ARM_DOF, RobotDescription, chain_joints
from sas.robot.model import RobotModel


def test_each_arm_has_seven_joints_from_shoulder_to_wrist(description: RobotDescription) -> None:
    for arm in description.arms:
        assert len(arm.joints) == ARM_DOF
        assert arm.joints[0] == f"{arm.name}_shoulder_pitch"
        assert arm.joints[-1] == f"{arm.name}_wrist_roll"
        assert arm.shoulder_joints == arm.joints[:3]


def test_torso_and_head_have_two_joints_each(description: RobotDescription) -> None:
    assert description.torso_joints == ("torso_yaw", "torso_pitch")
    assert description.head_joints == ("head_yaw", "head_pitch")


def test_gripper_actuators_are_the_fingers_of_each_hand(description: RobotDescription) -> None:
    for arm in description.arms:
        assert arm.gripper_actuators == (f"{arm.name}_finger_a", f"{arm.name}_finger_b")


def test_shoulders_upper_arms_and_forearms_match_the_paper(
    description: RobotDescription, robot: RobotModel
) -> None:
    """p_s = [0, +-0.1081, 0.254] m from the torso frame, l_a = 0.350 m, l_fa = 0.305 m."""
    q = np.zeros(robot.model.nq)
    torso, _ = robot.frame_pose(q, "torso")
    for arm, sign in (("left", 1.0), ("right", -1.0)):
        shoulder = robot.joint_origin(q, f"{arm}_shoulder_pitch")
        elbow = robot.joint_origin(q, f"{arm}_elbow")
        wrist = robot.joint_origin(q, f"{arm}_wrist_yaw")
        np.testing.assert_allclose(shoulder - torso, [0.0, sign * 0.1081, 0.254], atol=1e-12)
        assert np.linalg.norm(elbow - shoulder) == pytest.approx(0.350)
        assert np.linalg.norm(wrist - elbow) == pytest.approx(0.305)


def test_unknown_arm_lists_the_arms(description: RobotDescription) -> None:
    with pytest.raises(InputError, match="left, right"):
        description.arm("middle")


def test_chain_of_a_body_not_below_the_root_is_refused(mj_model: mujoco.MjModel) -> None:
    with pytest.raises(InputError, match="not below"):
        chain_joints(mj_model, "left_hand_tcp", "right_forearm")


def test_home_posture_is_inside_the_joint_limits(robot: RobotModel) -> None:
    home = robot.home_q()
    assert np.all(home >= robot.lower_rad) and np.all(home <= robot.upper_rad)

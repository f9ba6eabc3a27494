"""MuJoCo and Pinocchio load the same robot: joints by name, and the same forward kinematics."""

from __future__ import annotations

import mujoco
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.robot.description import RobotDescription
from sas.robot.model import JointMap, RobotModel, joint_order_mismatches
from sas.sim.kitchen import KitchenSim

FRAMES = ("left_hand_tcp", "right_hand_tcp", "left_forearm", "right_forearm", "torso", "head")


def test_both_loaders_see_the_same_joints(robot: RobotModel, mj_model: mujoco.MjModel) -> None:
    assert joint_order_mismatches(robot, mj_model) == []


def test_joint_map_goes_by_name_in_a_scene_with_free_joints(robot: RobotModel) -> None:
    """In the kitchen, free joints of bottles shift qpos: the map must still find each joint."""
    kitchen = KitchenSim.build(seed=0)
    joint_map = JointMap.build(robot, kitchen.model)
    for name in robot.joint_names:
        joint = kitchen.model.joint(name)
        assert joint_map.qpos_address[robot.q_index(name)] == kitchen.model.jnt_qposadr[joint.id]
        actuator = joint_map.actuator[robot.q_index(name)]
        assert kitchen.model.actuator_trnid[actuator, 0] == joint.id


def test_pinocchio_order_differs_from_no_index_assumption(
    robot: RobotModel, mj_model: mujoco.MjModel
) -> None:
    """Round trip Pinocchio q -> MuJoCo qpos -> q through the map is the identity."""
    joint_map = JointMap.build(robot, mj_model)
    data = mujoco.MjData(mj_model)
    q = np.linspace(-0.3, 0.3, robot.model.nq)
    joint_map.set_qpos(data, q)
    np.testing.assert_array_equal(joint_map.pin_q(data), q)


def _configurations(robot: RobotModel) -> st.SearchStrategy[np.ndarray]:
    return st.tuples(
        *(
            st.floats(float(low), float(high), allow_nan=False)
            for low, high in zip(robot.lower_rad, robot.upper_rad, strict=True)
        )
    ).map(np.array)


def test_forward_kinematics_agree_within_a_micrometre(
    robot: RobotModel, description: RobotDescription, mj_model: mujoco.MjModel
) -> None:
    joint_map = JointMap.build(robot, mj_model)
    data = mujoco.MjData(mj_model)

    @settings(max_examples=300)
    @given(_configurations(robot))
    def check(q: np.ndarray) -> None:
        joint_map.set_qpos(data, q)
        mujoco.mj_kinematics(mj_model, data)
        for frame in FRAMES:
            position, rotation = robot.frame_pose(q, frame)
            body = mj_model.body(frame).id
            np.testing.assert_allclose(position, data.xpos[body], atol=1e-6)
            np.testing.assert_allclose(rotation, data.xmat[body].reshape(3, 3), atol=1e-6)

    check()

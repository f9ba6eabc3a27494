"""The robot's two models, Pinocchio for kinematics and MuJoCo for physics, joined by joint names.

MuJoCo and Pinocchio order joints differently (and a scene adds free joints of objects before
or after the robot's), so nothing here relies on an index being the same in both: every robot
joint is looked up by name, and MuJoCo's ``qpos`` is indexed through ``jnt_qposadr``.
Pinocchio loads the same MJCF file (``pin.buildModelFromMJCF``) with a fixed base; sas uses
its body frames (not sites) for the hands, elbows and torso, which the tests check against
MuJoCo's forward kinematics.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np
import pinocchio as pin

from sas.arrays import FloatArray, IntArray
from sas.errors import InputError
from sas.robot.description import RobotDescription


def norm(vector: FloatArray) -> float:
    """Euclidean norm of a small vector (cheaper than ``np.linalg.norm`` in the IK loop)."""
    return math.sqrt(float(vector.dot(vector)))  # the same BLAS dot as ``@``, called for less


class RobotModel:
    """Pinocchio kinematics of a described robot, with name-based joint and frame look-ups.

    All robot joints must have one coordinate (revolute or slide), so a joint's index in
    Pinocchio's ``q`` equals its index in ``v``.
    """

    def __init__(self, description: RobotDescription) -> None:
        self.description = description
        self.model: pin.Model = pin.buildModelFromMJCF(str(description.model_file))
        self.data: pin.Data = self.model.createData()
        if self.model.nq != self.model.nv:
            raise InputError(f"{description.name}: only 1-DoF joints are supported by sas's IK")
        self.joint_names: tuple[str, ...] = tuple(self.model.names[1:])
        self._q_index = {
            name: int(self.model.joints[self.model.getJointId(name)].idx_q)
            for name in self.joint_names
        }
        self.lower_rad: FloatArray = np.array(self.model.lowerPositionLimit, dtype=np.float64)
        self.upper_rad: FloatArray = np.array(self.model.upperPositionLimit, dtype=np.float64)

    def q_index(self, joint: str) -> int:
        """Index of ``joint`` in Pinocchio's configuration vector."""
        try:
            return self._q_index[joint]
        except KeyError:
            known = ", ".join(self.joint_names)
            raise InputError(
                f"{self.description.name} has no joint {joint!r}; joints: {known}"
            ) from None

    def q_indices(self, joints: tuple[str, ...]) -> IntArray:
        """Indices of ``joints`` in Pinocchio's configuration vector, in the given order."""
        return np.array([self.q_index(j) for j in joints], dtype=np.int64)

    def frame_id(self, body: str) -> int:
        """Pinocchio frame id of the body frame ``body`` (joints may share the name)."""
        if not self.model.existFrame(body, pin.FrameType.BODY):
            raise InputError(f"{self.description.name} has no body frame {body!r}")
        return int(self.model.getFrameId(body, pin.FrameType.BODY))

    def home_q(self) -> FloatArray:
        """The description's home posture as a Pinocchio configuration (others at 0)."""
        q = np.zeros(self.model.nq)
        for joint, angle in self.description.home_rad.items():
            q[self.q_index(joint)] = angle
        return q

    def joint_origin(self, q: FloatArray, joint: str) -> FloatArray:
        """World position (3,) m of ``joint``'s origin at configuration ``q``."""
        pin.forwardKinematics(self.model, self.data, q)
        return np.array(self.data.oMi[self.model.getJointId(joint)].translation)

    def frame_pose(self, q: FloatArray, body: str) -> tuple[FloatArray, FloatArray]:
        """World position (3,) m and rotation (3, 3) of body frame ``body`` at configuration q."""
        pin.framesForwardKinematics(self.model, self.data, q)
        placement = self.data.oMf[self.frame_id(body)]
        return np.array(placement.translation), np.array(placement.rotation)


@dataclass(frozen=True)
class JointMap:
    """Where each Pinocchio coordinate lives in one compiled MuJoCo model.

    ``qpos_address[i]`` is the MuJoCo ``qpos`` index of Pinocchio coordinate ``i``;
    ``actuator[i]`` is the id of the MuJoCo actuator driving it (-1 if none).
    """

    qpos_address: IntArray
    actuator: IntArray

    @staticmethod
    def build(robot: RobotModel, mj_model: mujoco.MjModel) -> JointMap:
        """Map ``robot``'s joints into ``mj_model`` by name (:class:`InputError` if one lacks)."""
        qpos_address = np.zeros(robot.model.nq, dtype=np.int64)
        actuator = np.full(robot.model.nq, -1, dtype=np.int64)
        by_joint = {
            int(mj_model.actuator_trnid[a, 0]): a
            for a in range(mj_model.nu)
            if mj_model.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_JOINT
        }
        for name in robot.joint_names:
            joint = mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_JOINT, name)
            if joint < 0:
                raise InputError(
                    f"the MuJoCo model has no joint {name!r} of {robot.description.name}"
                )
            index = robot.q_index(name)
            qpos_address[index] = mj_model.jnt_qposadr[joint]
            actuator[index] = by_joint.get(int(joint), -1)
        return JointMap(qpos_address=qpos_address, actuator=actuator)

    def pin_q(self, mj_data: mujoco.MjData) -> FloatArray:
        """Pinocchio configuration read from MuJoCo's ``qpos``."""
        return np.array(mj_data.qpos[self.qpos_address], dtype=np.float64)

    def set_qpos(self, mj_data: mujoco.MjData, q: FloatArray) -> None:
        """Write a Pinocchio configuration into MuJoCo's ``qpos``."""
        mj_data.qpos[self.qpos_address] = q

    def actuation(self, indices: IntArray) -> Actuation:
        """The actuators of coordinates ``indices`` and the coordinates that have one."""
        actuators = self.actuator[indices]
        driven = actuators >= 0
        return Actuation(actuators=actuators[driven], coordinates=indices[driven])


@dataclass(frozen=True)
class Actuation:
    """Position actuators ``actuators`` driving Pinocchio coordinates ``coordinates``, matched
    once: the controller sends its command through them every control period."""

    actuators: IntArray
    coordinates: IntArray

    def send(self, mj_data: mujoco.MjData, q: FloatArray) -> None:
        """Send the position targets ``q[coordinates]`` to their actuators."""
        mj_data.ctrl[self.actuators] = q[self.coordinates]


def joint_order_mismatches(robot: RobotModel, mj_model: mujoco.MjModel) -> list[str]:
    """Differences between the two loaders' view of each joint (empty when they agree).

    For every joint name: it exists in both, has the same limits and the same parent body.
    The orders themselves may differ; that is what :class:`JointMap` is for.
    """
    problems = []
    for name in robot.joint_names:
        joint = mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if joint < 0:
            problems.append(f"{name}: missing in MuJoCo")
            continue
        index = robot.q_index(name)
        mj_range = mj_model.jnt_range[joint]
        pin_range = (robot.lower_rad[index], robot.upper_rad[index])
        if not np.allclose(mj_range, pin_range, atol=1e-9):
            problems.append(f"{name}: limits {tuple(mj_range)} in MuJoCo, {pin_range} in Pinocchio")
        mj_body = mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_BODY, mj_model.jnt_bodyid[joint])
        pin_body = robot.model.frames[robot.frame_id(mj_body)].parentJoint
        if (
            robot.model.names[pin_body] != name
            and mj_model.body_jntnum[mj_model.jnt_bodyid[joint]] == 1
        ):
            problems.append(f"{name}: moves body {mj_body} in MuJoCo but not in Pinocchio")
    mujoco_robot = {
        mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_JOINT, j)
        for j in range(mj_model.njnt)
        if mj_model.jnt_type[j] != mujoco.mjtJoint.mjJNT_FREE
    }
    problems.extend(
        f"{name}: missing in Pinocchio" for name in sorted(mujoco_robot - set(robot.joint_names))
    )
    return problems

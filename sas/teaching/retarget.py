"""Human-to-robot motion retargeting, the paper's Eq. (1) (Sec. III-A).

For each arm, the robot's wrist centre in the robot base frame is

    p_h = p_s + R_s ( l_a (p_e - p_s') / ||p_e - p_s'||  +  l_fa (p_w - p_e) / ||p_w - p_e|| )

with the robot's upper arm ``l_a`` = 0.350 m and forearm ``l_fa`` = 0.305 m, ``p_s`` the robot
shoulder (``[0, +-0.1081, 0.254]`` m from the torso frame) and ``p_s'``, ``p_e``, ``p_w`` the
human shoulder, elbow and wrist from the suit. (Eq. (1) writes ``p_s`` in both places; inside
the unit vector it can only be the human shoulder: "these vectors are oriented as the relative
human arm and forearm".) Only the *directions* of the human upper arm and forearm are kept, so
any human body maps onto the robot's link lengths.

**What R_s does.** An MVNX quaternion maps segment-frame vectors to the Xsens world:
``v_world = Q_s v_sternum`` with ``Q_s`` the sternum (T8) orientation. The human's arm vectors
are measured in the world, so they move when the torso turns; Eq. (1) must use them *in the
sternum frame*, ``Q_s^T v_world``. MVN's segment frames coincide with the world axes in the
calibration T-pose (x forward, y left, z up), which is also the robot torso's convention, so the
sternum frame maps onto the robot torso frame unchanged. Hence the paper's R_s, "the sternum
orientation with respect to the Xsens world frame", acts here as ``R_s = Q_s^T`` (world to
sternum). With it, turning or bending the human torso with the arm held still relative to the
chest leaves the robot hand still relative to the robot torso (tested); with ``Q_s`` instead it
would swing the robot hand around.

**Hand orientation.** The robot hand (TCP) frame is the human hand's, expressed in the sternum
frame and rotated by a fixed per-arm matrix that says which human-hand axis each robot-hand axis
is: ``R_hand = Q_s^T Q_hand H``. For the shipped robot the TCP's x axis points out of the hand
(the human hand's long axis, +y for the left hand and -y for the right in MVN's T-pose) and its
y axis is the fingers' closing axis (the human palm normal, z).

**Which robot point.** Eq. (1) gives the wrist centre (the shoulder plus the two link lengths);
the hand TCP the robot grasps with lies a fixed offset from it in the hand frame
(``wrist_in_hand_m``). Positions are in the robot base frame: the torso frame is taken at the
torso's zero posture, the frame in which the paper gives ``p_s``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from sas.arrays import FloatArray
from sas.errors import InputError
from sas.teaching.mvnx import BodyPart, MotionCapture

if TYPE_CHECKING:
    from sas.robot.description import RobotDescription

Vector = tuple[float, float, float]
Matrix = tuple[Vector, Vector, Vector]

#: The rotation H per arm, row by row: its columns are the robot hand axes in the MVN hand
#: segment frame (x out of the hand, y the palm normal = the fingers' closing axis, z = x × y).
HAND_AXES_IN_XSENS_HAND: Mapping[str, Matrix] = {
    "left": ((0.0, 0.0, 1.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)),
    "right": ((0.0, 0.0, -1.0), (-1.0, 0.0, 0.0), (0.0, 1.0, 0.0)),
}

_HUMAN_PARTS = {
    "left": (BodyPart.LEFT_SHOULDER, BodyPart.LEFT_ELBOW, BodyPart.LEFT_WRIST, BodyPart.LEFT_HAND),
    "right": (
        BodyPart.RIGHT_SHOULDER,
        BodyPart.RIGHT_ELBOW,
        BodyPart.RIGHT_WRIST,
        BodyPart.RIGHT_HAND,
    ),
}


@dataclass(frozen=True)
class ArmGeometry:
    """What Eq. (1) needs of one robot arm (lengths in m, frames as in the module docstring).

    ``shoulder_in_torso_m`` is p_s; ``wrist_in_hand_m`` is the wrist centre in the hand (TCP)
    frame; ``hand_axes_in_xsens_hand`` the fixed rotation H (columns: robot hand axes).
    """

    name: str
    shoulder_in_torso_m: Vector
    upper_arm_m: float
    forearm_m: float
    wrist_in_hand_m: Vector
    hand_axes_in_xsens_hand: Matrix

    @property
    def reach_m(self) -> float:
        """Largest shoulder-to-wrist distance, ``l_a + l_fa``."""
        return self.upper_arm_m + self.forearm_m


@dataclass(frozen=True)
class RobotGeometry:
    """The robot as retargeting sees it: the torso frame in the base frame and the arms."""

    torso_in_base_m: Vector
    arms: tuple[ArmGeometry, ...]

    def arm(self, name: str) -> ArmGeometry:
        """The arm called ``name``; :class:`InputError` naming the arms otherwise."""
        for arm in self.arms:
            if arm.name == name:
                return arm
        names = ", ".join(arm.name for arm in self.arms)
        raise InputError(f"the robot has no arm {name!r} (arms: {names})")

    def shoulder_in_base(self, name: str) -> FloatArray:
        """The robot shoulder of arm ``name`` in the base frame, shape (3,)."""
        return np.add(self.torso_in_base_m, self.arm(name).shoulder_in_torso_m)

    @classmethod
    def paper_rodyman(cls) -> RobotGeometry:
        """The paper's values (l_a, l_fa, p_s) on sas's RoDyMan-like robot (torso 0.80 m up)."""
        arms = tuple(
            ArmGeometry(
                name=side,
                shoulder_in_torso_m=(0.0, sign * 0.1081, 0.254),
                upper_arm_m=0.350,
                forearm_m=0.305,
                wrist_in_hand_m=(-0.10, 0.0, 0.0),
                hand_axes_in_xsens_hand=HAND_AXES_IN_XSENS_HAND[side],
            )
            for side, sign in (("left", 1.0), ("right", -1.0))
        )
        return cls(torso_in_base_m=(0.0, 0.0, 0.80), arms=arms)

    @classmethod
    def from_robot(cls, description: RobotDescription) -> RobotGeometry:
        """Read the geometry from a robot model at its zero posture (MuJoCo forward kinematics).

        The shoulder is the body of the arm's first joint, the elbow its ``elbow_body``, the
        wrist centre the body of its fifth joint (the first wrist joint), the hand its
        ``hand_body``.
        """
        import mujoco

        model = mujoco.MjModel.from_xml_path(str(description.model_file))
        data = mujoco.MjData(model)
        mujoco.mj_kinematics(model, data)

        def body(name: str) -> int:
            return int(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name))

        def joint_body(name: str) -> int:
            return int(model.jnt_bodyid[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)])

        torso = data.xpos[body(description.torso_body)].copy()
        arms = []
        for arm in description.arms:
            shoulder = data.xpos[joint_body(arm.joints[0])]
            elbow = data.xpos[body(arm.elbow_body)]
            wrist = data.xpos[joint_body(arm.joints[4])]
            hand = body(arm.hand_body)
            hand_rotation = data.xmat[hand].reshape(3, 3)
            wrist_in_hand = hand_rotation.T @ (wrist - data.xpos[hand])
            arms.append(
                ArmGeometry(
                    name=arm.name,
                    shoulder_in_torso_m=_vector(shoulder - torso),
                    upper_arm_m=float(np.linalg.norm(elbow - shoulder)),
                    forearm_m=float(np.linalg.norm(wrist - elbow)),
                    wrist_in_hand_m=_vector(wrist_in_hand),
                    hand_axes_in_xsens_hand=HAND_AXES_IN_XSENS_HAND[arm.name],
                )
            )
        return cls(torso_in_base_m=_vector(torso), arms=tuple(arms))


def _vector(values: FloatArray) -> Vector:
    return (float(values[0]), float(values[1]), float(values[2]))


@dataclass(frozen=True, eq=False)
class HandTrajectory:
    """The retargeted robot hand of one arm, one row per suit frame, robot base frame.

    ``wrist_positions_m`` (n, 3) is Eq. (1)'s p_h; ``positions_m`` (n, 3) the hand TCP;
    ``rotations`` (n, 3, 3) the hand (TCP) orientation, hand frame to base frame.
    """

    arm: str
    times_s: FloatArray
    wrist_positions_m: FloatArray
    positions_m: FloatArray
    rotations: FloatArray


def _unit(vectors: FloatArray, what: str, capture: MotionCapture) -> FloatArray:
    lengths = np.linalg.norm(vectors, axis=1)
    short = np.flatnonzero(lengths < 1e-6)
    if short.size:
        raise InputError(
            f"{capture.source}: frame {int(short[0])}: the human {what} has zero length"
        )
    return vectors / lengths[:, None]


def retarget_arm(capture: MotionCapture, geometry: RobotGeometry, arm: str) -> HandTrajectory:
    """Eq. (1) for every frame of ``capture``: the robot hand of ``arm`` in the base frame."""
    robot_arm = geometry.arm(arm)
    if arm not in _HUMAN_PARTS:
        raise InputError(f"no human arm maps to the robot arm {arm!r} (human arms: left, right)")
    shoulder_part, elbow_part, wrist_part, hand_part = _HUMAN_PARTS[arm]
    sternum_to_world = capture.orientation(BodyPart.STERNUM)
    world_to_sternum = np.transpose(sternum_to_world, (0, 2, 1))
    upper_arm = _unit(
        capture.position(elbow_part) - capture.position(shoulder_part), f"{arm} upper arm", capture
    )
    forearm = _unit(
        capture.position(wrist_part) - capture.position(elbow_part), f"{arm} forearm", capture
    )
    reach_world = robot_arm.upper_arm_m * upper_arm + robot_arm.forearm_m * forearm
    reach_torso = np.einsum("nij,nj->ni", world_to_sternum, reach_world)
    wrist = geometry.shoulder_in_base(arm) + reach_torso
    hand_axes = np.array(robot_arm.hand_axes_in_xsens_hand)
    rotations = world_to_sternum @ capture.orientation(hand_part) @ hand_axes
    tcp = wrist - np.einsum("nij,j->ni", rotations, np.array(robot_arm.wrist_in_hand_m))
    return HandTrajectory(arm, capture.times_s.copy(), wrist, tcp, rotations)

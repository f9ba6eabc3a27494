"""What sas needs to know about a dual-arm robot, read from its MJCF model.

A :class:`RobotDescription` names the arms, the joints of each arm (shoulder to wrist), the hand
frames (bodies), the elbow frames, the torso and head joints, the gripper actuators, a home
posture and the parameters of the null-space tasks of the paper's IK (Section III-A: torso
bounds, natural shoulder orientation, elbows outside a sphere centred on the torso).

Nothing else in sas hard-codes joint names: plugging another robot of the same topology in is
writing one more factory like :func:`rodyman` (the kinematic chains are discovered by walking
the model from each hand body up to the torso body, so only frame names are given by hand).
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import mujoco

from sas.errors import InputError
from sas.resources import robot_file

#: Number of joints of each arm the IK drives (shoulder 3, elbow 1, wrist 3).
ARM_DOF = 7


@dataclass(frozen=True)
class Interval:
    """A closed interval ``[low, high]`` (units of the quantity it bounds)."""

    low: float
    high: float

    def contains(self, value: float) -> bool:
        """Whether ``low <= value <= high``."""
        return self.low <= value <= self.high


@dataclass(frozen=True)
class ArmDescription:
    """One arm: its joints from shoulder to wrist, frames and gripper.

    ``joints`` are ordered from the torso outwards; the first ``len(shoulder_joints)`` are the
    shoulder joints of the "natural orientation" task. ``gripper_open`` and ``gripper_closed``
    are the control values (m for slide fingers) sent to every actuator in
    ``gripper_actuators``.
    """

    name: str
    joints: tuple[str, ...]
    shoulder_joints: tuple[str, ...]
    hand_body: str
    elbow_body: str
    gripper_actuators: tuple[str, ...]
    gripper_open: float
    gripper_closed: float


@dataclass(frozen=True)
class ElbowSphere:
    """The self-collision sphere of the paper's third null-space task.

    Centred at ``center_offset_m`` (shape (3,)) in the frame of body ``center_body``; every
    elbow must stay at least ``radius_m`` away from the centre.
    """

    center_body: str
    center_offset_m: tuple[float, float, float]
    radius_m: float


@dataclass(frozen=True)
class RobotDescription:
    """A dual-arm robot as sas sees it (see the module docstring)."""

    name: str
    model_file: Path
    arms: tuple[ArmDescription, ...]
    torso_body: str
    torso_joints: tuple[str, ...]
    head_joints: tuple[str, ...]
    torso_bounds_rad: Mapping[str, Interval] = field(hash=False)
    home_rad: Mapping[str, float] = field(hash=False)
    natural_shoulder_rad: Mapping[str, float] = field(hash=False)
    elbow_sphere: ElbowSphere
    head_camera: str

    @functools.cached_property
    def arm_names(self) -> tuple[str, ...]:
        """Names of the arms, e.g. ``("left", "right")`` (asked every control period)."""
        return tuple(arm.name for arm in self.arms)

    def arm(self, name: str) -> ArmDescription:
        """The arm called ``name``; :class:`InputError` naming the valid arms otherwise."""
        for arm in self.arms:
            if arm.name == name:
                return arm
        raise InputError(
            f"robot {self.name} has no arm {name!r}; arms: {', '.join(self.arm_names)}"
        )

    @property
    def ik_joints(self) -> tuple[str, ...]:
        """Joints the whole-body IK drives: the torso, then each arm's chain."""
        return self.torso_joints + tuple(j for arm in self.arms for j in arm.joints)


def chain_joints(model: mujoco.MjModel, tip_body: str, root_body: str) -> tuple[str, ...]:
    """Names of the joints between ``root_body`` (exclusive) and ``tip_body``, root first.

    Raises :class:`InputError` when ``tip_body`` does not descend from ``root_body``.
    """
    tip = _body_id(model, tip_body)
    root = _body_id(model, root_body)
    joints: list[str] = []
    body = tip
    while body != root:
        if body == 0:
            raise InputError(f"body {tip_body!r} is not below {root_body!r} in {model_name(model)}")
        first = int(model.body_jntadr[body])
        for joint in reversed(range(first, first + int(model.body_jntnum[body]))):
            joints.append(mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, joint))
        body = int(model.body_parentid[body])
    return tuple(reversed(joints))


def subtree_actuators(
    model: mujoco.MjModel, body_name: str, skip: tuple[str, ...]
) -> tuple[str, ...]:
    """Actuators driving joints in the subtree of ``body_name``, except joints in ``skip``."""
    top = _body_id(model, body_name)
    names: list[str] = []
    for actuator in range(model.nu):
        if model.actuator_trntype[actuator] != mujoco.mjtTrn.mjTRN_JOINT:
            continue
        joint = int(model.actuator_trnid[actuator, 0])
        joint_name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, joint)
        if joint_name in skip:
            continue
        body = int(model.jnt_bodyid[joint])
        while body not in (0, top):
            body = int(model.body_parentid[body])
        if body == top:
            names.append(mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_ACTUATOR, actuator))
    return tuple(names)


def model_name(model: mujoco.MjModel) -> str:
    """The MJCF model's name (for messages)."""
    return mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_MODEL, 0) or "model"


def _body_id(model: mujoco.MjModel, name: str) -> int:
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
    if body < 0:
        raise InputError(f"{model_name(model)} has no body {name!r}")
    return int(body)


#: RoDyMan-like home posture of the left arm (rad): the hand above the table's near edge at
#: about (0.28, 0.32, 1.05) m (clear of the bottles' caps), pointing forward and slightly up,
#: elbow bent, every joint at least 0.3 rad inside its limits. The right
#: arm mirrors it (angles about x and z change sign).
_RODYMAN_HOME_ARM_RAD = {
    "shoulder_pitch": -0.25,
    "shoulder_roll": 0.41,
    "shoulder_yaw": 0.75,
    "elbow": -2.26,
    "wrist_yaw": 0.53,
    "wrist_pitch": 0.86,
    "wrist_roll": -0.36,
}
#: The "natural orientation" of the left shoulder (rad) for the shoulder-posture task: upper arm
#: forward and down, as a person working at a table holds it.
_RODYMAN_NATURAL_SHOULDER_RAD = {"shoulder_pitch": -0.6, "shoulder_roll": 0.15, "shoulder_yaw": 0.0}
_MIRRORED_JOINTS = ("shoulder_roll", "shoulder_yaw", "wrist_yaw", "wrist_roll")


def rodyman(model_file: Path | None = None) -> RobotDescription:
    """The description of sas's RoDyMan-like robot (``robots/rodyman.xml``).

    Arm chains, hand frames and gripper actuators come from the model; what is given here is
    the choice of frames, the home posture, the torso bounds (inside the joint limits) and the
    elbow sphere (centre 0.15 m above the torso frame, radius 0.25 m).
    """
    path = model_file or robot_file("rodyman.xml")
    model = mujoco.MjModel.from_xml_path(str(path))
    arms = []
    home: dict[str, float] = {}
    natural: dict[str, float] = {}
    for side, sign in (("left", 1.0), ("right", -1.0)):
        joints = chain_joints(model, f"{side}_hand_tcp", "torso")
        if len(joints) != ARM_DOF:
            raise InputError(f"{side} arm of {path} has {len(joints)} joints, not {ARM_DOF}")
        arms.append(
            ArmDescription(
                name=side,
                joints=joints,
                shoulder_joints=joints[:3],
                hand_body=f"{side}_hand_tcp",
                elbow_body=f"{side}_forearm",
                gripper_actuators=subtree_actuators(model, f"{side}_hand", skip=joints),
                gripper_open=0.0,
                gripper_closed=0.012,
            )
        )
        for suffix, angle in _RODYMAN_HOME_ARM_RAD.items():
            mirrored = sign * angle if suffix in _MIRRORED_JOINTS else angle
            home[f"{side}_{suffix}"] = mirrored
        for suffix, angle in _RODYMAN_NATURAL_SHOULDER_RAD.items():
            natural[f"{side}_{suffix}"] = sign * angle if suffix in _MIRRORED_JOINTS else angle
    torso = chain_joints(model, "torso", "pedestal")
    home.update({joint: 0.0 for joint in torso})
    home.update({"head_yaw": 0.0, "head_pitch": 0.55})
    return RobotDescription(
        name="rodyman",
        model_file=Path(path),
        arms=tuple(arms),
        torso_body="torso",
        torso_joints=torso,
        head_joints=chain_joints(model, "head", "torso"),
        torso_bounds_rad={"torso_yaw": Interval(-1.0, 1.0), "torso_pitch": Interval(-0.15, 0.6)},
        home_rad=home,
        natural_shoulder_rad=natural,
        elbow_sphere=ElbowSphere(
            center_body="torso", center_offset_m=(0.0, 0.0, 0.15), radius_m=0.25
        ),
        head_camera="head_camera",
    )

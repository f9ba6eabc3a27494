"""Cartesian control of both hands through one whole-body IK step per control step.

Each control step (100 Hz by default, over a 2 ms physics step) the controller

1. moves each active arm's *commanded* hand pose toward its goal by at most
   ``max_speed_m_s * period`` and ``max_angular_speed_rad_s * period`` (a ramp: a jump in the
   target would swing the arm through the bottles and knock them over);
2. runs ``iterations_per_update`` whole-body DLS iterations from the previous joint command
   (a warm start) toward the commanded poses, both hands together because the torso is
   shared; an arm without a goal holds the hand pose it had when its goal was cleared (so it
   does not swing with the torso when the other arm needs the torso);
3. sends the result to the position actuators.

The caller then steps the physics by :attr:`WholeBodyController.substeps`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import mujoco
import numpy as np
import pinocchio as pin

from sas.errors import InputError
from sas.robot.description import RobotDescription
from sas.robot.ik import HandTarget, IKReport, IKSettings, WholeBodyIK
from sas.robot.model import FloatArray, JointMap, RobotModel


class SimulatedRobot(Protocol):
    """What the controller needs of a simulation: its MuJoCo model and data and its robot."""

    @property
    def model(self) -> mujoco.MjModel:
        """The compiled MuJoCo model."""
        ...

    @property
    def data(self) -> mujoco.MjData:
        """The MuJoCo state."""
        ...

    @property
    def robot(self) -> RobotDescription:
        """The description of the robot in the model."""
        ...


@dataclass(frozen=True)
class ControllerSettings:
    """Control period and ramp limits of :class:`WholeBodyController`."""

    control_period_s: float = 0.01
    max_speed_m_s: float = 0.4
    max_angular_speed_rad_s: float = 1.5
    iterations_per_update: int = 1


class WholeBodyController:
    """Cartesian controller of every arm of a simulated robot (see the module docstring)."""

    def __init__(
        self,
        sim: SimulatedRobot,
        settings: ControllerSettings | None = None,
        ik_settings: IKSettings | None = None,
    ) -> None:
        self.settings = settings or ControllerSettings()
        self.sim = sim
        self.robot = RobotModel(sim.robot)
        self.ik = WholeBodyIK(self.robot, ik_settings)
        self.joint_map = JointMap.build(self.robot, sim.model)
        self.q_command: FloatArray = self.joint_map.pin_q(sim.data)
        self._driven = self.ik.active_indices(sim.robot.arm_names)
        self._goals: dict[str, HandTarget] = {}
        self._commanded: dict[str, HandTarget] = {}
        self._holds = {arm: self._current_pose(arm) for arm in sim.robot.arm_names}
        timestep = float(sim.model.opt.timestep)
        self.substeps = max(1, round(self.settings.control_period_s / timestep))

    def set_target(
        self, arm: str, position_m: FloatArray, rotation: FloatArray | None = None
    ) -> None:
        """Make ``arm`` go to ``position_m`` (3,) m with hand ``rotation`` (3, 3) or any."""
        self.sim.robot.arm(arm)
        position = np.asarray(position_m, dtype=np.float64)
        if position.shape != (3,) or not np.all(np.isfinite(position)):
            raise InputError(
                f"target position of {arm} must be 3 finite numbers, not {position_m!r}"
            )
        matrix = None
        if rotation is not None:
            matrix = np.asarray(rotation, dtype=np.float64)
            if matrix.shape != (3, 3) or float(np.abs(matrix.T @ matrix - np.eye(3)).max()) > 1e-6:
                raise InputError(f"target rotation of {arm} must be a 3x3 rotation matrix")
        if arm not in self._commanded:
            self._commanded[arm] = self._current_pose(arm)
        self._goals[arm] = HandTarget(position, matrix)

    def clear_target(self, arm: str) -> None:
        """Stop moving ``arm``: its hand holds its current commanded pose from now on."""
        self.sim.robot.arm(arm)
        self._goals.pop(arm, None)
        self._commanded.pop(arm, None)
        self._holds[arm] = self._current_pose(arm)

    def targets(self) -> dict[str, HandTarget]:
        """The goals of the arms that have one."""
        return dict(self._goals)

    def update(self) -> IKReport:
        """One control step: ramp, IK, actuator targets; the report is against the goals.

        Without any goal nothing moves and the IK is skipped.
        """
        if self._goals:
            self._commanded.update({arm: self._ramp(arm) for arm in self._goals})
            tasks = {arm: self._commanded.get(arm, hold) for arm, hold in self._holds.items()}
            for _ in range(self.settings.iterations_per_update):
                self.q_command = self.ik.step(self.q_command, tasks)
            self.joint_map.set_ctrl(self.sim.data, self.q_command, self._driven)
        return self.ik.report(self.q_command, self._goals, self.settings.iterations_per_update)

    def _current_pose(self, arm: str) -> HandTarget:
        """The hand pose at the current joint command."""
        position, rotation = self.robot.frame_pose(
            self.q_command, self.sim.robot.arm(arm).hand_body
        )
        return HandTarget(position, rotation)

    def _ramp(self, arm: str) -> HandTarget:
        goal, current = self._goals[arm], self._commanded[arm]
        period = self.settings.control_period_s
        offset = goal.position_m - current.position_m
        distance = float(np.linalg.norm(offset))
        reach = self.settings.max_speed_m_s * period
        position = (
            goal.position_m
            if distance <= reach
            else current.position_m + offset * (reach / distance)
        )
        if goal.rotation is None:
            return HandTarget(position, None)
        start = current.rotation if current.rotation is not None else goal.rotation
        rotation_vector = pin.log3(start.T @ goal.rotation)
        angle = float(np.linalg.norm(rotation_vector))
        turn = self.settings.max_angular_speed_rad_s * period
        if angle > turn:
            rotation_vector = rotation_vector * (turn / angle)
        return HandTarget(position, start @ pin.exp3(rotation_vector))

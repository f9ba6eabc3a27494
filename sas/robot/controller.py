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

When the local step gets stuck on a goal (see :class:`ControllerSettings`), the controller
re-plans with a full IK solve and moves there in joint space, then resumes tracking.

Two hands holding one object are *coupled* (:meth:`WholeBodyController.couple`): the follower
has no goal of its own; each control step its task is derived from the leader's commanded pose
(after the ramp) and the follower's fixed pose in the leader's hand frame (the two grips on the
held object), so both hands move as one rigid body and the object is not torn between its two
welds. While hands are coupled no re-plan happens: a joint-space move keeps neither hand on a
path, so it would tear the object.

The caller then steps the physics by :attr:`WholeBodyController.substeps`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Protocol

import mujoco
import numpy as np
import pinocchio as pin

from sas.arrays import FloatArray, length3
from sas.errors import InputError
from sas.robot.description import RobotDescription
from sas.robot.ik import HandTarget, IKSettings, WholeBodyIK
from sas.robot.ik_report import ArmError, IKReport
from sas.robot.model import JointMap, RobotModel

_ROTATION_TOLERANCE = 1e-6
#: A goal's numbers: its position and its rotation's rows (None: any rotation).
_GoalNumbers = tuple[list[float], list[list[float]] | None]


@dataclass(frozen=True)
class Coupling:
    """A follower hand kept at a fixed pose in its leader's hand frame: position (3,) m and
    rotation (3, 3) of the follower's hand frame expressed in the leader's."""

    leader: str
    position_m: FloatArray
    rotation: FloatArray

    def follower_pose(self, leader_m: FloatArray, leader_rotation: FloatArray) -> HandTarget:
        """The follower's pose when the leader's hand is at ``leader_m``, ``leader_rotation``."""
        return HandTarget(
            leader_m + leader_rotation.dot(self.position_m), leader_rotation.dot(self.rotation)
        )


def _is_rotation(rows: list[list[float]]) -> bool:
    """Whether a (3, 3) matrix, given as its ``rows``, is a rotation to 1e-6: every entry of
    ``RᵀR − I`` within it, so a NaN or an infinity anywhere fails ("not <=": a NaN passed
    "> 1e-6" once and reached the IK). Asked of every target sent, so in Python floats: the six
    distinct column products of the symmetric ``RᵀR`` take a quarter of the time of numpy's
    product, difference, absolute value and max (0.9 against 3.3 us; set_target 16 -> 8 us a
    target in a pizza run)."""
    (a, b, c), (d, e, f), (g, h, i) = rows
    return (
        abs(a * a + d * d + g * g - 1.0) <= _ROTATION_TOLERANCE
        and abs(b * b + e * e + h * h - 1.0) <= _ROTATION_TOLERANCE
        and abs(c * c + f * f + i * i - 1.0) <= _ROTATION_TOLERANCE
        and abs(a * b + d * e + g * h) <= _ROTATION_TOLERANCE
        and abs(a * c + d * f + g * i) <= _ROTATION_TOLERANCE
        and abs(b * c + e * f + h * i) <= _ROTATION_TOLERANCE
    )


def _same(a: FloatArray, b: FloatArray) -> bool:
    """Whether two positions or rotations are equal: at once when they are one array (a ramp
    that has arrived commands its goal's own position), else number by number."""
    return a is b or a.tolist() == b.tolist()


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
    """Control period, ramp limits and stall handling of :class:`WholeBodyController`.

    A goal whose ramp is done but whose error has not shrunk for ``stall_updates`` updates
    (the local IK step is stuck, e.g. at a joint limit) is re-planned: a full IK solve (with
    restarts) from the current command, then a joint-space move to that solution at
    ``max_joint_speed_rad_s``; a goal the solve cannot reach is not re-planned again. Only a
    goal that stays put can stall: a goal sent anew every period (a primitive being played)
    is being tracked, and its lag of a few degrees is no stall. Re-planning it would move the
    joints straight to a solution found elsewhere (another posture) while the goal runs on,
    which swings both hands 10-30 cm off their path.
    """

    control_period_s: float = 0.01
    max_speed_m_s: float = 0.4
    max_angular_speed_rad_s: float = 1.5
    iterations_per_update: int = 1
    stall_updates: int = 20
    max_joint_speed_rad_s: float = 1.0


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
        self._actuation = self.joint_map.actuation(self.ik.active_indices(sim.robot.arm_names))
        self._goals: dict[str, HandTarget] = {}
        self._commanded: dict[str, HandTarget] = {}
        self._holds = {arm: self._current_pose(arm) for arm in sim.robot.arm_names}
        self._couplings: dict[str, Coupling] = {}
        self._plan: FloatArray | None = None
        self._stalled = 0
        #: The last watched update's error, or its command and goals to work it out from.
        self._last: float | tuple[FloatArray, dict[str, HandTarget]] = math.inf
        self._unplannable: tuple[float, ...] | None = None
        #: The goals of the last watched update (goals are never changed in place).
        self._watched: dict[str, HandTarget] | None = None
        #: Each goal's numbers as set_target checked them (position, rotation rows or None),
        #: and those of the last watched update: a goal stayed if its numbers did.
        self._goal_numbers: dict[str, _GoalNumbers] = {}
        self._watched_numbers: dict[str, _GoalNumbers] | None = None
        timestep = float(sim.model.opt.timestep)
        self.substeps = max(1, round(self.settings.control_period_s / timestep))

    def set_target(
        self, arm: str, position_m: FloatArray, rotation: FloatArray | None = None
    ) -> None:
        """Make ``arm`` go to ``position_m`` (3,) m with hand ``rotation`` (3, 3) or any."""
        if arm not in self._holds:  # every arm has a hold pose: only an unknown one has none
            self.sim.robot.arm(arm)
        position = np.array(position_m, dtype=np.float64)  # its own: goals never change in place
        values = position.tolist()
        if position.shape != (3,) or not all(map(math.isfinite, values)):
            raise InputError(
                f"target position of {arm} must be 3 finite numbers, not {position_m!r}"
            )
        matrix, rows = None, None
        if rotation is not None:
            matrix = np.array(rotation, dtype=np.float64)
            rows = matrix.tolist()
            if matrix.shape != (3, 3) or not _is_rotation(rows):
                raise InputError(f"target rotation of {arm} must be a 3x3 rotation matrix")
        if arm not in self._commanded:
            self._commanded[arm] = self._current_pose(arm)
        self._goals[arm] = HandTarget(position, matrix)
        self._goal_numbers[arm] = (values, rows)

    def couple(
        self, follower: str, leader: str, position_m: FloatArray, rotation: FloatArray
    ) -> None:
        """Keep ``follower``'s hand at ``position_m`` (3,) and ``rotation`` (3, 3) in
        ``leader``'s hand frame from now on (see the module docstring), until
        :meth:`clear_target` of the follower; its own goal, if any, is dropped."""
        self.sim.robot.arm(follower)
        self.sim.robot.arm(leader)
        if follower == leader or leader in self._couplings:
            raise InputError(f"{follower} cannot follow {leader}: a leader follows no one")
        self._goals.pop(follower, None)
        self._goal_numbers.pop(follower, None)
        self._commanded.pop(follower, None)
        self._plan = None
        self._couplings[follower] = Coupling(
            leader, np.asarray(position_m, dtype=np.float64), np.asarray(rotation, np.float64)
        )

    def coupling(self, follower: str) -> Coupling | None:
        """How ``follower`` follows its leader, ``None`` if it is not coupled."""
        return self._couplings.get(follower)

    def clear_target(self, arm: str) -> None:
        """Stop moving ``arm``: its hand holds its current commanded pose from now on (a
        coupled follower is uncoupled)."""
        self.sim.robot.arm(arm)
        self._couplings.pop(arm, None)
        self._goals.pop(arm, None)
        self._goal_numbers.pop(arm, None)
        self._commanded.pop(arm, None)
        self._holds[arm] = self._current_pose(arm)
        self._plan = None

    def targets(self) -> dict[str, HandTarget]:
        """The goals of the arms that have one."""
        return dict(self._goals)

    def update(self) -> IKReport:
        """One control step (:meth:`step`) and its report against the goals."""
        self.step()
        moving = self._goals or self._couplings
        iterations = self.settings.iterations_per_update if moving else 0
        return self.ik.report(self.q_command, self._goals, iterations)

    def step(self) -> None:
        """One control step: ramp, IK, actuator targets, the watch for a stall. A simulation
        loop calls this rather than :meth:`update`: it does not read a report, and the
        secondary tasks' violations in one cost a tenth of the control step.

        Without any goal nothing moves and the IK is skipped.
        """
        if not self._goals and not self._couplings:
            return
        if self._plan is not None:
            self._follow_plan()
        else:
            commanded = self._commanded
            for arm, goal in self._goals.items():  # a loop: a comprehension's frame costs more
                commanded[arm] = self._ramp(goal, commanded[arm])
            for _ in range(self.settings.iterations_per_update):
                self.q_command = self.ik.step(self.q_command, self._tasks())
        self._actuation.send(self.sim.data, self.q_command)
        if self._plan is None and not self._couplings:
            self._watch_for_stall()

    def _tasks(self) -> dict[str, HandTarget]:
        """Every arm's task: its ramped goal if it has one, else its hold pose; a coupled
        follower's derived from its leader's task."""
        tasks = dict(self._holds)  # every arm, in the robot's order (the hold poses' keys)
        tasks.update(self._commanded)
        for follower, coupling in self._couplings.items():
            leader = tasks[coupling.leader]
            rotation = leader.rotation
            if rotation is None:
                _, rotation = self.robot.frame_pose(
                    self.q_command, self.sim.robot.arm(coupling.leader).hand_body
                )
            tasks[follower] = coupling.follower_pose(leader.position_m, rotation)
        return tasks

    def _goal_key(self) -> tuple[float, ...]:
        """The goals as numbers, to recognise a goal already found unreachable."""
        values: list[float] = []
        for arm, goal in sorted(self._goals.items()):
            values.extend(goal.position_m.tolist())
            if goal.rotation is not None:
                values.extend(goal.rotation.ravel().tolist())
            values.append(float(len(arm)))
        return tuple(values)

    def _watch_for_stall(self) -> None:
        """Count updates without progress once the ramps are done; re-plan when stuck.

        The hands' errors are worked out only for an update that can count: while a ramp
        runs or the goal moves (a primitive being played) the count starts again whatever
        they are, so the update is kept and its error worked out only if the next one
        compares with it (the same error, later: a quarter of the control step saved)."""
        # the goals' numbers as set_target read them, compared at once: a goal being played
        # differs in its first numbers, and one sent anew with the same numbers stayed
        watched = self._watched_numbers
        moved = watched is None or self._goal_numbers != watched
        self._watched_numbers = dict(self._goal_numbers)
        self._watched = dict(self._goals)
        last, self._last = self._last, (self.q_command, self._watched)
        # whether the ramps are done matters only for a goal that stays (rarer than one sent
        # anew every period), so it is asked only then
        if moved or not self._ramps_done():
            self._stalled = 0
            return
        errors = self.ik.errors(self.q_command, self._goals)
        error = self._error(errors)
        self._last = error
        last_error = last if isinstance(last, float) else self._error(self.ik.errors(*last))
        progressing = error < last_error - 1e-5
        if self.ik.converged(errors) or progressing:
            self._stalled = 0
            return
        self._stalled += 1
        if self._stalled < self.settings.stall_updates or self._unplannable == self._goal_key():
            return
        self._stalled = 0
        goals = {arm: self._goals.get(arm, hold) for arm, hold in self._holds.items()}
        result = self.ik.solve(self.q_command, goals)
        if result.report.converged:
            self._plan = result.q
        else:
            self._unplannable = self._goal_key()

    def _ramps_done(self) -> bool:
        """Whether every arm's commanded position has reached its goal's."""
        commanded = self._commanded
        for arm, goal in self._goals.items():
            if not _same(commanded[arm].position_m, goal.position_m):
                return False
        return True

    @staticmethod
    def _error(errors: Mapping[str, ArmError]) -> float:
        """The stall watch's measure of the hands' errors (m, and rad weighted 0.1)."""
        return float(sum(e.position_m + 0.1 * e.orientation_rad for e in errors.values()))

    def _follow_plan(self) -> None:
        """Move the joint command toward the planned configuration at bounded joint speed."""
        assert self._plan is not None
        limit = self.settings.max_joint_speed_rad_s * self.settings.control_period_s
        gap = self._plan - self.q_command
        self.q_command = self.q_command + np.clip(gap, -limit, limit)
        if float(np.max(np.abs(gap))) <= limit:
            self._plan = None
            self._last = math.inf
            self._commanded.update({arm: self._current_pose(arm) for arm in self._goals})

    def _current_pose(self, arm: str) -> HandTarget:
        """The hand pose at the current joint command."""
        position, rotation = self.robot.frame_pose(
            self.q_command, self.sim.robot.arm(arm).hand_body
        )
        return HandTarget(position, rotation)

    def _ramp(self, goal: HandTarget, current: HandTarget) -> HandTarget:
        """The commanded pose one period on from ``current`` toward ``goal``, within the ramp's
        limits. Twice a control period, so the two lengths are worked out in Python floats
        (:func:`sas.arrays.length3`, the numbers of :func:`sas.robot.model.norm`)."""
        settings = self.settings
        period = settings.control_period_s
        (gx, gy, gz), (cx, cy, cz) = goal.position_m.tolist(), current.position_m.tolist()
        distance = length3(gx - cx, gy - cy, gz - cz)
        reach = settings.max_speed_m_s * period
        if distance <= reach:
            position = goal.position_m
        else:
            offset = goal.position_m - current.position_m
            position = current.position_m + offset * (reach / distance)
        if goal.rotation is None:
            return HandTarget(position, None)
        start = current.rotation if current.rotation is not None else goal.rotation
        rotation_vector = pin.log3(start.T.dot(goal.rotation))
        angle = length3(*rotation_vector.tolist())
        turn = settings.max_angular_speed_rad_s * period
        if angle > turn:
            rotation_vector = rotation_vector * (turn / angle)
        return HandTarget(position, start.dot(pin.exp3(rotation_vector)))

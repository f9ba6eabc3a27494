"""Learned primitives and hand commands as behaviours on one arm of a :class:`Plant`.

* :class:`PrimitiveMotion` runs a FOA (:class:`~sas.primitives.LinearDS`) or NOA
  (:class:`~sas.primitives.DMP`) position primitive with its orientation primitive
  (:class:`~sas.primitives.EulerDMP`) in the segment's frame (:mod:`sas.execution.frames`:
  re-targeted to where the target is now, its origin following the target every control
  period), adds a FOA's clearance arch (:mod:`sas.execution.clearance`) and sends the hand pose
  to the whole-body IK every control period. Both primitives start from the hand's pose at rest
  and run toward the taught local goal (the orientation as taught, with the hand's offset from
  the taught start taken off along its shortest rotation: :func:`orientation_path`); a segment
  that enters the shared area's space (the pizza or a bottle beside it) moves on only while
  the plant lets it (:mod:`sas.execution.shared_area`), its clock stopped meanwhile.
  Since the frame, not the goal, follows the object, the
  local motion never changes once started, so it is generated once at the start by
  ``rollout`` at the control period (the same samples as stepping online, tested in
  :mod:`sas.primitives`; a vectorised DMP rollout costs less than a hundred steps) over the
  demonstrated duration plus ``settle_horizon_s`` (a DMP reaches its goal asymptotically) and
  turned into the world's axes (the frame's yaw stays), then read one sample per control
  period, the last one held after that (a primitive not yet within ``goal_tolerance_m`` of its
  goal by then is generated on up to the segment's time limit). It
  succeeds when the primitive has converged (the demonstrated duration has passed, the DS
  state is within ``goal_tolerance_m`` of its goal, the real hand within ``hand_tolerance_m``
  and ``angle_tolerance_rad`` of its target); it fails when the hand cannot follow (further
  than ``tracking_limit_m`` for ``lag_limit_s``: the IK cannot reach) or on timeout. It fails
  at once, saying so, when its target object has fallen off the table (its centre more than
  ``off_table_m`` below the table top, knocked down by a hand or by what a hand carried): no
  hand reaches the floor, and "the IK does not reach" a point near it would hide the cause.
* :class:`HandCommand` closes or opens the gripper (a learned grasp or release), then waits
  ``settle_s`` for the fingers; it succeeds when the physics says the hand holds the object
  (grasp) or holds nothing (release), never because it was commanded. A grasp first holds the
  hand still for ``settle_s`` with the fingers open, so a bottle the fingers brushed on the way
  down stands upright again before the weld fixes how it sits in the hand (a bottle held tilted
  by a few degrees would miss the kitchen's pouring angle).
* :class:`Refusal` fails at once with a reason (a leaf the world cannot execute).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sas.arrays import FloatArray, length, length3
from sas.execution.clearance import Arch, arch
from sas.execution.frames import SegmentFrame, segment_frame
from sas.execution.plant import Plant
from sas.execution.withdrawal import minimum_jerk
from sas.language.ast import PrimitiveKind
from sas.primitives import DMP, EulerDMP, LinearDS
from sas.primitives.rotations import matrix_from_rotation_vector, rotation_vector_from_matrix
from sas.world.behaviour import Behaviour
from sas.world.protocol import BehaviourSpec, BehaviourStatus


@dataclass(frozen=True)
class MotionSettings:
    """Convergence, tracking and timing limits of :class:`PrimitiveMotion` and
    :class:`HandCommand` (metres, seconds, radians); ``settle_horizon_s`` is how long past the
    demonstrated duration a primitive is generated (its approach to the goal); ``max_arch_m``
    bounds a clearance arch's lift and lowering; an object whose centre is ``off_table_m``
    below the table top has fallen off the table."""

    goal_tolerance_m: float = 0.003
    hand_tolerance_m: float = 0.01
    angle_tolerance_rad: float = float(np.deg2rad(5.0))
    tracking_limit_m: float = 0.04
    lag_limit_s: float = 1.0
    timeout_factor: float = 2.0
    timeout_margin_s: float = 3.0
    settle_s: float = 0.25
    settle_horizon_s: float = 1.0
    max_arch_m: float = 0.30
    off_table_m: float = 0.05


class PrimitiveMotion(Behaviour):
    """A learned FOA or NOA segment executed on its arm (see the module docstring)."""

    def __init__(
        self,
        spec: BehaviourSpec,
        plant: Plant,
        position: LinearDS | DMP,
        orientation: EulerDMP,
        settings: MotionSettings | None = None,
    ) -> None:
        super().__init__(spec)
        self.plant = plant
        self.position = position
        self.orientation = orientation
        self.settings = settings or MotionSettings()
        self.frame = SegmentFrame(np.zeros(3), 0.0)
        self.arch = Arch(np.zeros(3), np.zeros(3))
        self._positions_m = np.zeros((1, 3))
        self._shaped_m = np.zeros((1, 3))
        self._rotations = np.eye(3)[None]
        self._world_offsets_m = np.zeros((1, 3))
        self._world_rotations = np.eye(3)[None]
        self._step = 0
        self._target_m = np.zeros(3)
        self._target_rotation = np.eye(3)
        self._lagging_s = 0.0
        self._table_z_m = -np.inf
        self._duration_s = self.duration_s
        self._time_limit_s = self.time_limit_s
        self._period_s = plant.control_period_s
        self._last = 0
        self.waiting_for: str | None = None
        self.waited_s = 0.0  # how long it waited for the shared area (not motion)

    @property
    def duration_s(self) -> float:
        """The demonstrated duration of the segment (s)."""
        return float(self.position.duration_s)

    def target_pose(self) -> tuple[FloatArray, FloatArray]:
        """The hand pose last sent: position (3,) and rotation (3, 3)."""
        return self._target_m.copy(), self._target_rotation.copy()

    def initialise(self, time_s: float) -> None:
        arm = self.spec.arm
        hand_m, hand_rotation = self.plant.commanded_hand_pose(arm)
        origin = self._origin()
        heading = (
            None
            if self.spec.target is None
            else self.plant.approach_heading(arm, self.spec.target, origin)
        )
        self.frame = segment_frame(
            origin,
            heading,
            self.position.start,
            self.position.goal,
            self.orientation,
        )
        period = self.plant.control_period_s
        start = self.frame.to_local(hand_m)
        goal = self.position.goal
        self._positions_m, horizon = self._rollout(start, goal, period)
        self._rotations = orientation_path(
            self.orientation,
            self.frame.rotation_to_taught(hand_rotation),
            self.duration_s,
            period,
            horizon,
        )
        surroundings = self.plant.surroundings(arm)
        self._table_z_m = surroundings.table_z_m
        lift, lower = 0.0, 0.0
        if self.spec.kind is PrimitiveKind.FOA:
            yaw = self.frame.rotation
            lift, lower = arch(
                self.frame.origin_m + self._positions_m @ yaw.T,
                yaw @ self._rotations,
                surroundings,
                self.plant.carried(arm),
                max_height_m=self.settings.max_arch_m,
            )
        self.arch = Arch(start, goal.copy(), lift, lower)
        self._shaped_m = self.arch.apply_all(self._positions_m)
        # the frame's yaw stays for the segment (only its origin follows the object), so each
        # sample is turned into the world's axes here, R q and R R_k, once: one matrix product
        # per sample in a stacked matmul, the same numbers as frame.to_world and
        # frame.rotation_to_world of each sample (tests/execution/test_world_samples.py)
        yaw = self.frame.rotation
        self._world_offsets_m = np.matmul(yaw, self._shaped_m[:, :, None])[:, :, 0]
        self._world_rotations = np.matmul(yaw, self._rotations)
        self._step = 0
        self.waited_s = 0.0
        # asked every control period; the primitive, the settings and the plant's period stay
        # for the segment
        self._duration_s = self.duration_s
        self._time_limit_s = self.time_limit_s
        self._period_s = period
        self._last = len(self._positions_m) - 1
        self._send()

    def update(self, time_s: float) -> BehaviourStatus:
        fallen = self._fallen_target()
        if fallen is not None:
            self.failure_reason = fallen
            return BehaviourStatus.FAILURE
        period = self._period_s
        self.waiting_for = self.plant.shared_area_blocker(self, self.frame.origin_m)
        if self.waiting_for is not None:
            self.waited_s += period
            self._follow_target()
            self._send()
            return BehaviourStatus.RUNNING
        # the hand's distance from its target in Python floats (length3: the same number)
        mx, my, mz = self.plant.measured_hand_position(self.spec.arm).tolist()
        tx, ty, tz = self._target_m.tolist()
        error_m = length3(mx - tx, my - ty, mz - tz)
        settings = self.settings
        self._lagging_s = self._lagging_s + period if error_m > settings.tracking_limit_m else 0.0
        elapsed = self._step * period
        if self._lagging_s >= settings.lag_limit_s:
            self.failure_reason = (
                f"the {self.spec.arm} hand cannot follow {self.spec.task}: "
                f"{error_m * 100:.1f} cm from its target for {self._lagging_s:.1f} s "
                f"(the IK does not reach {np.round(self._target_m, 3).tolist()})"
            )
            return BehaviourStatus.FAILURE
        finished = (
            elapsed >= self._duration_s - 1e-9
            and length(self._local(self._step) - self.arch.goal_m) <= settings.goal_tolerance_m
            and error_m <= settings.hand_tolerance_m
        )
        angle = self._angle_error() if finished or self._lagging_s > 0.0 else 0.0
        if finished and angle <= settings.angle_tolerance_rad:
            return BehaviourStatus.SUCCESS
        if elapsed >= self._time_limit_s:
            self.failure_reason = (
                f"{self.spec.task} timed out after {elapsed:.1f} s (demonstrated "
                f"{self.duration_s:.1f} s): hand {error_m * 100:.1f} cm, "
                f"{np.rad2deg(self._angle_error()):.0f} deg from its target"
            )
            return BehaviourStatus.FAILURE
        self._step += 1
        self._follow_target()
        self._send()
        return BehaviourStatus.RUNNING

    def terminate(self, status: BehaviourStatus) -> None:
        self.plant.hold_arm(self.spec.arm)

    @property
    def time_limit_s(self) -> float:
        """How long the segment may run before it times out (its waits not counted)."""
        return self.settings.timeout_factor * self.duration_s + self.settings.timeout_margin_s

    def _rollout(
        self, start: FloatArray, goal: FloatArray, period_s: float
    ) -> tuple[FloatArray, float]:
        """The local motion (n, 3) and its horizon (s): the demonstrated duration plus
        ``settle_horizon_s``, or, if the primitive is not within ``goal_tolerance_m`` of its
        goal by then, up to :attr:`time_limit_s`. A start much farther from the goal than the
        taught one (a FOA at its speed limit) can still be short of the goal at the end of the
        settling second, and its last sample, held, would never count as arrived."""
        horizon = self.duration_s + self.settings.settle_horizon_s
        positions = self.position.rollout(start, goal, period_s, horizon_s=horizon).positions
        if float(np.linalg.norm(positions[-1] - goal)) > self.settings.goal_tolerance_m:
            horizon = max(horizon, self.time_limit_s)
            positions = self.position.rollout(start, goal, period_s, horizon_s=horizon).positions
        return positions, horizon

    def _angle_error(self) -> float:
        """Angle (rad) between the real hand's rotation and the last target rotation."""
        _, rotation = self.plant.measured_hand_pose(self.spec.arm)
        return _angle_between(rotation, self._target_rotation)

    def _fallen_target(self) -> str | None:
        """Why the segment cannot go on if its target object has fallen off the table."""
        depth_m = self._table_z_m - float(self.frame.origin_m[2])
        if self.spec.target is None or depth_m <= self.settings.off_table_m:
            return None
        return (
            f"{self.spec.task} cannot reach {self.spec.target}: it has fallen off the table "
            f"(it lies at {np.round(self.frame.origin_m, 3).tolist()}, {depth_m:.2f} m below "
            f"the table top; something knocked it down)"
        )

    def _origin(self) -> FloatArray:
        """The target's position now; where it was taken from if this hand holds it."""
        target = self.spec.target
        if target is None:
            return np.zeros(3)
        if self.plant.holder(target) == self.spec.arm:
            return self.plant.taken_from(target)
        return self.plant.object_position(target)

    def _follow_target(self) -> None:
        """Move the frame's origin to the target's position now (the frame's yaw stays): what
        :meth:`SegmentFrame.moved_to` gives, without its copy, since :meth:`_origin` gives an
        array of its own every control period."""
        self.frame = SegmentFrame(self._origin(), self.frame.yaw_rad)

    def _local(self, step: int) -> FloatArray:
        """The local motion's sample at ``step``, the last one held after the rollout's end."""
        local: FloatArray = self._positions_m[min(step, self._last)]
        return local

    def _send(self) -> None:
        index = min(self._step, self._last)
        self._target_m = self.frame.origin_m + self._world_offsets_m[index]
        self._target_rotation = self._world_rotations[index]
        self.plant.set_hand_target(self.spec.arm, self._target_m, self._target_rotation)


class HandCommand(Behaviour):
    """A learned grasp (close) or release (open) of the gripper (see the module docstring)."""

    def __init__(
        self, spec: BehaviourSpec, plant: Plant, settings: MotionSettings | None = None
    ) -> None:
        super().__init__(spec)
        self.plant = plant
        self.settings = settings or MotionSettings()
        self.closing = spec.kind is PrimitiveKind.GRASP
        self._started_s = 0.0
        self._commanded = False

    def initialise(self, time_s: float) -> None:
        self._started_s = time_s
        self._commanded = False
        self.plant.hold_arm(self.spec.arm)
        if not self.closing:
            self._command(time_s)

    def update(self, time_s: float) -> BehaviourStatus:
        if not self._commanded:
            if time_s - self._started_s < self.settings.settle_s - 1e-9:
                return BehaviourStatus.RUNNING
            self._command(time_s)
        if time_s - self._started_s < self.settings.settle_s - 1e-9:
            return BehaviourStatus.RUNNING
        held = self.plant.held(self.spec.arm)
        if not self.closing:
            if held is None:
                return BehaviourStatus.SUCCESS
            self.failure_reason = f"the {self.spec.arm} hand still holds {held} after opening"
            return BehaviourStatus.FAILURE
        wanted = self.spec.subject
        if held is not None and (wanted is None or held == wanted):
            return BehaviourStatus.SUCCESS
        if held is not None:
            self.failure_reason = f"the {self.spec.arm} hand closed on {held}, not {wanted}"
            return BehaviourStatus.FAILURE
        hand_m, _ = self.plant.measured_hand_pose(self.spec.arm)
        where = ""
        if wanted is not None:
            distance = float(np.linalg.norm(self.plant.object_position(wanted) - hand_m))
            where = f": the hand is {distance * 100:.1f} cm from the {wanted}'s centre"
        self.failure_reason = f"the {self.spec.arm} hand closed on nothing{where}"
        return BehaviourStatus.FAILURE

    def terminate(self, status: BehaviourStatus) -> None:
        """Nothing to undo: the gripper stays as commanded (holding what it grasped)."""

    def _command(self, time_s: float) -> None:
        self.plant.set_gripper(self.spec.arm, closed=self.closing)
        self._commanded = True
        self._started_s = time_s


class Refusal(Behaviour):
    """A behaviour the world cannot execute: it fails on its first tick with ``reason``."""

    def __init__(self, spec: BehaviourSpec, reason: str) -> None:
        super().__init__(spec)
        self.reason = reason

    def initialise(self, time_s: float) -> None:
        """Nothing to prepare."""

    def update(self, time_s: float) -> BehaviourStatus:
        self.failure_reason = self.reason
        return BehaviourStatus.FAILURE

    def terminate(self, status: BehaviourStatus) -> None:
        """Nothing to release."""


def _angle_between(first: FloatArray, second: FloatArray) -> float:
    """Angle (rad) of the rotation taking ``first`` (3, 3) to ``second`` (3, 3)."""
    cosine = (float(np.trace(first.T @ second)) - 1.0) / 2.0
    return float(np.arccos(np.clip(cosine, -1.0, 1.0)))


def orientation_path(
    orientation: EulerDMP,
    start: FloatArray,
    duration_s: float,
    period_s: float,
    horizon_s: float,
) -> FloatArray:
    """Hand rotations (taught frame), shape (n, 3, 3), one per ``period_s`` up to
    ``horizon_s``, of ``orientation`` run from the hand's rotation ``start`` (3, 3): the taught
    orientation motion ``R_k`` (the primitive from its own start to its goal) with the hand's
    offset from the taught start, ``Δ = R_start R_0ᵀ``, taken off along its shortest rotation as
    the segment runs: ``exp((1 − s(t/T)) log Δ) R_k``, ``s`` the minimum-jerk profile over the
    demonstrated duration ``T`` (``duration_s``). Rolling the Euler angles out from the hand's
    own start instead bends the path through all three angles at once: a hand that grasped a
    bottle from a turned heading tipped over on its way to the pizza, the wrist ran into its
    limits and the IK swung the elbow over the other arm's side (arm-against-arm contacts)."""
    taught = orientation.to_rotations(
        orientation.rollout(
            orientation.start,
            orientation.goal,
            period_s,
            duration_s=duration_s,
            horizon_s=horizon_s,
        ).positions
    )
    offset = rotation_vector_from_matrix(np.asarray(start, dtype=np.float64) @ taught[0].T)
    progress = np.arange(len(taught), dtype=np.float64) * (period_s / max(duration_s, period_s))
    remaining = 1.0 - minimum_jerk(progress)
    shaped: FloatArray = matrix_from_rotation_vector(remaining[:, None] * offset) @ taught
    return shaped

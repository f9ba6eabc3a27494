"""Whole-body damped least-squares IK of both hands with the paper's null-space tasks (III-A).

One iteration, for the arms that have a target (the torso is shared, so both hands are solved
together instead of two controllers fighting over the torso joints):

    e   = [p_t - p ; log3(R_t R^T)] per active hand (clipped per iteration)
    J#  = J^T (J J^T + lambda^2 I)^-1                     damped pseudo-inverse
    dq  = J# e + (I - J+ J) sum_k dq_k                   secondary tasks in the null space
    q  <- clip(q + dq, q_min, q_max)                      joint limits inside the iteration

over the coordinates of the torso and of the active arms (an arm without a target keeps its
joints); J+ is the undamped pseudo-inverse, so the projector is exact. Without the clamp
inside the loop a joint stuck at a limit leaves a steady error of centimetres. The clamp alone
is not enough either: it takes away the part of ``dq`` that the limited joint was to give and
the hand falls behind, so a joint that ``dq`` carries past a limit is *saturated* (as in
saturation in the null space, Flacco et al. 2012): it goes to the limit, its column leaves
``J`` (and the projector), its motion ``J_s dq_s`` is taken off ``e``, and ``dq`` is solved again
over the other joints. The secondary tasks are torso bounds, shoulder posture and the elbow
sphere (the paper's), and joint range (arm joints kept ``margin`` off their limits, which keeps
the elbow bent, away from the stretched-arm singularity). The two without violations (shoulder
posture, joint range) are preferences: they act in the null space of the hands *and* of the
torso joints that the bounds task is pulling back, so that a preference never pushes the torso
out of its bounds (summed with the bounds task, the joint range left the torso pitch out by
0.01 rad at converged solutions near the chest). The tasks are not guaranteed, so the report
lists their violations at the result. An unreachable target ends after
``max_iterations`` with ``converged = False`` (or :class:`UnreachableTargetError` from
:meth:`WholeBodyIK.solve_or_raise`), never a hang.

The iteration runs every control period, so it is compiled: Pinocchio computes the kinematics
here and ``sas/robot/_ik_kernel.c`` (built by ``pip install``) does the rest, where numpy spent
more on dispatching ninety calls on small matrices than on their arithmetic. The same
iteration in plain numpy is tests/robot/reference_ik.py, and the tests hold the two together.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from sas.arrays import FloatArray, IntArray
from sas.errors import InputError, SasError
from sas.robot import _ik_kernel
from sas.robot.ik_report import ArmError, IKReport, IKResult, worst_error
from sas.robot.kinematics import KinematicState
from sas.robot.model import RobotModel, norm
from sas.robot.tasks.base import NullSpaceTask
from sas.robot.tasks.elbow_sphere import ElbowSphereTask
from sas.robot.tasks.joint_range import JointRangeTask
from sas.robot.tasks.shoulder_posture import ShoulderPostureTask
from sas.robot.tasks.torso_bounds import TorsoBoundsTask

#: Damping of the null-space projector: tiny, only to keep it finite at singularities.
_PROJECTOR_DAMPING = 1e-4


class UnreachableTargetError(SasError):
    """The IK could not bring a hand to its target within tolerance."""


@dataclass(frozen=True)
class HandTarget:
    """Target pose of one hand frame: position (3,) m, rotation (3, 3) or ``None`` (free)."""

    position_m: FloatArray
    rotation: FloatArray | None = None


@dataclass(frozen=True)
class IKSettings:
    """Numerical settings of the DLS iteration.

    ``damping`` is lambda; ``max_step_m`` / ``max_step_rad`` clip the hand error used in one
    iteration (large errors are taken in several steps); converged means every active hand
    within ``position_tolerance_m`` and ``orientation_tolerance_rad``. A solve that does not
    converge from its start is restarted up to ``restarts`` times from configurations drawn
    (with ``restart_seed``) inside the joint limits and the torso bounds: a local method can
    stall at joint limits while a solution exists in another posture. The damping must be
    positive: it is what keeps the step's system regular at a singular posture.
    """

    damping: float = 0.02
    max_step_m: float = 0.08
    max_step_rad: float = 0.4
    position_tolerance_m: float = 1e-3
    orientation_tolerance_rad: float = np.deg2rad(1.0)
    max_iterations: int = 300
    restarts: int = 6
    restart_seed: int = 0

    def __post_init__(self) -> None:
        if not self.damping > 0.0:  # "not >": a NaN is refused too
            raise InputError(f"IK damping must be positive, not {self.damping!r}")


class WholeBodyIK:
    """The whole-body DLS IK of a :class:`RobotModel` (see the module docstring)."""

    def __init__(self, robot: RobotModel, settings: IKSettings | None = None) -> None:
        self.robot = robot
        self.settings = settings or IKSettings()
        description = robot.description
        self._hand_frame = {arm.name: robot.frame_id(arm.hand_body) for arm in description.arms}
        self._torso = robot.q_indices(description.torso_joints)
        self._arm_joints = {arm.name: robot.q_indices(arm.joints) for arm in description.arms}
        natural = description.natural_shoulder_rad
        self.shoulder_posture = ShoulderPostureTask(
            natural_rad=tuple(
                (arm.name, robot.q_index(j), float(natural[j]))
                for arm in description.arms
                for j in arm.shoulder_joints
            )
        )
        sphere = description.elbow_sphere
        self.torso_bounds = TorsoBoundsTask(
            bounds_rad=tuple(
                (joint, robot.q_index(joint), bound)
                for joint, bound in description.torso_bounds_rad.items()
            )
        )
        self.joint_range = JointRangeTask(
            limits_rad=tuple(
                (
                    arm.name,
                    robot.q_index(joint),
                    float(robot.lower_rad[robot.q_index(joint)]),
                    float(robot.upper_rad[robot.q_index(joint)]),
                )
                for arm in description.arms
                for joint in arm.joints
            )
        )
        #: Tasks without violations: postures the hands and the constraints may override.
        self.preferences: tuple[NullSpaceTask, ...] = (self.shoulder_posture, self.joint_range)
        self.elbow_sphere = ElbowSphereTask(
            elbow_frames=tuple(
                (arm.name, robot.frame_id(arm.elbow_body)) for arm in description.arms
            ),
            center_frame=robot.frame_id(sphere.center_body),
            center_offset_m=sphere.center_offset_m,
            radius_m=sphere.radius_m,
        )
        self.tasks: tuple[NullSpaceTask, ...] = (
            self.torso_bounds,
            self.shoulder_posture,
            self.elbow_sphere,
            self.joint_range,
        )
        self._active_cache: dict[tuple[str, ...], tuple[IntArray, dict[int, int]]] = {}
        self._kernel_plans: dict[tuple[str, ...], object] = {}
        self._arms_of: dict[tuple[str, ...], tuple[str, ...]] = {}
        self._restart_low = robot.lower_rad.copy()
        self._restart_high = robot.upper_rad.copy()
        for joint, bound in description.torso_bounds_rad.items():
            self._restart_low[robot.q_index(joint)] = bound.low
            self._restart_high[robot.q_index(joint)] = bound.high

    def active_indices(self, arms: tuple[str, ...]) -> IntArray:
        """Coordinates moved when ``arms`` have targets: the torso and those arms' chains."""
        return self._active(arms)[0]

    def _active(self, arms: tuple[str, ...]) -> tuple[IntArray, dict[int, int]]:
        """Active coordinates of ``arms`` and their columns, computed once per arm set."""
        if arms not in self._active_cache:
            active = np.concatenate([self._torso, *(self._arm_joints[arm] for arm in arms)])
            columns = {int(index): column for column, index in enumerate(active)}
            self._active_cache[arms] = (active, columns)
        return self._active_cache[arms]

    def step(self, q: FloatArray, targets: Mapping[str, HandTarget]) -> FloatArray:
        """One DLS iteration from ``q`` toward ``targets`` (a new array; ``q`` is untouched).

        A joint the step would carry past a limit is saturated (see the module docstring): it
        moves to the limit, the hands' error left by that is taken off the error, and the
        step is solved again over the other joints, until no more joints saturate. Pinocchio
        computes the kinematics; the compiled kernel (``sas/robot/_ik_kernel.c``) the rest.
        """
        arms = self._known_arms(targets)
        q_next = q.copy()
        if not arms:
            return q_next
        plan = self._kernel_plans.get(arms)
        if plan is None:
            plan = self._kernel_plans[arms] = self._kernel_plan(arms)
        model, data = self.robot.model, self.robot.data
        # the joint Jacobians' pass places the joints too: only the frames are left; the plan
        # reads both where Pinocchio keeps them
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        _ik_kernel.step(plan, q_next, tuple(self._goal(targets[arm]) for arm in arms))
        return q_next

    @staticmethod
    def _goal(target: HandTarget) -> tuple[FloatArray, FloatArray | None]:
        rotation = target.rotation
        return (
            np.asarray(target.position_m, dtype=np.float64),
            None if rotation is None else np.asarray(rotation, dtype=np.float64),
        )

    def _kernel_plan(self, arms: tuple[str, ...]) -> object:
        """What the kernel's steps for ``arms`` read besides q and the targets: the active
        coordinates and their limits, the tasks' joints and gains, the settings, and live views
        of Pinocchio's joint Jacobians and of the hands', the sphere centre's and the elbows'
        placements, each with the coordinates that move it."""
        active, columns = self._active(arms)
        state = KinematicState(self.robot, self.robot.home_q(), active, columns)  # columns only
        sphere = self.elbow_sphere
        scalars = (
            self.settings.damping,
            _PROJECTOR_DAMPING,
            self.settings.max_step_m,
            self.settings.max_step_rad,
            self.torso_bounds.gain,
            self.shoulder_posture.gain,
            self.joint_range.gain,
            sphere.gain,
            sphere.radius_m,
            sphere.margin_m,
        )
        arrays = (
            active.astype(np.int64),
            self.robot.lower_rad[active],
            self.robot.upper_rad[active],
            *self.torso_bounds.plan(state),
            *self.shoulder_posture.plan(state, arms),
            *self.joint_range.plan(state, arms),
            np.array(scalars, dtype=np.float64),
            sphere.offset,
        )
        frames = (
            *(self._hand_frame[arm] for arm in arms),
            sphere.center_frame,
            *(frame for arm, frame in sphere.elbow_frames if arm in arms),
        )
        data = self.robot.data
        placed = tuple(
            (data.oMf[f].translation, data.oMf[f].rotation, self._support(f)) for f in frames
        )
        return _ik_kernel.plan(arrays, data.J, placed, len(arms))

    def _support(self, frame: int) -> IntArray:
        """1 at the velocity coordinates that move ``frame`` (its joint's chain), else 0."""
        model = self.robot.model
        support = np.zeros(model.nv, dtype=np.int64)
        for joint in model.supports[model.frames[frame].parentJoint]:
            if joint:  # not the universe
                first = model.joints[joint].idx_v
                support[first : first + model.joints[joint].nv] = 1
        return support

    def report(self, q: FloatArray, targets: Mapping[str, HandTarget], iterations: int) -> IKReport:
        """Errors, violations and convergence of configuration ``q`` for ``targets``."""
        errors = self.errors(q, targets)
        arms = self._known_arms(targets)
        state = KinematicState(self.robot, q, *self._active(arms))
        violations = tuple(v for task in self.tasks for v in task.violations(state, arms))
        return IKReport(errors, violations, self.converged(errors), iterations)

    def errors(self, q: FloatArray, targets: Mapping[str, HandTarget]) -> dict[str, ArmError]:
        """Each target hand's error at ``q``: :meth:`report` without the secondary tasks."""
        arms = self._known_arms(targets)
        state = KinematicState(self.robot, q, *self._active(arms))
        return {a: ArmError(*map(norm, self._hand_error(state, a, targets[a]))) for a in arms}

    def converged(self, errors: Mapping[str, ArmError]) -> bool:
        """Whether every hand of ``errors`` is within the tolerances."""
        return all(
            e.position_m <= self.settings.position_tolerance_m
            and e.orientation_rad <= self.settings.orientation_tolerance_rad
            for e in errors.values()
        )

    def solve(
        self, q0: FloatArray, targets: Mapping[str, HandTarget], max_iterations: int | None = None
    ) -> IKResult:
        """Iterate from ``q0`` until the hands converge and the null-space tasks hold.

        Each attempt stops at ``max_iterations`` (settings' default) at the latest; if it does
        not converge with every task holding, up to ``settings.restarts`` more attempts start
        from drawn configurations. Returns the first clean solution, else the attempt with the
        smallest hand error; ``report.iterations`` counts every attempt's iterations.
        """
        limit = self.settings.max_iterations if max_iterations is None else max_iterations
        rng = np.random.default_rng(self.settings.restart_seed)
        active = self.active_indices(self._known_arms(targets))
        best: IKResult | None = None
        total = 0
        start = q0.copy()
        for _attempt in range(self.settings.restarts + 1):
            result = self._attempt(start, targets, limit)
            total += result.report.iterations
            if best is None or worst_error(result.report) < worst_error(best.report):
                best = result
            if result.report.converged and not result.report.violations:
                best = result
                break
            start = q0.copy()
            start[active] = rng.uniform(self._restart_low[active], self._restart_high[active])
        assert best is not None
        report = best.report
        final = IKReport(report.errors, report.violations, report.converged, total)
        return IKResult(q=best.q, report=final)

    def _attempt(self, q0: FloatArray, targets: Mapping[str, HandTarget], limit: int) -> IKResult:
        """One local DLS descent from ``q0`` (at most ``limit`` iterations)."""
        q = q0.copy()
        report = self.report(q, targets, 0)
        for iteration in range(1, limit + 1):
            q_next = self.step(q, targets)
            settled = float(np.max(np.abs(q_next - q), initial=0.0)) < 1e-5
            q = q_next
            if settled or iteration == limit or iteration % 5 == 0:
                report = self.report(q, targets, iteration)
                if settled or (report.converged and not report.violations):
                    break
        return IKResult(q=q, report=report)

    def solve_or_raise(
        self, q0: FloatArray, targets: Mapping[str, HandTarget], max_iterations: int | None = None
    ) -> IKResult:
        """:meth:`solve`, raising :class:`UnreachableTargetError` when it does not converge."""
        result = self.solve(q0, targets, max_iterations)
        if not result.report.converged:
            raise UnreachableTargetError(result.report.describe())
        return result

    def _known_arms(self, targets: Mapping[str, HandTarget]) -> tuple[str, ...]:
        named = tuple(targets)
        found = self._arms_of.get(named)
        if found is not None:
            return found
        unknown = set(targets) - set(self._hand_frame)
        if unknown:
            raise SasError(
                f"no arm {sorted(unknown)} on {self.robot.description.name}; "
                f"arms: {', '.join(self._hand_frame)}"
            )
        found = tuple(arm for arm in self._hand_frame if arm in targets)
        self._arms_of[named] = found
        return found

    def _hand_error(
        self, state: KinematicState, arm: str, target: HandTarget
    ) -> tuple[FloatArray, FloatArray]:
        placement = state.placement(self._hand_frame[arm])  # read at once, not copied
        linear = np.asarray(target.position_m, dtype=np.float64) - placement.translation
        if target.rotation is None:
            return linear, np.zeros(3)
        angular: FloatArray = pin.log3(np.asarray(target.rotation).dot(placement.rotation.T))
        return linear, angular

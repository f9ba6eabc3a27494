"""Whole-body DLS IK: convergence on reachable targets, null-space tasks, clear failures."""

from __future__ import annotations

import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.robot.description import RobotDescription
from sas.robot.ik import HandTarget, UnreachableTargetError, WholeBodyIK
from sas.robot.kinematics import KinematicState
from sas.robot.model import RobotModel
from sas.sim.grasping import side_grasp_rotation
from sas.sim.layout import AREAS, BOTTLE_HEIGHT_M, TABLE_TOP_Z_M

ONE_DEGREE = np.deg2rad(1.0)


@st.composite
def table_targets(draw: st.DrawFn) -> tuple[str, HandTarget]:
    """A hand pose over a work area: side grasp facing away from the robot, at a drawn height."""
    arm = draw(st.sampled_from(["left", "right"]))
    area = AREAS[draw(st.sampled_from(sorted(AREAS)))]
    x = draw(st.floats(*area.x_m))
    y = draw(st.floats(*area.y_m))
    z = draw(st.floats(TABLE_TOP_Z_M + BOTTLE_HEIGHT_M / 2, TABLE_TOP_Z_M + 0.35))
    shoulder_y = 0.1081 if arm == "left" else -0.1081
    rotation = side_grasp_rotation(np.array([x, y - shoulder_y, 0.0]))
    return arm, HandTarget(np.array([x, y, z]), rotation)


@settings(max_examples=150)
@given(table_targets())
def test_reachable_targets_converge_with_the_null_space_tasks_holding(
    ik: WholeBodyIK, robot: RobotModel, target: tuple[str, HandTarget]
) -> None:
    arm, hand = target
    result = ik.solve(robot.home_q(), {arm: hand})
    report = result.report
    assert report.converged, report.describe()
    assert report.errors[arm].position_m <= 1e-3
    assert report.errors[arm].orientation_rad <= ONE_DEGREE
    assert report.iterations <= ik.settings.max_iterations * (ik.settings.restarts + 1)
    assert report.violations == (), report.describe()
    assert np.all(result.q >= robot.lower_rad) and np.all(result.q <= robot.upper_rad)


def test_both_hands_are_solved_together(ik: WholeBodyIK, robot: RobotModel) -> None:
    targets = {
        "left": HandTarget(
            np.array([0.45, 0.30, 0.90]), side_grasp_rotation(np.array([1, 0.3, 0]))
        ),
        "right": HandTarget(np.array([0.45, -0.05, 0.95]), None),
    }
    report = ik.solve(robot.home_q(), targets).report
    assert report.converged and set(report.errors) == {"left", "right"}
    assert report.errors["right"].orientation_rad == 0.0


def test_an_arm_without_target_keeps_its_joints(
    ik: WholeBodyIK, robot: RobotModel, description: RobotDescription
) -> None:
    home = robot.home_q()
    result = ik.solve(home, {"left": HandTarget(np.array([0.5, -0.3, 0.9]), None)})
    right = robot.q_indices(description.arm("right").joints)
    np.testing.assert_array_equal(result.q[right], home[right])
    assert result.report.converged


def test_unreachable_target_fails_clearly_and_quickly(ik: WholeBodyIK, robot: RobotModel) -> None:
    far = {"left": HandTarget(np.array([2.0, 0.5, 1.0]), np.eye(3))}
    start = time.perf_counter()
    result = ik.solve(robot.home_q(), far)
    assert time.perf_counter() - start < 5.0
    assert not result.report.converged
    assert result.report.errors["left"].position_m > 0.5
    assert np.all(result.q >= robot.lower_rad) and np.all(result.q <= robot.upper_rad)
    with pytest.raises(UnreachableTargetError, match="NOT converged"):
        ik.solve_or_raise(robot.home_q(), far, max_iterations=50)


def test_unknown_arm_is_refused(ik: WholeBodyIK, robot: RobotModel) -> None:
    with pytest.raises(Exception, match="no arm"):
        ik.step(robot.home_q(), {"third": HandTarget(np.zeros(3))})


def test_torso_outside_its_bounds_is_reported(ik: WholeBodyIK, robot: RobotModel) -> None:
    q = robot.home_q()
    q[robot.q_index("torso_yaw")] = 1.2  # inside the joint limit 1.3, outside the bound 1.0
    report = ik.report(q, {}, 0)
    subjects = {(v.task, v.subject) for v in report.violations}
    assert ("torso_bounds", "torso_yaw") in subjects
    violation = next(v for v in report.violations if v.subject == "torso_yaw")
    assert violation.amount == pytest.approx(0.2)


def test_torso_bounds_task_pulls_back_inside(ik: WholeBodyIK, robot: RobotModel) -> None:
    q = robot.home_q()
    q[robot.q_index("torso_pitch")] = 0.75
    task = ik.tasks[0]
    state = KinematicState(robot, q, ik.active_indices(("left",)))
    velocity = task.velocity(state, ("left",))
    column = state.column(robot.q_index("torso_pitch"))
    assert column is not None and velocity[column] < 0.0


def test_elbow_inside_the_sphere_is_reported_and_pushed_out(
    ik: WholeBodyIK, robot: RobotModel, description: RobotDescription
) -> None:
    """Point the left upper arm at the sphere's centre: the elbow is inside; a step moves it out."""
    q = robot.home_q()
    for joint, angle in (("left_shoulder_pitch", 0.0), ("left_shoulder_roll", -0.8)):
        q[robot.q_index(joint)] = angle
    sphere = ik.tasks[2]
    state = KinematicState(robot, q, ik.active_indices(("left",)))
    violations = sphere.violations(state, ("left",))
    assert [v.subject for v in violations] == ["left"]
    velocity = sphere.velocity(state, ("left",))
    q_next = q.copy()
    q_next[state.active] += 0.1 * velocity
    after = sphere.violations(KinematicState(robot, q_next, state.active), ("left",))
    depth_after = after[0].amount if after else 0.0
    assert depth_after < violations[0].amount

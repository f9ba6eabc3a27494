"""Whole-body DLS IK: convergence on reachable targets, null-space tasks, clear failures."""

from __future__ import annotations

import itertools
import time

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.resources import shipped_ltm
from sas.robot.description import RobotDescription
from sas.robot.ik import HandTarget, UnreachableTargetError, WholeBodyIK
from sas.robot.kinematics import KinematicState
from sas.robot.model import RobotModel
from sas.robot.tasks.joint_range import JointRangeTask
from sas.scene import load_scene
from sas.sim.grasping import side_grasp_rotation

ONE_DEGREE = np.deg2rad(1.0)

PIZZA_SCENE = load_scene(shipped_ltm("pizza.scene.toml"))

BOTTLE_HEIGHT_M = 0.18  # the pizza scene's bottles
TABLE_TOP_Z_M = 0.75  # the room's table top


@st.composite
def table_targets(draw: st.DrawFn) -> tuple[str, HandTarget]:
    """A hand pose over a work area: side grasp facing away from the robot, at a drawn height."""
    arm = draw(st.sampled_from(["left", "right"]))
    area = PIZZA_SCENE.areas[draw(st.sampled_from(sorted(PIZZA_SCENE.areas)))]
    x = draw(st.floats(area.min_m[0], area.max_m[0]))
    y = draw(st.floats(area.min_m[1], area.max_m[1]))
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
    # "quickly": it gives up after its bounded attempts, on the CPU clock (wall time under a
    # loaded machine said nothing about the solve and failed at load 6)
    start = time.process_time()
    result = ik.solve(robot.home_q(), far)
    assert time.process_time() - start < 5.0
    attempts = ik.settings.restarts + 1
    assert result.report.iterations <= attempts * ik.settings.max_iterations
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


@pytest.mark.parametrize("joint", ["right_elbow", "right_wrist_roll"])
def test_a_joint_at_its_limit_leaves_its_motion_to_the_other_joints(
    ik: WholeBodyIK, robot: RobotModel, description: RobotDescription, joint: str
) -> None:
    """A joint at its upper limit, the hand's target where 0.05 rad more of that joint would
    take it: the joint stays at the limit and one step takes the hand most of the way there
    (a plain clamp of the step leaves 40-60 % of the error: the DLS gives the motion mostly to
    the joint that produces it most directly)."""
    q = robot.home_q()
    index = robot.q_index(joint)
    q[index] = robot.upper_rad[index]
    hand = description.arm("right").hand_body
    position, rotation = robot.frame_pose(q, hand)
    state = KinematicState(robot, q, ik.active_indices(("right",)))
    column = state.column(index)
    assert column is not None
    motion = 0.05 * state.jacobian(robot.frame_id(hand))[:, column]
    target = {"right": HandTarget(position + motion[:3], pin.exp3(motion[3:]) @ rotation)}
    before = ik.report(q, target, 0).errors["right"]
    q_next = ik.step(q, target)
    after = ik.report(q_next, target, 0).errors["right"]
    assert q_next[index] <= robot.upper_rad[index]
    assert after.position_m < 0.25 * before.position_m
    assert after.orientation_rad < 0.25 * before.orientation_rad


#: Seed 29 of the learned pizza task, right arm alone, before the fix: the pose (Pinocchio q)
#: when the right hand took up the basil at the far left, and its goal every 0.1 s of the pour
#: that followed (position m, rotation vector rad): lift 30 cm with the bottle tilting, then
#: carry it over the pizza. Tracked with one DLS step per 10 ms, the elbow ran into its
#: stretched limit (0 rad), the wrist and the torso pitch into theirs, and the hand fell 40 cm
#: behind while the arm swung through the body.
BASIL_START_Q = (
    0.981, 0.257, 0.000, 0.550, -0.298, 0.247, 0.230, -2.054, 0.567, 0.397, -0.940, 0.000,
    0.000, -0.755, -0.359, -0.128, -1.291, -0.275, 0.293, 1.024, 0.000, 0.000,
)  # fmt: skip
BASIL_POUR_GOALS = (
    ((0.507, 0.355, 0.839), (0.03, 0.032, 1.788)),
    ((0.507, 0.355, 0.84), (0.161, 0.171, 1.797)),
    ((0.507, 0.355, 0.841), (0.403, 0.429, 1.795)),
    ((0.507, 0.355, 0.849), (0.731, 0.776, 1.755)),
    ((0.507, 0.355, 0.868), (1.109, 1.174, 1.659)),
    ((0.507, 0.355, 0.907), (1.502, 1.587, 1.501)),
    ((0.507, 0.355, 0.968), (1.885, 1.985, 1.29)),
    ((0.507, 0.355, 1.046), (-1.889, -1.981, -0.875)),
    ((0.507, 0.355, 1.117), (-1.697, -1.771, -0.506)),
    ((0.507, 0.354, 1.139), (-1.489, -1.547, -0.252)),
    ((0.503, 0.327, 1.125), (-1.289, -1.334, -0.081)),
    ((0.496, 0.267, 1.094), (-1.11, -1.145, 0.041)),
    ((0.486, 0.184, 1.051), (-0.956, -0.985, 0.136)),
    ((0.475, 0.091, 1.004), (-0.825, -0.849, 0.219)),
    ((0.465, 0.005, 0.96), (-0.713, -0.734, 0.293)),
    ((0.457, -0.06, 0.926), (-0.614, -0.634, 0.359)),
    ((0.453, -0.095, 0.909), (-0.528, -0.545, 0.411)),
    ((0.452, -0.098, 0.904), (-0.452, -0.467, 0.446)),
    ((0.452, -0.098, 0.891), (-0.383, -0.396, 0.461)),
    ((0.452, -0.098, 0.876), (-0.327, -0.335, 0.457)),
)


def test_the_hand_follows_the_lift_and_carry_that_lost_it(
    ik: WholeBodyIK, robot: RobotModel, description: RobotDescription
) -> None:
    """The goals of :data:`BASIL_POUR_GOALS`, interpolated every 10 ms (rotation along the
    geodesic), one DLS step each as the controller does, the left hand held where it rests:
    the right hand stays within 2 cm of its goal all the way (it fell 66 cm behind)."""
    q = np.array(BASIL_START_Q)
    right, left = (description.arm(a).hand_body for a in ("right", "left"))
    hold = HandTarget(*robot.frame_pose(q, left))
    goals = [(np.array(p), pin.exp3(np.array(r))) for p, r in BASIL_POUR_GOALS]
    worst_m = 0.0
    for (p0, r0), (p1, r1) in itertools.pairwise(goals):
        turn = pin.log3(r0.T @ r1)
        for s in np.linspace(0.1, 1.0, 10):
            goal = HandTarget(p0 + s * (p1 - p0), r0 @ pin.exp3(s * turn))
            q = ik.step(q, {"right": goal, "left": hold})
            worst_m = max(
                worst_m, float(np.linalg.norm(robot.frame_pose(q, right)[0] - goal.position_m))
            )
    assert worst_m < 0.02
    assert np.linalg.norm(robot.frame_pose(q, left)[0] - hold.position_m) < 0.01


@settings(max_examples=200)
@given(
    joint=st.sampled_from(["left_elbow", "right_elbow", "left_wrist_pitch", "right_shoulder_yaw"]),
    fraction=st.floats(0.0, 1.0),
)
def test_joint_range_task_pulls_only_joints_near_a_limit_and_inward(
    ik: WholeBodyIK, robot: RobotModel, joint: str, fraction: float
) -> None:
    """Anywhere in a joint's range the task's velocity points inward, is zero farther than the
    margin from both limits, and is only given to the arms that have a target."""
    task = next(t for t in ik.tasks if isinstance(t, JointRangeTask))
    index = robot.q_index(joint)
    low, high = robot.lower_rad[index], robot.upper_rad[index]
    q = robot.home_q()
    q[index] = low + fraction * (high - low)
    arm = joint.split("_")[0]
    state = KinematicState(robot, q, ik.active_indices((arm,)))
    column = state.column(index)
    assert column is not None
    velocity = task.velocity(state, (arm,))[column]
    inside = low + task.margin_rad <= q[index] <= high - task.margin_rad
    if inside:
        assert velocity == 0.0
    else:
        assert velocity * ((low + high) / 2 - q[index]) > 0.0
    other = "left" if arm == "right" else "right"
    assert not np.any(task.velocity(state, (other,)))
    assert task.violations(state, (arm,)) == ()

"""The compiled IK step (sas/robot/_ik_kernel.c) computes the plain numpy step's iteration.

The kernel does in C what tests/robot/reference_ik.py does with the tasks' own velocities,
explicit projectors and numpy's solve. Its arithmetic differs in the last bits (Cholesky
instead of LU, projections applied instead of formed), so the two are compared to a tolerance,
over drawn configurations that reach every branch: saturated joints, locked torso joints with
preferences acting, elbows inside the sphere's margin, free orientations, rotations near 0 and
near pi (where the rotation vector needs care).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.robot import _ik_kernel
from sas.robot.ik import HandTarget, WholeBodyIK
from sas.robot.kinematics import KinematicState
from sas.robot.model import RobotModel
from tests.robot.reference_ik import reference_step

TOLERANCE = 1e-10  # rad per joint; the steps themselves are up to ~0.1 rad


def _drawn(robot: RobotModel, seed: int) -> tuple[np.ndarray, dict[str, HandTarget]]:
    """A configuration inside the limits and targets for some arms, some far (large steps,
    which saturate joints near their limits), some free in orientation."""
    rng = np.random.default_rng(seed)
    q = rng.uniform(robot.lower_rad, robot.upper_rad)
    targets = {}
    for arm, side in (("left", 1.0), ("right", -1.0)):
        if rng.random() < 0.3 and targets:
            continue
        position = np.array([0.5, 0.25 * side, 1.0]) + rng.uniform(-0.6, 0.6, 3)
        rotation = None if rng.random() < 0.25 else pin.exp3(rng.uniform(-3, 3, 3))
        targets[arm] = HandTarget(position, rotation)
    return q, targets


def _branches(ik: WholeBodyIK, q: np.ndarray, targets: dict[str, HandTarget]) -> set[str]:
    """Which of the step's branches this case reaches (from the plain computation)."""
    arms = tuple(a for a in ("left", "right") if a in targets)
    state = KinematicState(ik.robot, q, ik.active_indices(arms))
    reached = set()
    if ik.elbow_sphere.velocity(state, arms).any():
        reached.add("elbow")
    if ik.torso_bounds.velocity(state, arms).any():
        reached.add("locked")
    free_step = reference_step(ik, q, targets)[ik.active_indices(arms)]
    active = ik.active_indices(arms)
    at_limit = (free_step == ik.robot.lower_rad[active]) | (free_step == ik.robot.upper_rad[active])
    if at_limit.any():
        reached.add("saturated")
    return reached


def test_the_kernel_is_the_plain_step_on_every_branch(ik: WholeBodyIK, robot: RobotModel) -> None:
    reached: set[str] = set()
    worst = 0.0
    for seed in range(150):
        q, targets = _drawn(robot, seed)
        reached |= _branches(ik, q, targets)
        worst = max(
            worst, float(np.abs(ik.step(q, targets) - reference_step(ik, q, targets)).max())
        )
    assert reached == {"elbow", "locked", "saturated"}
    assert worst <= TOLERANCE


@settings(max_examples=60)
@given(
    seed=st.integers(0, 2**32 - 1),
    angle=st.sampled_from(
        [0.0, 1e-12, 1e-7, 1e-4, 0.3, 2.0, np.pi - 1e-3, np.pi - 1e-4, np.pi - 1e-7]
    ),
)
def test_rotation_errors_near_zero_and_near_pi(
    ik: WholeBodyIK, robot: RobotModel, seed: int, angle: float
) -> None:
    """A target turned by ``angle`` from the hand's rotation: the kernel's rotation vector is
    Pinocchio's log3 there too (its direction decides the clipped error's)."""
    rng = np.random.default_rng(seed)
    q = robot.home_q()
    pin.framesForwardKinematics(robot.model, robot.data, q)
    hand = robot.data.oMf[robot.frame_id(robot.description.arm("left").hand_body)]
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    rotation = pin.exp3(angle * axis) @ hand.rotation
    targets = {"left": HandTarget(hand.translation + rng.uniform(-0.01, 0.01, 3), rotation)}
    assert np.abs(ik.step(q, targets) - reference_step(ik, q, targets)).max() <= TOLERANCE


def test_a_step_without_targets_keeps_q(ik: WholeBodyIK, robot: RobotModel) -> None:
    q = robot.home_q()
    stepped = ik.step(q, {})
    assert np.array_equal(stepped, q) and stepped is not q


def test_the_step_leaves_q_and_the_inactive_joints_alone(
    ik: WholeBodyIK, robot: RobotModel
) -> None:
    q, targets = _drawn(robot, 7)
    targets = {"left": targets.get("left", HandTarget(np.array([0.6, 0.3, 1.0])))}
    before = q.copy()
    stepped = ik.step(q, targets)
    assert np.array_equal(q, before)
    fixed = np.setdiff1d(np.arange(robot.model.nq), ik.active_indices(("left",)))
    assert np.array_equal(stepped[fixed], q[fixed])
    assert not np.array_equal(stepped, q)


def test_a_malformed_target_is_refused_by_name(ik: WholeBodyIK, robot: RobotModel) -> None:
    with pytest.raises(ValueError, match=r"target position has shape \(2,\), not \(3,\)"):
        ik.step(robot.home_q(), {"left": HandTarget(np.array([0.5, 0.2]))})
    with pytest.raises(ValueError, match=r"target rotation has shape \(2, 2\)"):
        ik.step(robot.home_q(), {"left": HandTarget(np.array([0.5, 0.2, 1.0]), np.eye(2))})


def test_the_kernel_refuses_what_it_cannot_read(ik: WholeBodyIK, robot: RobotModel) -> None:
    with pytest.raises(ValueError, match="PyCapsule"):
        _ik_kernel.step(object(), robot.home_q(), ())
    with pytest.raises(TypeError, match="the plan's arrays are"):
        _ik_kernel.plan((), robot.data.J, (), 1)
    with pytest.raises(TypeError, match="active must be a 1-D int64 array"):
        _ik_kernel.plan((np.zeros(1),) * 16, robot.data.J, (), 1)
    plan = ik._kernel_plan(("left",))
    with pytest.raises(ValueError, match=r"q has shape \(3,\), not \(22,\)"):
        _ik_kernel.step(plan, np.zeros(3), ((np.zeros(3), None),))
    with pytest.raises(TypeError, match="targets must be a tuple of 1"):
        _ik_kernel.step(plan, robot.home_q(), ())

"""The IK's shortcuts give the numbers of the plain computations they replace, bit for bit.

The IK step runs every control period, so it takes a few shortcuts (a stacked Jacobian indexed
once, LAPACK's solve without numpy's wrapper); a simulation run's trace depends on every last
bit of the step, so each shortcut is checked here against the plain way of computing the same.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.errors import InputError
from sas.robot.ik import HandTarget, IKSettings, WholeBodyIK
from sas.robot.ik_linalg import clip_norm, solve
from sas.robot.kinematics import KinematicState
from sas.robot.model import RobotModel


def _drawn_q(robot: RobotModel, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.uniform(robot.lower_rad, robot.upper_rad)


@settings(max_examples=40)
@given(seed=st.integers(0, 2**32 - 1), rows=st.sampled_from([6, 9, 12]), locked=st.integers(0, 3))
def test_solve_is_numpys_solve_bit_for_bit(seed: int, rows: int, locked: int) -> None:
    rng = np.random.default_rng(seed)
    jacobian = rng.normal(size=(rows, 16))
    dampings = np.stack([4e-4 * np.eye(rows), 1e-8 * np.eye(rows)])
    systems = jacobian @ jacobian.T + dampings
    batched = solve(systems, jacobian[np.newaxis])
    assert np.array_equal(batched, np.linalg.solve(systems, jacobian[np.newaxis]))
    both = np.vstack([jacobian, np.eye(16)[:locked]])
    single = both @ both.T + 1e-8 * np.eye(len(both))
    assert np.array_equal(solve(single, both), np.linalg.solve(single, both))


@settings(max_examples=30)
@given(seed=st.integers(0, 2**32 - 1), free_left=st.booleans(), right=st.booleans())
def test_stacked_task_is_each_hands_rows_and_clipped_errors(
    ik: WholeBodyIK, robot: RobotModel, seed: int, free_left: bool, right: bool
) -> None:
    q = _drawn_q(robot, seed)
    rng = np.random.default_rng(seed + 1)
    targets = {
        "left": HandTarget(
            rng.uniform(-0.5, 0.5, 3) + np.array([0.5, 0.2, 1.0]),
            None if free_left else pin.exp3(rng.uniform(-2, 2, 3)),
        )
    }
    if right:
        targets["right"] = HandTarget(
            rng.uniform(-0.5, 0.5, 3) + np.array([0.5, -0.2, 1.0]), np.eye(3)
        )
    arms = tuple(targets)
    state = KinematicState(robot, q, ik.active_indices(arms))
    jacobian, error = ik._stacked_task(state, targets, arms)
    rows, errors = [], []
    for arm in arms:
        hand = robot.frame_id(robot.description.arm(arm).hand_body)
        full = state.jacobian(hand)  # restricted to the active columns arm by arm
        linear, angular = ik._hand_error(state, arm, targets[arm])
        rows.append(full[:3])
        errors.append(clip_norm(linear, ik.settings.max_step_m))
        if targets[arm].rotation is not None:
            rows.append(full[3:])
            errors.append(clip_norm(angular, ik.settings.max_step_rad))
    assert np.array_equal(jacobian, np.concatenate(rows))
    assert np.array_equal(error, np.concatenate(errors))


@settings(max_examples=40)
@given(seed=st.integers(0, 2**32 - 1), rows=st.sampled_from([3, 6, 9, 12, 13, 14]))
def test_dot_is_matmul_bit_for_bit_on_the_shapes_of_the_ik(seed: int, rows: int) -> None:
    """``a.dot(b)`` stands for ``a @ b`` in the IK and the controller: the same numbers for
    stacked Jacobians and their transposes, inverses (transposed views), vectors and 3x3
    rotations (Pinocchio hands those out in Fortran order)."""
    rng = np.random.default_rng(seed)
    jacobian = rng.normal(size=(rows, 16))
    inverse = rng.normal(size=(rows, 16)).T  # a transposed view, as solve's result is used
    square = rng.normal(size=(16, 16))
    error, velocity = rng.normal(size=rows), rng.normal(size=16)
    rotation = np.asfortranarray(pin.exp3(rng.normal(size=3)))
    other, offset = pin.exp3(rng.normal(size=3)), rng.normal(size=3)
    pairs = [
        (jacobian, jacobian.T),
        (inverse, jacobian),
        (inverse, error),
        (square, velocity),
        (error, jacobian),
        (velocity, velocity),
        (rotation, offset),
        (rotation.T, other),
        (other, rotation.T),
        (rotation, other),
    ]
    for a, b in pairs:
        assert np.array_equal(a.dot(b), a @ b), (a.shape, b.shape)


@settings(max_examples=30)
@given(seed=st.integers(0, 2**32 - 1))
def test_a_state_with_jacobians_at_once_is_the_state_computed_on_first_use(
    ik: WholeBodyIK, robot: RobotModel, seed: int
) -> None:
    """The IK step asks for the Jacobians with the placements (one kinematics pass fewer):
    the same placements and Jacobians, bit for bit, as a state that computes them later."""
    q = _drawn_q(robot, seed)
    active = ik.active_indices(("left", "right"))
    frames = [robot.frame_id(arm.hand_body) for arm in robot.description.arms]
    frames += [robot.frame_id(arm.elbow_body) for arm in robot.description.arms]
    lazy = KinematicState(robot, q, active)
    placements = [(lazy.position(f), lazy.rotation(f)) for f in frames]
    jacobians = [lazy.jacobian(f) for f in frames]
    robot.data.oMf[frames[0]].translation = np.zeros(3)  # nothing left over from before
    at_once = KinematicState(robot, q, active, jacobians=True)
    for f, (position, rotation), jacobian in zip(frames, placements, jacobians, strict=True):
        assert np.array_equal(at_once.position(f), position)
        assert np.array_equal(at_once.rotation(f), rotation)
        assert np.array_equal(at_once.jacobian(f), jacobian)


@pytest.mark.parametrize("damping", [0.0, -0.02, float("nan")])
def test_the_damping_that_keeps_the_systems_regular_must_be_positive(damping: float) -> None:
    """The solve has no check of its own for a singular system (sas.robot.ik_linalg.solve): a
    damping that would let one through is refused up front."""
    with pytest.raises(InputError, match="damping must be positive"):
        IKSettings(damping=damping)

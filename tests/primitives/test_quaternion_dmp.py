"""QuaternionDMP: convergence from any orientation, reproduction, goal change, rollout vs step."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from primitive_demos import curved_demo, seeds

from sas.errors import InputError
from sas.primitives import QuaternionDMP
from sas.primitives.rotations import (
    matrix_from_quaternion,
    matrix_from_rotation_vector,
    quaternion_from_matrix,
    rotation_angle_between,
)

HALF_DEGREE = np.radians(0.5)
vectors3 = st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3)


def _demo(seed: int, samples: int = 100) -> tuple[np.ndarray, np.ndarray]:
    times, vectors = curved_demo(seed, samples=samples, duration_s=1.0)
    rotations = np.stack([matrix_from_rotation_vector(2.0 * v) for v in vectors])
    return times, quaternion_from_matrix(rotations)


def _quaternion(vector: list[float]) -> np.ndarray:
    return quaternion_from_matrix(matrix_from_rotation_vector(np.array(vector)))


@settings(max_examples=15)
@given(seed=seeds, start=vectors3, goal=vectors3, stiffness=st.floats(50.0, 400.0))
def test_every_rollout_reaches_the_goal_orientation(
    seed: int, start: list[float], goal: list[float], stiffness: float
) -> None:
    times, quaternions = _demo(seed)
    model = QuaternionDMP.fit(times, quaternions, stiffness=stiffness)
    target = _quaternion(goal)
    trajectory = model.rollout(_quaternion(start), target, 0.05, horizon_s=5.0)
    assert np.all(np.isfinite(trajectory.positions))
    final = matrix_from_quaternion(trajectory.positions[-1])
    assert rotation_angle_between(final, matrix_from_quaternion(target)) < HALF_DEGREE
    np.testing.assert_allclose(np.linalg.norm(trajectory.positions, axis=1), 1.0, atol=1e-12)


def test_fit_then_rollout_reproduces_the_demonstration() -> None:
    times, quaternions = _demo(4, samples=200)
    model = QuaternionDMP.fit(times, quaternions)
    trajectory = model.rollout(model.start, model.goal, times[1])
    errors = rotation_angle_between(
        matrix_from_quaternion(trajectory.positions), matrix_from_quaternion(quaternions)
    )
    assert np.degrees(np.sqrt(np.mean(errors**2))) < 0.5


def test_changing_the_goal_mid_run_converges() -> None:
    times, quaternions = _demo(8)
    model = QuaternionDMP.fit(times, quaternions)
    state = model.initial_state(model.start, model.goal)
    target = _quaternion([0.5, -1.0, 2.0])
    for index in range(100):
        if index == 30:
            state = state.with_goal(target)
        state = model.step(state, 0.05)
    final = matrix_from_quaternion(state.position)
    assert rotation_angle_between(final, matrix_from_quaternion(target)) < HALF_DEGREE


def test_rollout_agrees_with_repeated_steps() -> None:
    times, quaternions = _demo(9)
    model = QuaternionDMP.fit(times, quaternions)
    trajectory = model.rollout(model.start, model.goal, 0.02)
    state = model.initial_state(model.start, model.goal)
    for index in range(1, trajectory.times_s.shape[0]):
        state = model.step(state, 0.02)
        np.testing.assert_array_equal(state.position, trajectory.positions[index])


def test_non_unit_quaternions_are_rejected() -> None:
    times, quaternions = _demo(1)
    with pytest.raises(InputError, match="unit quaternions"):
        QuaternionDMP.fit(times, 2.0 * quaternions)
    model = QuaternionDMP.fit(times, quaternions)
    with pytest.raises(InputError, match="goal must be a unit quaternion"):
        model.rollout(model.start, np.array([1.0, 1.0, 0.0, 0.0]), 0.01)

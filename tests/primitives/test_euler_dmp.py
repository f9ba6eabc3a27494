"""EulerDMP: unwrapping, the goal branch nearest the start, convergence, and where Euler angles
break down (pitch ±90°) unless expressed in the reference frame of ``fit_rotations``."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from primitive_demos import curved_demo, min_jerk, seeds

from sas.primitives import EulerDMP, QuaternionDMP
from sas.primitives.rotations import (
    euler_zyx_from_matrix,
    matrix_from_euler_zyx,
    matrix_from_quaternion,
    matrix_from_rotation_vector,
    quaternion_from_matrix,
    rotation_angle_between,
)

angles3 = st.lists(st.floats(-np.pi, np.pi), min_size=3, max_size=3)
HALF_DEGREE = np.radians(0.5)


def _tilt(axis: np.ndarray, angle_rad: float, start: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A pour-like demonstration: from ``start`` turn about the hand's ``axis`` by the angle."""
    times = np.linspace(0.0, 2.0, 201)
    turns = min_jerk(times / 2.0) * angle_rad
    rotations = np.stack([start @ matrix_from_rotation_vector(axis * turn) for turn in turns])
    return times, rotations


def _rotation_rmse_deg(model: EulerDMP, rotations: np.ndarray) -> float:
    trajectory = model.rollout(model.start, model.goal, 0.01)
    errors = rotation_angle_between(model.to_rotations(trajectory.positions), rotations)
    return float(np.degrees(np.sqrt(np.mean(errors**2))))


def test_wrapped_demonstration_angles_are_unwrapped() -> None:
    times = np.linspace(0.0, 1.0, 101)
    yaw = np.radians(170.0) + np.radians(40.0) * min_jerk(times)
    wrapped = np.angle(np.exp(1j * yaw))
    assert np.abs(np.diff(wrapped)).max() > np.pi
    model = EulerDMP.fit(times, np.stack([wrapped, 0 * yaw, 0 * yaw], axis=1))
    trajectory = model.rollout(model.start, model.goal, 0.01)
    assert np.abs(np.diff(trajectory.positions[:, 0])).max() < 0.02
    assert abs(trajectory.positions[-1, 0] - yaw[-1]) < HALF_DEGREE


def test_the_goal_is_taken_on_the_branch_nearest_the_start() -> None:
    times, angles = curved_demo(2, samples=100)
    model = EulerDMP.fit(times, angles)
    start, goal = np.array([3.0, 0.0, -3.0]), np.array([-3.0, 0.1, 3.0])
    trajectory = model.rollout(start, goal, 0.01, horizon_s=6.0)
    np.testing.assert_allclose(
        trajectory.positions[-1], [2 * np.pi - 3.0, 0.1, 3.0 - 2 * np.pi], atol=1e-3
    )
    state = model.initial_state(start, goal)
    for _ in range(600):
        state = model.step(state, 0.01)
    np.testing.assert_allclose(state.position, trajectory.positions[-1], atol=1e-9)


@settings(max_examples=100)
@given(seed=seeds, start=angles3, goal=angles3, stiffness=st.floats(50.0, 500.0))
def test_every_rollout_reaches_the_goal_orientation(
    seed: int, start: list[float], goal: list[float], stiffness: float
) -> None:
    times, angles = curved_demo(seed, samples=100)
    model = EulerDMP.fit(times, 2.0 * angles, stiffness=stiffness)
    trajectory = model.rollout(np.array(start), np.array(goal), 0.01, horizon_s=8.0)
    final = matrix_from_euler_zyx(trajectory.positions[-1])
    assert rotation_angle_between(final, matrix_from_euler_zyx(np.array(goal))) < HALF_DEGREE


def test_euler_angles_break_down_through_pitch_90_degrees_in_the_world_frame() -> None:
    """A 110° tilt about the hand's y axis passes pitch 90°, where world ZYX yaw and roll jump
    by π: the Euler rates the DMP must follow are ~100× the true angular speed and it misses
    the orientation by degrees; in the reference frame of ``fit_rotations`` neither happens."""
    times, rotations = _tilt(np.array([0.0, 1.0, 0.0]), np.radians(110.0), np.eye(3))
    true_peak_speed = 1.875 * np.radians(110.0) / 2.0
    world = EulerDMP.fit(times, euler_zyx_from_matrix(rotations))
    trajectory = world.rollout(world.start, world.goal, 0.01)
    errors = rotation_angle_between(world.to_rotations(trajectory.positions), rotations)
    assert np.abs(trajectory.velocities).max() > 10.0 * true_peak_speed
    assert np.degrees(errors.max()) > 1.0
    referenced = EulerDMP.fit_rotations(times, rotations)
    trajectory = referenced.rollout(referenced.start, referenced.goal, 0.01)
    errors = rotation_angle_between(referenced.to_rotations(trajectory.positions), rotations)
    assert np.abs(trajectory.velocities).max() < 1.1 * true_peak_speed
    assert np.degrees(errors.max()) < 0.05


def test_the_reference_frame_keeps_a_pour_away_from_the_singularity() -> None:
    start = matrix_from_rotation_vector(np.array([0.3, -0.5, 0.8]))
    for axis in np.eye(3):
        times, rotations = _tilt(axis, np.radians(130.0), start)
        model = EulerDMP.fit_rotations(times, rotations)
        pitch = model.to_angles(rotations)[:, 1]
        assert np.abs(pitch).max() < np.radians(1.0)
        assert _rotation_rmse_deg(model, rotations) < 0.05


def test_the_quaternion_dmp_has_no_singularity() -> None:
    times, rotations = _tilt(np.array([0.0, 1.0, 0.0]), np.radians(110.0), np.eye(3))
    model = QuaternionDMP.fit(times, quaternion_from_matrix(rotations))
    trajectory = model.rollout(model.start, model.goal, 0.01)
    errors = rotation_angle_between(matrix_from_quaternion(trajectory.positions), rotations)
    assert np.degrees(errors.max()) < 0.5

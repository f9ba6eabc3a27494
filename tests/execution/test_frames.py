"""Segment frames: the origin follows the object, the yaw turns with the approach."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.execution.frames import (
    SegmentFrame,
    heading_rad,
    segment_frame,
    taught_heading_rad,
    wrap_rad,
)
from sas.primitives import EulerDMP
from sas.primitives.rotations import rotation_about_z

coordinates = st.floats(-1.0, 1.0, allow_nan=False)
points = st.tuples(coordinates, coordinates, coordinates).map(np.array)
angles = st.floats(-math.pi, math.pi)


def _orientation(yaw_rad: float) -> EulerDMP:
    """An orientation primitive holding the hand's approach axis at ``yaw_rad``."""
    rotations = np.repeat(rotation_about_z(yaw_rad)[None], 20, axis=0)
    return EulerDMP.fit_rotations(np.linspace(0.0, 1.0, 20), rotations)


@settings(max_examples=300)
@given(points, points, angles)
def test_local_and_world_are_inverse(origin: np.ndarray, point: np.ndarray, yaw: float) -> None:
    frame = SegmentFrame(origin, yaw)
    np.testing.assert_allclose(frame.to_world(frame.to_local(point)), point, atol=1e-12)
    rotation = rotation_about_z(0.3)
    np.testing.assert_allclose(
        frame.rotation_to_world(frame.rotation_to_taught(rotation)), rotation, atol=1e-12
    )


@settings(max_examples=300)
@given(points, points, points, angles)
def test_moving_the_origin_moves_every_target_by_as_much(
    origin: np.ndarray, shift: np.ndarray, local: np.ndarray, yaw: float
) -> None:
    frame = SegmentFrame(origin, yaw)
    moved = frame.moved_to(origin + shift)
    np.testing.assert_allclose(moved.to_world(local) - frame.to_world(local), shift, atol=1e-12)


@given(st.floats(-50.0, 50.0))
def test_wrap_stays_in_minus_pi_to_pi(angle: float) -> None:
    wrapped = wrap_rad(angle)
    assert -math.pi <= wrapped < math.pi
    assert math.isclose(math.cos(wrapped), math.cos(angle), abs_tol=1e-9)


def test_the_yaw_is_the_change_of_approach_heading() -> None:
    """Taught facing +45 deg (a bottle on the left of the left shoulder); approached straight
    ahead now: the frame turns by -45 deg, so the offsets and the hand turn with it."""
    orientation = _orientation(math.radians(45.0))
    start, goal = np.array([-0.1, -0.1, 0.1]), np.array([-0.02, 0.0, 0.1])
    assert math.isclose(
        taught_heading_rad(start, goal, orientation) or 0.0, math.radians(45.0), abs_tol=1e-6
    )
    frame = segment_frame(np.array([0.5, 0.1, 0.84]), 0.0, start, goal, orientation)
    assert math.isclose(frame.yaw_rad, math.radians(-45.0), abs_tol=1e-6)
    taught_hand = rotation_about_z(math.radians(45.0))
    assert math.isclose(
        heading_rad(frame.rotation_to_world(taught_hand)[:, 0]) or 0.0, 0.0, abs_tol=1e-9
    )


def test_no_heading_for_a_vertical_direction() -> None:
    assert heading_rad(np.array([0.0, 0.0, 1.0])) is None
    up = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])  # approach axis up
    orientation = EulerDMP.fit_rotations(np.linspace(0, 1, 20), np.repeat(up[None], 20, axis=0))
    frame = segment_frame(np.ones(3), 0.7, np.ones(3), np.zeros(3), orientation)
    assert frame.yaw_rad == 0.0
    assert (
        segment_frame(np.ones(3), None, np.ones(3), np.zeros(3), _orientation(0.3)).yaw_rad == 0.0
    )

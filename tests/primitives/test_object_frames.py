"""Object frames: a near-object segment stored relative to its object follows the object."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from primitive_demos import curved_demo

from sas.errors import InputError
from sas.primitives import DMP
from sas.primitives.frames import (
    from_object_frame,
    rotations_from_object_frame,
    rotations_to_object_frame,
    to_object_frame,
)
from sas.primitives.rotations import matrix_from_rotation_vector

vectors3 = st.lists(st.floats(-2.0, 2.0), min_size=3, max_size=3)


@settings(max_examples=200)
@given(points=st.lists(vectors3, min_size=1, max_size=5), origin=vectors3, turn=vectors3)
def test_to_and_from_the_object_frame_are_inverse(
    points: list[list[float]], origin: list[float], turn: list[float]
) -> None:
    rotation = matrix_from_rotation_vector(np.array(turn))
    world = np.array(points)
    local = to_object_frame(world, origin, rotation)
    np.testing.assert_allclose(from_object_frame(local, origin, rotation), world, atol=1e-12)
    np.testing.assert_allclose(
        np.linalg.norm(local - to_object_frame(np.array(origin), origin, rotation), axis=1),
        np.linalg.norm(world - np.array(origin), axis=1),
        atol=1e-12,
    )
    hand = matrix_from_rotation_vector(np.array(turn[::-1]))
    relative = rotations_to_object_frame(hand, rotation)
    np.testing.assert_allclose(rotations_from_object_frame(relative, rotation), hand, atol=1e-12)


def test_a_segment_stored_in_the_object_frame_follows_the_moved_object() -> None:
    times, world = curved_demo(6, samples=150)
    origin, rotation = np.array([0.4, 0.1, 0.8]), matrix_from_rotation_vector(np.r_[0.0, 0.0, 0.7])
    dmp = DMP.fit(times, to_object_frame(world, origin, rotation))
    moved_origin = origin + np.array([0.1, -0.2, 0.0])
    moved_rotation = matrix_from_rotation_vector(np.r_[0.0, 0.0, 1.2])
    local = dmp.rollout(dmp.start, dmp.goal, times[1]).positions
    replayed = from_object_frame(local, moved_origin, moved_rotation)
    expected = from_object_frame(
        to_object_frame(world, origin, rotation), moved_origin, moved_rotation
    )
    assert np.sqrt(np.mean(np.sum((replayed - expected) ** 2, axis=1))) < 1e-4


def test_a_non_rotation_is_rejected() -> None:
    with pytest.raises(InputError, match="rotation matrix"):
        to_object_frame(np.zeros(3), np.zeros(3), 2.0 * np.eye(3))
    with pytest.raises(InputError, match="proper rotation"):
        to_object_frame(np.zeros(3), np.zeros(3), -np.eye(3))
    with pytest.raises(InputError, match="shape"):
        to_object_frame(np.zeros(2), np.zeros(3), np.eye(3))

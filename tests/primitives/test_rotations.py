"""The one rotation module agrees with Pinocchio's exp3, log3 and Quaternion, row by row."""

from __future__ import annotations

import itertools

import numpy as np
import pinocchio as pin
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.primitives.rotations import (
    matrix_from_quaternion,
    matrix_from_rotation_vector,
    quaternion_from_matrix,
    rotation_about_axis,
    rotation_about_x,
    rotation_about_z,
    rotation_aligning,
    rotation_vector_from_matrix,
    rotations_aligning,
    slerp_matrices,
)

coordinate = st.floats(-1.0, 1.0, allow_nan=False)
vectors = st.tuples(coordinate, coordinate, coordinate).map(np.array)
#: Rotation vectors of angle below pi - 1e-3, where log3 is well conditioned.
rotation_vectors = vectors.filter(lambda v: 1e-6 < np.linalg.norm(v) < 1.0).map(
    lambda v: v * (np.pi - 1e-3)
)


@settings(deadline=None, max_examples=60)
@given(rotation_vectors)
def test_exp_and_log_agree_with_pinocchio(vector: np.ndarray) -> None:
    rotation = matrix_from_rotation_vector(vector)
    assert np.allclose(rotation, pin.exp3(vector), atol=1e-12)
    assert np.allclose(rotation_vector_from_matrix(rotation), pin.log3(rotation), atol=1e-9)


@settings(deadline=None, max_examples=60)
@given(st.lists(rotation_vectors, min_size=1, max_size=8))
def test_quaternions_agree_with_pinocchio_on_every_row(rows: list[np.ndarray]) -> None:
    rotations = matrix_from_rotation_vector(np.array(rows))
    quaternions = quaternion_from_matrix(rotations)
    for rotation, quaternion in zip(rotations, quaternions, strict=True):
        x, y, z, w = pin.Quaternion(rotation).coeffs()
        expected = np.array([w, x, y, z]) * (1.0 if w >= 0.0 else -1.0)
        assert np.allclose(quaternion, expected, atol=1e-12)
    assert np.allclose(matrix_from_quaternion(quaternions), rotations, atol=1e-12)


@settings(deadline=None, max_examples=60)
@given(vectors.filter(lambda v: np.linalg.norm(v) > 1e-3), st.floats(-6.0, 6.0))
def test_rotations_about_an_axis(axis: np.ndarray, angle: float) -> None:
    unit = axis / np.linalg.norm(axis)
    assert np.allclose(rotation_about_axis(axis, angle), pin.exp3(unit * angle), atol=1e-12)
    assert np.allclose(rotation_about_z(angle), pin.exp3(np.array([0, 0, angle])), atol=1e-12)
    assert np.allclose(rotation_about_x(angle), pin.exp3(np.array([angle, 0, 0])), atol=1e-12)


@settings(deadline=None, max_examples=60)
@given(vectors.filter(lambda v: np.linalg.norm(v) > 1e-3), st.lists(vectors, min_size=1))
def test_aligning_takes_the_source_onto_every_target(source: np.ndarray, targets: list) -> None:
    unit = source / np.linalg.norm(source)
    rows = np.array([t for t in targets if np.linalg.norm(t) > 1e-3] or [-unit])
    many = rotations_aligning(unit, rows)
    directions = rows / np.linalg.norm(rows, axis=1, keepdims=True)
    assert np.allclose(many @ unit, directions, atol=1e-9)
    for rotation, direction in zip(many, directions, strict=True):
        assert np.allclose(rotation.T @ rotation, np.eye(3), atol=1e-12)
        assert np.allclose(rotation_aligning(unit, direction) @ unit, direction, atol=1e-9)


def test_slerp_goes_the_short_way_at_constant_rate() -> None:
    start = matrix_from_rotation_vector(np.array([0.2, -0.1, 0.3]))
    end = start @ pin.exp3(np.array([0.0, 0.0, 1.2]))
    path = slerp_matrices(start, end, np.linspace(0.0, 1.0, 5))
    assert np.allclose(path[0], start) and np.allclose(path[-1], end)
    steps = [np.linalg.norm(pin.log3(a.T @ b)) for a, b in itertools.pairwise(path)]
    assert np.allclose(steps, 0.3, atol=1e-12)

"""A segment's orientation from a hand turned away from the taught start: the taught motion,
the offset taken off along its shortest rotation, never farther from the taught motion than it
started (rolling the Euler angles out from the hand's start went up to 180 degrees off)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.execution.behaviours import orientation_path
from sas.primitives import EulerDMP
from sas.primitives.rotations import (
    matrix_from_rotation_vector,
    rotation_about_z,
    rotation_angle_between,
)

PERIOD_S = 0.01
HORIZON_S = 3.7

rotation_vectors = st.tuples(*[st.floats(-2.0, 2.0)] * 3).map(np.array)


def _pour_like(world: np.ndarray, body: np.ndarray) -> EulerDMP:
    """A learned carry to the pizza: 2.7 s, one Euler angle turning by 103 degrees in the
    reference frame ``world``, ``body`` (the shape of the learned ones)."""
    times = np.linspace(0.0, 2.7, 80)
    angles = np.zeros((80, 3))
    angles[:, 2] = np.deg2rad(103.0) * (1.0 - np.cos(np.pi * times / 2.7)) / 2.0
    return EulerDMP(EulerDMP.fit(times, angles).dmp, world, body)


@settings(max_examples=150)
@given(rotation_vectors, rotation_vectors, rotation_vectors)
def test_the_offset_from_the_taught_motion_only_shrinks(
    world: np.ndarray, body: np.ndarray, offset: np.ndarray
) -> None:
    orientation = _pour_like(matrix_from_rotation_vector(world), matrix_from_rotation_vector(body))
    taught = orientation.to_rotations(
        orientation.rollout(
            orientation.start, orientation.goal, PERIOD_S, horizon_s=HORIZON_S
        ).positions
    )
    start = matrix_from_rotation_vector(offset) @ taught[0]
    path = orientation_path(orientation, start, orientation.duration_s, PERIOD_S, HORIZON_S)
    np.testing.assert_allclose(path[0], start, atol=1e-9)
    apart = rotation_angle_between(path, taught)
    assert np.all(np.diff(apart) <= 1e-6)  # arccos rounding near 0
    assert float(apart[-1]) < 1e-6  # the taught goal, after the demonstrated duration


def test_a_hand_grasped_from_a_turned_heading_is_not_tipped_over() -> None:
    """The case of the dual-arm contacts: the learned reference frame and the hand's start as
    measured (a bottle grasped 60 degrees off the shoulder's heading, Euler angles 159, -64,
    -177 degrees in that frame); the hand turns towards the taught motion and no farther."""
    world = np.linalg.svd(np.array([[-0.97, 0.15, 0.19], [0.18, -0.11, 0.98], [0.16, 0.98, 0.08]]))
    body = np.linalg.svd(np.array([[-0.97, 0.18, -0.16], [-0.18, -0.05, 0.98], [0.16, 0.98, 0.08]]))
    orientation = _pour_like(world[0] @ world[2], body[0] @ body[2])
    start = orientation.to_rotations(np.deg2rad([159.06, -63.75, -176.68]))
    path = orientation_path(orientation, start, orientation.duration_s, PERIOD_S, HORIZON_S)
    taught = orientation.to_rotations(
        orientation.rollout(
            orientation.start, orientation.goal, PERIOD_S, horizon_s=HORIZON_S
        ).positions
    )
    started = float(rotation_angle_between(start, taught[0]))
    assert float(np.max(rotation_angle_between(path, taught))) <= started + 1e-6
    upright = rotation_about_z(0.4)  # an upright hand turned about the vertical stays upright
    still = _pour_like(np.eye(3), np.eye(3))
    flat = orientation_path(
        still, upright @ still.to_rotations(still.start), still.duration_s, PERIOD_S, HORIZON_S
    )
    taught_flat = still.to_rotations(
        still.rollout(still.start, still.goal, PERIOD_S, horizon_s=HORIZON_S).positions
    )
    tilt = np.abs(flat[:, 2, 2] - taught_flat[:, 2, 2])
    assert float(tilt.max()) < 1e-9

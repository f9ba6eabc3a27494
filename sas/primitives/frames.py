"""Object frames for Near-Object-Action segments: a NOA is stored relative to its target object,
so that it follows the object when the object has moved (the paper's Section III-B).

An object's pose is its position ``object_position_m`` shape (3,) and orientation
``object_rotation`` shape (3, 3) (columns: the object's axes in the world frame). A world point p
is q = Rᵀ (p − o) in the object frame, and p = R q + o back. Orientations map the same way:
R_obj = Rᵀ R_world and R_world = R R_obj.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from sas.arrays import FloatArray
from sas.errors import InputError


def to_object_frame(
    positions_m: npt.ArrayLike, object_position_m: npt.ArrayLike, object_rotation: npt.ArrayLike
) -> FloatArray:
    """World positions shape (..., 3) in the object's frame, shape (..., 3)."""
    points, origin, rotation = _checked(positions_m, object_position_m, object_rotation)
    local: FloatArray = (points - origin) @ rotation
    return local


def from_object_frame(
    positions_m: npt.ArrayLike, object_position_m: npt.ArrayLike, object_rotation: npt.ArrayLike
) -> FloatArray:
    """Object-frame positions shape (..., 3) back in the world frame, shape (..., 3)."""
    points, origin, rotation = _checked(positions_m, object_position_m, object_rotation)
    world: FloatArray = points @ rotation.T + origin
    return world


def rotations_to_object_frame(
    rotations: npt.ArrayLike, object_rotation: npt.ArrayLike
) -> FloatArray:
    """World orientations shape (..., 3, 3) relative to the object, shape (..., 3, 3)."""
    frame = _rotation(object_rotation)
    local: FloatArray = frame.T @ np.asarray(rotations, dtype=np.float64)
    return local


def rotations_from_object_frame(
    rotations: npt.ArrayLike, object_rotation: npt.ArrayLike
) -> FloatArray:
    """Object-relative orientations shape (..., 3, 3) back in the world, shape (..., 3, 3)."""
    frame = _rotation(object_rotation)
    world: FloatArray = frame @ np.asarray(rotations, dtype=np.float64)
    return world


def _checked(
    positions_m: npt.ArrayLike, object_position_m: npt.ArrayLike, object_rotation: npt.ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray]:
    points = np.asarray(positions_m, dtype=np.float64)
    origin = np.asarray(object_position_m, dtype=np.float64)
    if points.shape[-1:] != (3,) or origin.shape != (3,):
        raise InputError(
            f"positions must have shape (..., 3) and the object position (3,), got "
            f"{points.shape} and {origin.shape}"
        )
    return points, origin, _rotation(object_rotation)


def _rotation(object_rotation: npt.ArrayLike) -> FloatArray:
    rotation = np.asarray(object_rotation, dtype=np.float64)
    if rotation.shape != (3, 3) or not np.allclose(rotation.T @ rotation, np.eye(3), atol=1e-6):
        raise InputError(f"object rotation must be a 3×3 rotation matrix, got {rotation.tolist()}")
    if np.linalg.det(rotation) < 0.0:
        raise InputError("object rotation must be a proper rotation (determinant +1)")
    return rotation

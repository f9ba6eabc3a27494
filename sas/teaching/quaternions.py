"""Unit quaternions in Xsens order (w, x, y, z) and rotation matrices, vectorised with numpy.

A quaternion ``q`` of an MVNX segment rotates vectors from the segment frame into the Xsens
world frame: ``v_world = R(q) @ v_segment``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


def matrix_from_wxyz(quaternions_wxyz: FloatArray) -> FloatArray:
    """Rotation matrices, shape (..., 3, 3), of unit quaternions of shape (..., 4), w first.

    The quaternions are normalised first, so slightly off-unit values from a file are accepted.
    """
    q = np.asarray(quaternions_wxyz, dtype=float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    matrix = np.empty((*q.shape[:-1], 3, 3))
    matrix[..., 0, 0] = 1 - 2 * (y * y + z * z)
    matrix[..., 0, 1] = 2 * (x * y - w * z)
    matrix[..., 0, 2] = 2 * (x * z + w * y)
    matrix[..., 1, 0] = 2 * (x * y + w * z)
    matrix[..., 1, 1] = 1 - 2 * (x * x + z * z)
    matrix[..., 1, 2] = 2 * (y * z - w * x)
    matrix[..., 2, 0] = 2 * (x * z - w * y)
    matrix[..., 2, 1] = 2 * (y * z + w * x)
    matrix[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return matrix


def wxyz_from_matrix(matrices: FloatArray) -> FloatArray:
    """Unit quaternions (w, x, y, z) with w >= 0, shape (..., 4), of rotation matrices (..., 3, 3).

    Shepperd's method: the largest of the four candidate pivots is used, so it is accurate for
    every rotation (no loss of precision near 180 degrees).
    """
    m = np.asarray(matrices, dtype=float)
    flat = m.reshape(-1, 3, 3)
    out = np.empty((flat.shape[0], 4))
    trace = np.trace(flat, axis1=1, axis2=2)
    diagonal = np.stack([flat[:, 0, 0], flat[:, 1, 1], flat[:, 2, 2]], axis=1)
    pivot = np.argmax(np.concatenate([trace[:, None], diagonal], axis=1), axis=1)
    for row, (r, p) in enumerate(zip(flat, pivot, strict=True)):
        if p == 0:
            s = 2.0 * np.sqrt(max(1.0 + r[0, 0] + r[1, 1] + r[2, 2], 1e-300))
            q = [
                0.25 * s,
                (r[2, 1] - r[1, 2]) / s,
                (r[0, 2] - r[2, 0]) / s,
                (r[1, 0] - r[0, 1]) / s,
            ]
        elif p == 1:
            s = 2.0 * np.sqrt(max(1.0 + r[0, 0] - r[1, 1] - r[2, 2], 1e-300))
            q = [
                (r[2, 1] - r[1, 2]) / s,
                0.25 * s,
                (r[0, 1] + r[1, 0]) / s,
                (r[0, 2] + r[2, 0]) / s,
            ]
        elif p == 2:
            s = 2.0 * np.sqrt(max(1.0 - r[0, 0] + r[1, 1] - r[2, 2], 1e-300))
            q = [
                (r[0, 2] - r[2, 0]) / s,
                (r[0, 1] + r[1, 0]) / s,
                0.25 * s,
                (r[1, 2] + r[2, 1]) / s,
            ]
        else:
            s = 2.0 * np.sqrt(max(1.0 - r[0, 0] - r[1, 1] + r[2, 2], 1e-300))
            q = [
                (r[1, 0] - r[0, 1]) / s,
                (r[0, 2] + r[2, 0]) / s,
                (r[1, 2] + r[2, 1]) / s,
                0.25 * s,
            ]
        out[row] = q
    out /= np.linalg.norm(out, axis=1, keepdims=True)
    out[out[:, 0] < 0] *= -1.0
    return out.reshape(*m.shape[:-2], 4)


def axis_angle_matrix(axis: FloatArray, angle_rad: float | FloatArray) -> FloatArray:
    """Rotations by ``angle_rad`` (scalar or shape (...)) about ``axis``: shape (..., 3, 3)."""
    unit = np.asarray(axis, dtype=float)
    unit = unit / np.linalg.norm(unit)
    angle = np.asarray(angle_rad, dtype=float)
    k = np.array(
        [[0.0, -unit[2], unit[1]], [unit[2], 0.0, -unit[0]], [-unit[1], unit[0], 0.0]],
    )
    sin = np.sin(angle)[..., None, None]
    cos = np.cos(angle)[..., None, None]
    return np.eye(3) + sin * k + (1.0 - cos) * (k @ k)


def rotation_vector(matrix: FloatArray) -> FloatArray:
    """The rotation vector (axis times angle, rad), shape (3,), of one rotation matrix (3, 3)."""
    m = np.asarray(matrix, dtype=float)
    q = wxyz_from_matrix(m)
    sin_half = float(np.linalg.norm(q[1:]))
    if sin_half < 1e-12:
        return np.zeros(3)
    angle = 2.0 * np.arctan2(sin_half, float(q[0]))
    return np.asarray(q[1:] / sin_half * angle)


def slerp_matrices(start: FloatArray, end: FloatArray, phase: FloatArray) -> FloatArray:
    """Rotations on the shortest arc from ``start`` to ``end`` (3, 3) at ``phase`` (n,) in [0, 1].

    Returns shape (n, 3, 3): ``start @ exp(phase * log(start^T end))``.
    """
    relative = rotation_vector(np.asarray(start).T @ np.asarray(end))
    angle = float(np.linalg.norm(relative))
    steps = np.asarray(phase, dtype=float)
    if angle < 1e-12:
        return np.broadcast_to(np.asarray(start, dtype=float), (*steps.shape, 3, 3)).copy()
    return np.asarray(start) @ axis_angle_matrix(relative / angle, steps * angle)


def rotation_between(source: FloatArray, target: FloatArray) -> FloatArray:
    """Rotations (n, 3, 3) taking the unit vector ``source`` (3,) onto rows of ``target`` (n, 3).

    The rotation about the axis ``source × target`` (the smallest one); for opposite vectors
    any perpendicular axis.
    """
    a = np.asarray(source, dtype=float) / np.linalg.norm(source)
    b = np.asarray(target, dtype=float)
    b = b / np.linalg.norm(b, axis=1, keepdims=True)
    axes = np.cross(a, b)
    sines = np.linalg.norm(axes, axis=1)
    cosines = b @ a
    fallback = np.cross(a, [1.0, 0.0, 0.0])
    if np.linalg.norm(fallback) < 1e-6:
        fallback = np.cross(a, [0.0, 1.0, 0.0])
    axes[sines < 1e-9] = fallback / np.linalg.norm(fallback)
    axes = axes / np.linalg.norm(axes, axis=1, keepdims=True)
    angles = np.arctan2(sines, cosines)
    out = np.empty((b.shape[0], 3, 3))
    for row, (axis, angle) in enumerate(zip(axes, angles, strict=True)):
        out[row] = axis_angle_matrix(axis, float(angle))
    return out

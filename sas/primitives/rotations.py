"""Rotations, the one module of them: matrices, ZYX Euler angles, rotation vectors, unit
quaternions in Xsens order (w, x, y, z), the shortest arc between two rotations. Plain numpy,
vectorised over leading axes.

ZYX Euler angles are ordered (yaw ψ about z, pitch θ about y, roll φ about x) with
R = Rz(ψ) Ry(θ) Rx(φ); they are singular at pitch θ = ±90°, where yaw and roll are not separable.
A quaternion of an MVNX segment rotates vectors from the segment frame into the Xsens world
frame: ``v_world = R(q) @ v_segment``.

Pinocchio (a dependency already) has ``exp3``, ``log3`` and ``Quaternion``, but for one rotation
per call: the teacher, the MVNX reader and the primitives convert thousands of rows at once,
which through Pinocchio would be a Python loop per row (2000 matrices to quaternions: 12.6 ms
in a loop of ``pin.Quaternion``, 3.9 ms here). The tests check these functions against
Pinocchio's.
"""

from __future__ import annotations

import math

import numpy as np

from sas.arrays import FloatArray

_SMALL_ANGLE = 1e-9


def matrix_from_euler_zyx(angles_rad: FloatArray) -> FloatArray:
    """R = Rz(ψ) Ry(θ) Rx(φ) for angles shape (..., 3) = (ψ, θ, φ); shape (..., 3, 3)."""
    yaw, pitch, roll = np.moveaxis(np.asarray(angles_rad, dtype=np.float64), -1, 0)
    cy, sy, cp, sp, cr, sr = (
        np.cos(yaw), np.sin(yaw), np.cos(pitch), np.sin(pitch), np.cos(roll), np.sin(roll)
    )  # fmt: skip
    rows = [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
    return np.stack([np.stack(row, axis=-1) for row in rows], axis=-2)


def euler_zyx_from_matrix(rotations: FloatArray) -> FloatArray:
    """(ψ, θ, φ) with θ ∈ [−90°, 90°] for rotations shape (..., 3, 3); shape (..., 3)."""
    yaw = np.arctan2(rotations[..., 1, 0], rotations[..., 0, 0])
    pitch = -np.arcsin(np.clip(rotations[..., 2, 0], -1.0, 1.0))
    roll = np.arctan2(rotations[..., 2, 1], rotations[..., 2, 2])
    return np.stack([yaw, pitch, roll], axis=-1)


def rotation_about_x(angle_rad: float) -> FloatArray:
    """Rotation matrix (3, 3) about x by ``angle_rad``."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rotation_about_z(angle_rad: float) -> FloatArray:
    """Rotation matrix (3, 3) about the vertical by ``angle_rad``."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotation_about_axis(axis: FloatArray, angle_rad: float | FloatArray) -> FloatArray:
    """Rotations by ``angle_rad`` (scalar or shape (...)) about ``axis`` (3,): shape (..., 3, 3)."""
    unit = np.asarray(axis, dtype=np.float64)
    unit = unit / np.linalg.norm(unit)
    return matrix_from_rotation_vector(
        np.multiply.outer(np.asarray(angle_rad, dtype=np.float64), unit)
    )


def rotation_vector_from_matrix(rotation: FloatArray) -> FloatArray:
    """The rotation vector (axis × angle, angle in [0, π]) of one rotation shape (3, 3)."""
    return 2.0 * quaternion_log(quaternion_from_matrix(rotation))


def matrix_from_rotation_vector(vector: FloatArray) -> FloatArray:
    """The rotations of rotation vectors shape (..., 3) (axis × angle), shape (..., 3, 3)."""
    return matrix_from_quaternion(quaternion_exp(0.5 * np.asarray(vector, dtype=np.float64)))


def rotation_aligning(source: FloatArray, target: FloatArray) -> FloatArray:
    """The smallest rotation taking unit vector ``source`` onto unit vector ``target``: one
    rotation, as the orientation primitives fit it (:func:`rotations_aligning` for many)."""
    axis = np.cross(source, target)
    sine, cosine = float(np.linalg.norm(axis)), float(np.dot(source, target))
    if sine < _SMALL_ANGLE:
        if cosine > 0.0:
            return np.eye(3)
        helper = np.eye(3)[int(np.argmin(np.abs(source)))]
        half_turn = np.cross(source, helper)
        return matrix_from_rotation_vector(np.pi * half_turn / np.linalg.norm(half_turn))
    return matrix_from_rotation_vector(axis / sine * np.arctan2(sine, cosine))


def rotations_aligning(source: FloatArray, targets: FloatArray) -> FloatArray:
    """The smallest rotations (n, 3, 3) taking unit vector ``source`` (3,) onto the direction of
    each row of ``targets`` (n, 3); about any axis normal to ``source`` for an opposite row."""
    unit = np.asarray(source, dtype=np.float64)
    rows = np.asarray(targets, dtype=np.float64)
    rows = rows / np.linalg.norm(rows, axis=-1, keepdims=True)
    axes = np.cross(unit, rows)
    sines = np.linalg.norm(axes, axis=-1)
    cosines = rows @ unit
    turned = sines >= _SMALL_ANGLE
    vectors = np.zeros_like(rows)
    vectors[turned] = axes[turned] * (np.arctan2(sines, cosines)[turned] / sines[turned])[:, None]
    opposite = ~turned & (cosines < 0.0)
    if opposite.any():
        half_turn = np.cross(unit, np.eye(3)[int(np.argmin(np.abs(unit)))])
        vectors[opposite] = np.pi * half_turn / np.linalg.norm(half_turn)
    return matrix_from_rotation_vector(vectors)


def slerp_matrices(start: FloatArray, end: FloatArray, phase: FloatArray) -> FloatArray:
    """Rotations on the shortest arc from ``start`` to ``end`` (3, 3) at ``phase`` (n,) in [0, 1].

    Returns shape (n, 3, 3): ``start @ exp(phase * log(start^T end))``.
    """
    relative = rotation_vector_from_matrix(np.asarray(start).T @ np.asarray(end))
    steps = np.asarray(phase, dtype=np.float64)
    if float(np.linalg.norm(relative)) < 1e-12:
        return np.broadcast_to(np.asarray(start, dtype=np.float64), (*steps.shape, 3, 3)).copy()
    return np.asarray(start) @ matrix_from_rotation_vector(np.multiply.outer(steps, relative))


def quaternion_multiply(left: FloatArray, right: FloatArray) -> FloatArray:
    """Hamilton product of quaternions shape (..., 4)."""
    w1, x1, y1, z1 = np.moveaxis(left, -1, 0)
    w2, x2, y2, z2 = np.moveaxis(right, -1, 0)
    return np.stack(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ],
        axis=-1,
    )


def quaternion_conjugate(quaternion: FloatArray) -> FloatArray:
    """q̄ (the inverse of a unit quaternion), shape (..., 4)."""
    return quaternion * np.array([1.0, -1.0, -1.0, -1.0])


def quaternion_log(quaternion: FloatArray) -> FloatArray:
    """log q of unit quaternions shape (..., 4) as vectors shape (..., 3): axis × half-angle,
    on the short way (w ≥ 0), so 2 log(q) is the rotation vector."""
    signed = np.where(quaternion[..., :1] < 0.0, -quaternion, quaternion)
    vector = signed[..., 1:]
    sine = np.linalg.norm(vector, axis=-1, keepdims=True)
    half_angle = np.arctan2(sine, signed[..., :1])
    scale = np.where(sine > _SMALL_ANGLE, half_angle / np.maximum(sine, _SMALL_ANGLE), 1.0)
    logarithm: FloatArray = vector * scale
    return logarithm


def quaternion_exp(vector: FloatArray) -> FloatArray:
    """exp of vectors shape (..., 3) (axis × half-angle) as unit quaternions shape (..., 4)."""
    vector = np.asarray(vector, dtype=np.float64)
    half_angle = np.linalg.norm(vector, axis=-1, keepdims=True)
    scale = np.where(
        half_angle > _SMALL_ANGLE, np.sin(half_angle) / np.maximum(half_angle, _SMALL_ANGLE), 1.0
    )
    return np.concatenate([np.cos(half_angle), vector * scale], axis=-1)


def quaternion_from_matrix(rotations: FloatArray) -> FloatArray:
    """Unit quaternions (w ≥ 0) of rotations shape (..., 3, 3), shape (..., 4)."""
    m = np.asarray(rotations, dtype=np.float64)
    xx, yy, zz = m[..., 0, 0], m[..., 1, 1], m[..., 2, 2]
    trace = xx + yy + zz
    zy, yz, xz, zx, yx, xy = (
        m[..., 2, 1],
        m[..., 1, 2],
        m[..., 0, 2],
        m[..., 2, 0],
        m[..., 1, 0],
        m[..., 0, 1],
    )
    # Four proportional candidates (Shepperd); the one with the largest norm is well conditioned.
    candidates = np.stack(
        [
            np.stack([1.0 + trace, zy - yz, xz - zx, yx - xy], axis=-1),
            np.stack([zy - yz, 1.0 + 2 * xx - trace, xy + yx, xz + zx], axis=-1),
            np.stack([xz - zx, xy + yx, 1.0 + 2 * yy - trace, yz + zy], axis=-1),
            np.stack([yx - xy, xz + zx, yz + zy, 1.0 + 2 * zz - trace], axis=-1),
        ],
        axis=-2,
    )
    norms = np.linalg.norm(candidates, axis=-1)
    best = np.take_along_axis(candidates, np.argmax(norms, axis=-1)[..., None, None], axis=-2)
    quaternion = best[..., 0, :] / np.max(norms, axis=-1)[..., None]
    signed: FloatArray = np.where(quaternion[..., :1] < 0.0, -quaternion, quaternion)
    return signed


def matrix_from_quaternion(quaternion: FloatArray) -> FloatArray:
    """Rotations shape (..., 3, 3) of unit quaternions shape (..., 4)."""
    w, x, y, z = np.moveaxis(np.asarray(quaternion, dtype=np.float64), -1, 0)
    rows = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]
    return np.stack([np.stack(row, axis=-1) for row in rows], axis=-2)


def rotation_angle_between(first: FloatArray, second: FloatArray) -> FloatArray:
    """Angle (rad) of first⁻¹ second for rotations shape (..., 3, 3), shape (...)."""
    relative = np.swapaxes(first, -1, -2) @ second
    cosine = 0.5 * (relative[..., 0, 0] + relative[..., 1, 1] + relative[..., 2, 2] - 1.0)
    angle: FloatArray = np.arccos(np.clip(cosine, -1.0, 1.0))
    return angle

"""The paper's orientation DMP: a :class:`~sas.primitives.dmp.DMP` on ZYX Euler angles.

Three things make Euler angles usable:

* **Unwrapping.** Angles from a rotation jump by 2π at ±π; :meth:`EulerDMP.fit` unwraps them
  along time so the demonstration is continuous.
* **The goal on the branch nearest the start.** A goal angle and the same angle ± 2π are the same
  orientation; the DMP takes the one within π of the start in each component (else it spins 2π).
* **A reference frame away from the singularity.** ZYX angles are singular at pitch ±90°, and a
  pour tilts the hand by about that much. :meth:`EulerDMP.fit_rotations` expresses each
  orientation R as Wᵀ R B, with B = the rotation taking the x axis onto the segment's net
  rotation axis (in the hand frame at the start) and W = R_start B. The relative orientation then
  starts at identity and the net rotation of the segment is a pure *roll* (about x), which ZYX
  angles represent for any angle: pitch stays near 0, far from ±90°, whatever the tilt. Without a
  reference (identity W and B) a tilt about the hand's y axis goes through the singularity and
  the Euler DMP breaks down (tested); :class:`~sas.primitives.QuaternionDMP` has no such issue.

Angles are ordered (yaw ψ, pitch θ, roll φ), R = Rz(ψ) Ry(θ) Rx(φ), in rad.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Self

import numpy as np
import numpy.typing as npt

from sas.arrays import FloatArray
from sas.errors import InputError
from sas.primitives.base import PrimitiveState, Trajectory, validate_demonstration, validate_point
from sas.primitives.dmp import DMP
from sas.primitives.rotations import (
    euler_zyx_from_matrix,
    matrix_from_euler_zyx,
    rotation_aligning,
    rotation_vector_from_matrix,
)

_NO_ROTATION = 1e-6
"""Net rotation (rad) below which a segment has no axis to align the reference with."""


@dataclass(frozen=True, eq=False)
class EulerDMP:
    """A DMP on ZYX Euler angles (rad) of Wᵀ R B: ``world_reference`` W and ``body_reference``
    B shape (3, 3) (identity unless fitted from rotations)."""

    dmp: DMP
    world_reference: FloatArray
    body_reference: FloatArray

    @classmethod
    def fit(cls, times_s: npt.ArrayLike, angles_rad: npt.ArrayLike, **options: Any) -> Self:
        """Learn from Euler angles shape (n, 3) (unwrapped here); ``options`` go to DMP.fit."""
        times, angles = validate_demonstration(times_s, angles_rad, width=3)
        dmp = DMP.fit(times, np.unwrap(angles, axis=0), **options)
        return cls(dmp, np.eye(3), np.eye(3))

    @classmethod
    def fit_rotations(
        cls, times_s: npt.ArrayLike, rotations: npt.ArrayLike, **options: Any
    ) -> Self:
        """Learn from rotation matrices shape (n, 3, 3), in the reference frame described in the
        module docstring (net rotation → roll, away from the ZYX singularity)."""
        matrices = np.asarray(rotations, dtype=np.float64)
        if matrices.ndim != 3 or matrices.shape[1:] != (3, 3):
            raise InputError(f"rotations must have shape (n, 3, 3), got {matrices.shape}")
        times, _ = validate_demonstration(times_s, matrices.reshape(matrices.shape[0], 9))
        net = rotation_vector_from_matrix(matrices[0].T @ matrices[-1])
        angle = float(np.linalg.norm(net))
        body = np.eye(3) if angle < _NO_ROTATION else rotation_aligning(np.eye(3)[0], net / angle)
        world = matrices[0] @ body
        angles = euler_zyx_from_matrix(world.T @ matrices @ body)
        dmp = DMP.fit(times, np.unwrap(angles, axis=0), **options)
        return cls(dmp, world, body)

    @property
    def duration_s(self) -> float:
        """Duration of the demonstration."""
        return self.dmp.duration_s

    @property
    def start(self) -> FloatArray:
        """First angles of the demonstration (rad), shape (3,)."""
        return self.dmp.start

    @property
    def goal(self) -> FloatArray:
        """Last angles of the demonstration (rad), shape (3,)."""
        return self.dmp.goal

    def to_angles(self, rotations: npt.ArrayLike) -> FloatArray:
        """Euler angles shape (..., 3) of world rotations shape (..., 3, 3) in this frame."""
        matrices = np.asarray(rotations, dtype=np.float64)
        return euler_zyx_from_matrix(self.world_reference.T @ matrices @ self.body_reference)

    def to_rotations(self, angles_rad: npt.ArrayLike) -> FloatArray:
        """World rotations shape (..., 3, 3) of Euler angles shape (..., 3) in this frame."""
        relative = matrix_from_euler_zyx(np.asarray(angles_rad, dtype=np.float64))
        world: FloatArray = self.world_reference @ relative @ self.body_reference.T
        return world

    def rollout(
        self,
        start: npt.ArrayLike,
        goal: npt.ArrayLike,
        dt_s: float,
        *,
        duration_s: float | None = None,
        horizon_s: float | None = None,
    ) -> Trajectory:
        """Angles (rad) from ``start`` to ``goal``, the goal on the branch nearest the start."""
        origin = validate_point("start", start, 3)
        return self.dmp.rollout(
            origin,
            nearest_branch(validate_point("goal", goal, 3), origin),
            dt_s,
            duration_s=duration_s,
            horizon_s=horizon_s,
        )

    def initial_state(
        self, start: npt.ArrayLike, goal: npt.ArrayLike, *, duration_s: float | None = None
    ) -> PrimitiveState:
        """The state at rest at ``start`` (rad) heading for ``goal`` (any branch)."""
        return self.dmp.initial_state(start, goal, duration_s=duration_s)

    def step(self, state: PrimitiveState, dt_s: float) -> PrimitiveState:
        """Advance by ``dt_s``, the state's goal taken on the branch nearest its start."""
        branch = nearest_branch(state.goal, state.start)
        following = self.dmp.step(dataclasses.replace(state, goal=branch), dt_s)
        return dataclasses.replace(following, goal=state.goal)

    def to_arrays(self) -> dict[str, FloatArray]:
        """Parameters as plain float64 arrays (for :mod:`sas.primitives.storage`)."""
        return {
            **self.dmp.to_arrays(),
            "world_reference": self.world_reference,
            "body_reference": self.body_reference,
        }

    @classmethod
    def from_arrays(cls, arrays: dict[str, FloatArray]) -> Self:
        """Rebuild from :meth:`to_arrays` output."""
        for key in ("world_reference", "body_reference"):
            if arrays[key].shape != (3, 3):
                raise InputError(f"array {key!r} has shape {arrays[key].shape}, expected (3, 3)")
        dmp = DMP.from_arrays(arrays)
        if dmp.dims != 3:
            raise InputError(f"an Euler DMP has 3 angles, the saved one has {dmp.dims}")
        return cls(dmp, arrays["world_reference"], arrays["body_reference"])


def nearest_branch(goal_rad: FloatArray, start_rad: FloatArray) -> FloatArray:
    """goal + 2πk per component, the k that puts it within π of the start."""
    turns = np.round((start_rad - goal_rad) / (2.0 * np.pi))
    branch: FloatArray = goal_rad + 2.0 * np.pi * turns
    return branch

"""Elbows kept outside a sphere centred on the torso (the paper's third null-space task).

For an elbow at distance ``d`` from the centre ``c`` with ``d < r + margin``, the desired
radial speed ``gain * (r + margin - d)`` along ``n = (p_e - c) / d`` becomes a joint velocity
through the minimum-norm inverse of the 1-row Jacobian ``J_n = n^T (J_e - J_c)``; the task is
violated when ``d < r``, i.e. a self-collision of the arm with the torso is likely.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from sas.arrays import FloatArray
from sas.robot.kinematics import KinematicState
from sas.robot.model import norm
from sas.robot.tasks.base import TaskViolation


@dataclass(frozen=True)
class ElbowSphereTask:
    """Keep each elbow frame (arm, Pinocchio frame id) outside the torso sphere."""

    elbow_frames: tuple[tuple[str, int], ...]
    center_frame: int
    center_offset_m: tuple[float, float, float]
    radius_m: float
    gain: float = 1.0
    margin_m: float = 0.03
    name: str = "elbow_sphere"

    def _radial(
        self, state: KinematicState, frame: int, center: FloatArray
    ) -> tuple[float, FloatArray]:
        """Distance (m) of an elbow frame from the centre, and the offset to it (3,)."""
        offset: FloatArray = state.placement(frame).translation - center  # no copy first
        return norm(offset), offset

    def _center(self, state: KinematicState) -> FloatArray:
        return state.point(self.center_frame, self.offset)

    @functools.cached_property
    def offset(self) -> FloatArray:
        """``center_offset_m`` as an array (made once: the IK step reads it every period)."""
        return np.asarray(self.center_offset_m, dtype=np.float64)

    def velocity(self, state: KinematicState, arms: tuple[str, ...]) -> FloatArray:
        """Push elbows of active arms out of the sphere (plus margin)."""
        velocity = np.zeros(len(state.active))
        center_m = self._center(state)
        center_jacobian: FloatArray | None = None
        for arm, frame in self.elbow_frames:
            if arm not in arms:
                continue
            distance, offset = self._radial(state, frame, center_m)
            depth = self.radius_m + self.margin_m - distance
            if depth <= 0.0:  # the usual case: the direction is not needed
                continue
            normal = offset / max(distance, 1e-9)
            # The centre moves with the torso: the relative velocity is what matters.
            if center_jacobian is None:
                center_jacobian = state.point_jacobian(self.center_frame, self.offset)
            relative = state.jacobian(frame)[:3] - center_jacobian
            row = normal.dot(relative)
            velocity += row * (self.gain * depth / max(float(row.dot(row)), 1e-6))
        return velocity

    def violations(self, state: KinematicState, arms: tuple[str, ...]) -> tuple[TaskViolation, ...]:
        """Elbows inside the sphere, with the depth in m."""
        found = []
        center_m = self._center(state)
        for arm, frame in self.elbow_frames:
            distance, _ = self._radial(state, frame, center_m)
            if distance < self.radius_m:
                found.append(TaskViolation(self.name, arm, self.radius_m - distance))
        return tuple(found)

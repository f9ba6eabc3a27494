"""Learning each segment the moment the arm manager closes it (paper Sec. III-B).

* **FOA** (far-object action) -> :class:`~sas.primitives.LinearDS`: a stable point-to-point
  motion that always ends at its goal, starting from rest.
* **NOA** (near-object action) -> :class:`~sas.primitives.DMP` (Eq. (2)), which reproduces the
  demonstrated shape near the object.
* Every segment also gets the paper's separate orientation DMP on Euler angles
  (:class:`~sas.primitives.EulerDMP`); for a FOA this goes beyond the paper, so that the hand
  turns as demonstrated (the carry back from the pour untilts the bottle).

**Frames.** Positions are learned relative to the segment's target object: ``q = p - o`` with
``o`` the target's position at the segment's last sample and the world axes (the objects stand
upright; their orientation is not tracked), so a primitive executed with ``o`` = where the object
is *now* follows the object. A segment without a target is learned in the robot base frame.
Orientations are in the robot base frame (the same as the object frame, axes being shared).

Segments shorter than the primitives' minimum of samples (a command given right after a sphere
boundary) are stretched to that minimum at the suit's 100 Hz (0.09 s) and resampled linearly, so
they still yield a primitive.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sas.arrays import FloatArray
from sas.language.ast import PrimitiveKind
from sas.primitives import DMP, EulerDMP, LinearDS
from sas.primitives.base import MIN_SAMPLES
from sas.primitives.rotations import slerp_matrices
from sas.teaching.arm_manager import Segment

#: Sample spacing a too-short segment is stretched to (the suit's 100 Hz).
SHORT_SEGMENT_STEP_S = 0.01


@dataclass(frozen=True, eq=False)
class LearnedMotion:
    """A segment's primitives: ``position`` in the frame at ``origin_m`` (3,), ``orientation``."""

    segment: Segment
    origin_m: FloatArray
    position: LinearDS | DMP
    orientation: EulerDMP

    def reproduce(self, dt_s: float = 0.01) -> tuple[FloatArray, FloatArray]:
        """Roll the primitives out from the segment's own start to its goal, base frame.

        Returns times (m,) and positions (m, 3) over the demonstrated duration.
        """
        start = self.segment.start_position_m - self.origin_m
        goal = self.segment.goal_position_m - self.origin_m
        trajectory = self.position.rollout(start, goal, dt_s)
        return trajectory.times_s, trajectory.positions + self.origin_m


def _demonstration(segment: Segment) -> tuple[FloatArray, FloatArray, FloatArray]:
    times = segment.times_s - segment.times_s[0]
    positions = segment.positions_m
    rotations = segment.rotations
    if times.shape[0] >= MIN_SAMPLES:
        return times, positions, rotations
    duration = (MIN_SAMPLES - 1) * SHORT_SEGMENT_STEP_S
    grid = np.linspace(0.0, duration, MIN_SAMPLES)
    if times.shape[0] == 1:
        return grid, np.repeat(positions, MIN_SAMPLES, axis=0), np.repeat(rotations, MIN_SAMPLES, 0)
    scaled = times * (duration / times[-1])
    positions = np.stack([np.interp(grid, scaled, positions[:, j]) for j in range(3)], axis=1)
    rotations = slerp_matrices(rotations[0], rotations[-1], grid / duration)
    return grid, positions, rotations


def learn_segment(segment: Segment) -> LearnedMotion:
    """Fit the primitives of one segment (see the module docstring)."""
    origin = np.zeros(3) if segment.target_position_m is None else segment.target_position_m.copy()
    times, positions, rotations = _demonstration(segment)
    local = positions - origin
    position: LinearDS | DMP
    if segment.kind is PrimitiveKind.NOA:
        position = DMP.fit(times, local)
    elif np.max(np.abs(local - local[0])) < 1e-9:
        position = LinearDS.fit(times, local, max_speed=1.0)
    else:
        position = LinearDS.fit(times, local)
    orientation = EulerDMP.fit_rotations(times, rotations)
    return LearnedMotion(segment, origin, position, orientation)

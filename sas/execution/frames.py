"""Re-targeting a learned segment to where its target object is now (generalisation, not replay).

A learned segment's positions are stored relative to its target object, ``q = p - o`` (world
axes, :mod:`sas.teaching.learning`), and its orientations in the robot base frame. Executing it
where the object is now needs two things:

* **The origin follows the object.** The hand target is ``p = o(t) + R q`` with ``o(t)`` the
  object's position at every control step, so a NOA at a bottle, or a FOA ending at it, follows
  the bottle if it moves during the motion. An object the executing hand holds would drag its
  own frame along; its frame is the place it was taken from (a carry back ends where the bottle
  stood, as the symbolic world's ``moves_to = "origin"``).
* **The frame turns with the approach.** Bottles are symmetric about their axis, so the only
  meaningful yaw of their frame is the direction the arm comes from. The segment frame's x axis
  is the horizontal direction the arm approaches the object from now (the plant chooses it: the
  direction from the arm's shoulder, turned if need be so that the hand's corridor keeps clear of
  the bottles around, see :meth:`sas.execution.plant.Plant.approach_heading`); at teaching it
  is recovered
  from the demonstration itself, as the heading of the hand's approach axis (x) at the end of the
  segment nearest its target (where the hand faced the object). ``R = Rz(Δψ)`` with
  ``Δψ = ψ_now - ψ_taught`` turns positions and orientations about the vertical through the
  object, so a bottle taught on the left and found on the right is approached from the right
  side of the arm, as a person would, instead of with the taught absolute heading (which the arm
  could not reach across the body).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from sas.arrays import FloatArray
from sas.primitives.euler_dmp import EulerDMP
from sas.primitives.rotations import rotation_about_z

#: Below this horizontal length (m, or of a unit axis) a direction has no usable heading.
_NO_HEADING = 1e-6


def heading_rad(vector: FloatArray) -> float | None:
    """Yaw (rad) of the horizontal part of ``vector`` (3,), ``None`` if it is (near) vertical."""
    if math.hypot(float(vector[0]), float(vector[1])) < _NO_HEADING:
        return None
    return math.atan2(float(vector[1]), float(vector[0]))


def wrap_rad(angle_rad: float) -> float:
    """``angle_rad`` wrapped into [-π, π)."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


def taught_heading_rad(
    start_local_m: FloatArray, goal_local_m: FloatArray, orientation: EulerDMP
) -> float | None:
    """Heading of the hand's approach axis at the end of the segment nearest its target.

    ``start_local_m`` and ``goal_local_m`` (3,) are the demonstration's first and last positions
    relative to the target; the orientation primitive gives the hand rotations there. ``None``
    when the approach axis was vertical at that end.
    """
    nearer_goal = float(np.linalg.norm(goal_local_m)) <= float(np.linalg.norm(start_local_m))
    angles = orientation.goal if nearer_goal else orientation.start
    rotation = orientation.to_rotations(angles)
    return heading_rad(rotation[:, 0])


@dataclass(frozen=True)
class SegmentFrame:
    """The frame a segment runs in: origin (3,) m and yaw ``yaw_rad`` = Δψ about the vertical."""

    origin_m: FloatArray
    yaw_rad: float

    @property
    def rotation(self) -> FloatArray:
        """Rz(Δψ), shape (3, 3), read-only."""
        return _yaw_rotation(self.yaw_rad)

    def moved_to(self, origin_m: FloatArray) -> SegmentFrame:
        """The same frame at a new origin (the object moved)."""
        return SegmentFrame(np.array(origin_m, dtype=np.float64), self.yaw_rad)

    def to_local(self, position_m: FloatArray) -> FloatArray:
        """A world position (3,) as the taught local offset ``Rz(-Δψ) (p - o)``."""
        local: FloatArray = self.rotation.T @ (np.asarray(position_m) - self.origin_m)
        return local

    def to_world(self, local_m: FloatArray) -> FloatArray:
        """A taught local offset (3,) as a world position ``o + Rz(Δψ) q``."""
        world: FloatArray = self.origin_m + self.rotation @ np.asarray(local_m)
        return world

    def rotation_to_taught(self, rotation: FloatArray) -> FloatArray:
        """A world hand rotation (3, 3) as the taught one ``Rz(-Δψ) R``."""
        taught: FloatArray = self.rotation.T @ rotation
        return taught

    def rotation_to_world(self, rotation: FloatArray) -> FloatArray:
        """A taught hand rotation (3, 3) as the world one ``Rz(Δψ) R``."""
        world: FloatArray = self.rotation @ rotation
        return world


def segment_frame(
    origin_m: FloatArray,
    heading_now_rad: float | None,
    start_local_m: FloatArray,
    goal_local_m: FloatArray,
    orientation: EulerDMP,
) -> SegmentFrame:
    """The frame of a segment about to run at an object now at ``origin_m`` (3,), approached
    now along the horizontal heading ``heading_now_rad``: Δψ = ψ_now - ψ_taught (0 if either
    is undefined)."""
    origin = np.asarray(origin_m, dtype=np.float64)
    taught = taught_heading_rad(start_local_m, goal_local_m, orientation)
    yaw = 0.0 if heading_now_rad is None or taught is None else wrap_rad(heading_now_rad - taught)
    return SegmentFrame(origin.copy(), yaw)


@functools.lru_cache(maxsize=256)
def _yaw_rotation(yaw_rad: float) -> FloatArray:
    """Rz(yaw), kept: a segment's frame moves with its object every control period, its yaw
    stays, and the frame turns several vectors and rotations each period."""
    matrix = rotation_about_z(yaw_rad)
    matrix.flags.writeable = False
    return matrix

"""Torso joints kept inside bounds (the paper's first null-space task).

Desired velocity ``gain * (clip(q, low + margin, high - margin) - q)`` on each torso joint: zero
well inside the bounds, pulling back once a joint comes within ``margin_rad`` of a bound.
It is violated when a joint is outside ``[low, high]``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sas.arrays import FloatArray
from sas.robot.description import Interval
from sas.robot.kinematics import KinematicState
from sas.robot.tasks.base import TaskViolation


@dataclass(frozen=True)
class TorsoBoundsTask:
    """Keep each torso joint (Pinocchio index ``q_index``) inside its ``Interval``."""

    bounds_rad: tuple[tuple[str, int, Interval], ...]
    gain: float = 0.5
    margin_rad: float = 0.05
    name: str = "torso_bounds"

    def velocity(self, state: KinematicState, arms: tuple[str, ...]) -> FloatArray:
        """Pull torso joints back from their bounds."""
        velocity = np.zeros(len(state.active))
        for _joint, index, bound in self.bounds_rad:
            column = state.column(index)
            if column is None:
                continue
            q = state.q[index]
            inside = min(max(q, bound.low + self.margin_rad), bound.high - self.margin_rad)
            velocity[column] = self.gain * (inside - q)
        return velocity

    def violations(self, state: KinematicState, arms: tuple[str, ...]) -> tuple[TaskViolation, ...]:
        """Torso joints outside their bounds, with the excess in rad."""
        found = []
        for joint, index, bound in self.bounds_rad:
            q = float(state.q[index])
            if not bound.contains(q):
                excess = bound.low - q if q < bound.low else q - bound.high
                found.append(TaskViolation(self.name, joint, excess))
        return tuple(found)

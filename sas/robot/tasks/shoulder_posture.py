"""Shoulders kept in a natural orientation (the paper's second null-space task).

Desired velocity ``gain * (q_natural - q)`` on the shoulder joints of the arms that have a
target. It is a preference, not a constraint: it has no violations, and the IK reports how far
the shoulders are from natural through :meth:`ShoulderPostureTask.deviation_rad`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sas.arrays import FloatArray
from sas.robot.kinematics import KinematicState
from sas.robot.tasks.base import TaskViolation


@dataclass(frozen=True)
class ShoulderPostureTask:
    """Pull each arm's shoulder joints (arm, Pinocchio index, natural angle) toward natural."""

    natural_rad: tuple[tuple[str, int, float], ...]
    gain: float = 0.05
    name: str = "shoulder_posture"

    def velocity(self, state: KinematicState, arms: tuple[str, ...]) -> FloatArray:
        """Velocity toward the natural shoulder angles of the active arms."""
        velocity = np.zeros(len(state.active))
        for arm, index, natural in self.natural_rad:
            column = state.column(index)
            if arm in arms and column is not None:
                velocity[column] = self.gain * (natural - state.q[index])
        return velocity

    def violations(self, state: KinematicState, arms: tuple[str, ...]) -> tuple[TaskViolation, ...]:
        """None: a natural posture is a preference."""
        return ()

    def deviation_rad(self, q: FloatArray, arm: str) -> float:
        """Largest distance (rad) of ``arm``'s shoulder joints from natural at ``q``."""
        gaps = [abs(q[index] - natural) for name, index, natural in self.natural_rad if name == arm]
        return float(max(gaps, default=0.0))

"""Shoulders kept in a natural orientation (the paper's second null-space task).

Desired velocity ``gain * (q_natural - q)`` on the shoulder joints of the arms that have a
target. It is a preference, not a constraint: it has no violations, and the IK reports how far
the shoulders are from natural through :meth:`ShoulderPostureTask.deviation_rad`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sas.arrays import FloatArray, IntArray
from sas.robot.kinematics import KinematicState
from sas.robot.tasks.base import TaskViolation


@dataclass(frozen=True)
class ShoulderPostureTask:
    """Pull each arm's shoulder joints (arm, Pinocchio index, natural angle) toward natural."""

    natural_rad: tuple[tuple[str, int, float], ...]
    gain: float = 0.05
    name: str = "shoulder_posture"
    #: (columns, indices, natural angles) of the driven shoulder joints, per arms and columns.
    _plans: dict[tuple[object, ...], tuple[IntArray, IntArray, FloatArray]] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )

    def plan(
        self, state: KinematicState, arms: tuple[str, ...]
    ) -> tuple[IntArray, IntArray, FloatArray]:
        """The driven shoulder joints of ``arms``: columns, indices and natural angles (kept
        per arms and columns; the IK's compiled step reads them too)."""
        key = (arms, state.active.tobytes())
        plan = self._plans.get(key)
        if plan is None:
            chosen = [
                (state.column(index), index, natural)
                for arm, index, natural in self.natural_rad
                if arm in arms and state.column(index) is not None
            ]
            plan = _columns(chosen)
            self._plans[key] = plan
        return plan

    def velocity(self, state: KinematicState, arms: tuple[str, ...]) -> FloatArray:
        """Velocity toward the natural shoulder angles of the active arms."""
        columns, indices, natural = self.plan(state, arms)
        velocity = np.zeros(len(state.active))
        velocity[columns] = self.gain * (natural - state.q[indices])
        return velocity

    def violations(self, state: KinematicState, arms: tuple[str, ...]) -> tuple[TaskViolation, ...]:
        """None: a natural posture is a preference."""
        return ()

    def deviation_rad(self, q: FloatArray, arm: str) -> float:
        """Largest distance (rad) of ``arm``'s shoulder joints from natural at ``q``."""
        gaps = [abs(q[index] - natural) for name, index, natural in self.natural_rad if name == arm]
        return float(max(gaps, default=0.0))


def _columns(
    chosen: list[tuple[int | None, int, float]],
) -> tuple[IntArray, IntArray, FloatArray]:
    """(column, index, value) triples as three arrays."""
    columns = np.array([c for c, _, _ in chosen], dtype=np.int64)
    indices = np.array([i for _, i, _ in chosen], dtype=np.int64)
    return columns, indices, np.array([v for _, _, v in chosen], dtype=np.float64)

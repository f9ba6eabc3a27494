"""Torso joints kept inside bounds (the paper's first null-space task).

Desired velocity ``gain * (clip(q, low + margin, high - margin) - q)`` on each torso joint: zero
well inside the bounds, pulling back once a joint comes within ``margin_rad`` of a bound.
It is violated when a joint is outside ``[low, high]``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sas.arrays import FloatArray, IntArray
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

    #: (columns, indices, lower and upper ends of the free range) per active columns.
    _plans: dict[bytes, tuple[IntArray, IntArray, FloatArray, FloatArray]] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )

    def plan(self, state: KinematicState) -> tuple[IntArray, IntArray, FloatArray, FloatArray]:
        """The torso joints: columns, indices and the range kept free of pulls (kept per
        active columns; the IK's compiled step reads them too)."""
        key = state.active.tobytes()
        plan = self._plans.get(key)
        if plan is None:
            rows = [
                (column, index, bound.low + self.margin_rad, bound.high - self.margin_rad)
                for _joint, index, bound in self.bounds_rad
                if (column := state.column(index)) is not None
            ]
            plan = (
                np.array([r[0] for r in rows], dtype=np.int64),
                np.array([r[1] for r in rows], dtype=np.int64),
                np.array([r[2] for r in rows], dtype=np.float64),
                np.array([r[3] for r in rows], dtype=np.float64),
            )
            self._plans[key] = plan
        return plan

    def velocity(self, state: KinematicState, arms: tuple[str, ...]) -> FloatArray:
        """Pull torso joints back from their bounds."""
        columns, indices, low, high = self.plan(state)
        q = state.q[indices]
        velocity = np.zeros(len(state.active))
        velocity[columns] = self.gain * (np.minimum(np.maximum(q, low), high) - q)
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

"""Arm joints kept away from their limits (a null-space task added to the paper's three).

Desired velocity ``gain * (clip(q, low + margin, high - margin) - q)`` on each joint of the
arms that have a target: zero well inside the range, pulling back once a joint comes within
``margin_rad`` of a limit. Why: the one-step DLS follows the hand wherever the joints drift,
and on a lift-and-carry to the far side the drift can run the elbow into its stretched limit
(0 rad, a singularity) together with the wrist and the torso pitch; the hand then falls
behind and the arm swings through the body (the runs this was found on: docs/execution.md,
*Where the settings come from*). The pull back keeps
room to follow; where the hands need a joint at its limit anyway, the IK saturates it
(:mod:`sas.robot.ik`). The margin (0.3 rad) is below the home posture's distance from any
limit (the elbow is 0.34 rad from fully bent), so the natural posture is left alone.

It is a preference like the shoulder posture: the hands' task and the torso bounds win where
they conflict, so it has no violations.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sas.arrays import FloatArray, IntArray
from sas.robot.kinematics import KinematicState
from sas.robot.tasks.base import TaskViolation


@dataclass(frozen=True)
class JointRangeTask:
    """Keep each arm joint (arm, Pinocchio index, lower rad, upper rad) off its limits."""

    limits_rad: tuple[tuple[str, int, float, float], ...]
    gain: float = 0.5
    margin_rad: float = 0.3
    name: str = "joint_range"

    #: (columns, indices, lower and upper ends of the free range) per arms and columns.
    _plans: dict[tuple[object, ...], tuple[IntArray, IntArray, FloatArray, FloatArray]] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )

    def velocity(self, state: KinematicState, arms: tuple[str, ...]) -> FloatArray:
        """Velocity away from the limits for the joints of the active arms."""
        columns, indices, low, high = self.plan(state, arms)
        q = state.q[indices]
        velocity = np.zeros(len(state.active))
        velocity[columns] = self.gain * (np.minimum(np.maximum(q, low), high) - q)
        return velocity

    def plan(
        self, state: KinematicState, arms: tuple[str, ...]
    ) -> tuple[IntArray, IntArray, FloatArray, FloatArray]:
        """The driven joints of ``arms``: columns, indices and the range kept free of pulls
        (kept per arms and columns; the IK's compiled step reads them too)."""
        key = (arms, state.active.tobytes())
        found = self._plans.get(key)
        if found is None:
            found = self._plans[key] = self._rows(state, arms)
        return found

    def _rows(
        self, state: KinematicState, arms: tuple[str, ...]
    ) -> tuple[IntArray, IntArray, FloatArray, FloatArray]:
        rows = []
        for arm, index, low, high in self.limits_rad:
            column = state.column(index)
            if arm in arms and column is not None:
                margin = min(self.margin_rad, (high - low) / 2)
                rows.append((column, index, low + margin, high - margin))
        return (
            np.array([r[0] for r in rows], dtype=np.int64),
            np.array([r[1] for r in rows], dtype=np.int64),
            np.array([r[2] for r in rows], dtype=np.float64),
            np.array([r[3] for r in rows], dtype=np.float64),
        )

    def violations(self, state: KinematicState, arms: tuple[str, ...]) -> tuple[TaskViolation, ...]:
        """None: a joint near its limit is allowed when the hand needs it there."""
        return ()

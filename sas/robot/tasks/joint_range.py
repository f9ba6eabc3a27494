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

from dataclasses import dataclass

import numpy as np

from sas.arrays import FloatArray
from sas.robot.kinematics import KinematicState
from sas.robot.tasks.base import TaskViolation


@dataclass(frozen=True)
class JointRangeTask:
    """Keep each arm joint (arm, Pinocchio index, lower rad, upper rad) off its limits."""

    limits_rad: tuple[tuple[str, int, float, float], ...]
    gain: float = 0.5
    margin_rad: float = 0.3
    name: str = "joint_range"

    def velocity(self, state: KinematicState, arms: tuple[str, ...]) -> FloatArray:
        """Velocity away from the limits for the joints of the active arms."""
        velocity = np.zeros(len(state.active))
        for arm, index, low, high in self.limits_rad:
            column = state.column(index)
            if arm not in arms or column is None:
                continue
            margin = min(self.margin_rad, (high - low) / 2)
            q = float(state.q[index])
            velocity[column] = self.gain * (min(max(q, low + margin), high - margin) - q)
        return velocity

    def violations(self, state: KinematicState, arms: tuple[str, ...]) -> tuple[TaskViolation, ...]:
        """None: a joint near its limit is allowed when the hand needs it there."""
        return ()

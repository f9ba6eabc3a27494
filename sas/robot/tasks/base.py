"""What every null-space task offers the IK."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from sas.arrays import FloatArray
from sas.robot.kinematics import KinematicState


@dataclass(frozen=True)
class TaskViolation:
    """A secondary task that does not hold at a configuration.

    ``amount`` is how far it is off, in the task's unit (rad for joint bounds, m for the
    elbow sphere); ``subject`` names the joint or arm concerned.
    """

    task: str
    subject: str
    amount: float

    def __str__(self) -> str:
        return f"{self.task} violated by {self.subject} ({self.amount:.4g})"


class NullSpaceTask(Protocol):
    """A secondary task: a desired joint velocity, projected by the IK into the null space."""

    @property
    def name(self) -> str:
        """Task name used in violation reports."""
        ...

    def velocity(self, state: KinematicState, arms: tuple[str, ...]) -> FloatArray:
        """Desired joint velocity (n_active,) rad/iteration for the arms that have targets."""
        ...

    def violations(self, state: KinematicState, arms: tuple[str, ...]) -> tuple[TaskViolation, ...]:
        """How the task fails at ``state`` (empty when it holds)."""
        ...

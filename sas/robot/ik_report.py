"""What a whole-body IK solve or control step reports: each hand's remaining error, the
secondary tasks it broke, whether it converged (:mod:`sas.robot.ik`)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from sas.arrays import FloatArray
from sas.robot.tasks.base import TaskViolation


@dataclass(frozen=True)
class ArmError:
    """Remaining error of one hand: position (m) and orientation (rad, 0 if rotation is free)."""

    position_m: float
    orientation_rad: float


@dataclass(frozen=True)
class IKReport:
    """Outcome of an IK solve or control step.

    ``errors`` maps each active arm to its remaining error; ``violations`` lists secondary
    tasks that do not hold at the result; ``converged`` means all errors within tolerance.
    """

    errors: Mapping[str, ArmError]
    violations: tuple[TaskViolation, ...]
    converged: bool
    iterations: int

    def describe(self) -> str:
        """One line for messages and logs."""
        parts = [
            f"{arm}: {error.position_m * 1000:.1f} mm, {np.rad2deg(error.orientation_rad):.1f} deg"
            for arm, error in self.errors.items()
        ]
        state = "converged" if self.converged else "NOT converged"
        broken = "; ".join(str(v) for v in self.violations) or "no task violated"
        return f"IK {state} after {self.iterations} iterations ({', '.join(parts)}); {broken}"


@dataclass(frozen=True)
class IKResult:
    """Configuration (Pinocchio order) reached by a solve, with its report."""

    q: FloatArray
    report: IKReport


def worst_error(report: IKReport) -> float:
    """Largest hand error of a report, orientation weighted as 0.1 m per rad."""
    return max(
        (e.position_m + 0.1 * e.orientation_rad for e in report.errors.values()), default=0.0
    )

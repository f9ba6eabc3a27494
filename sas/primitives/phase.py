"""The canonical system of Eq. (2c): ṡ = −γ s, so s(u) = exp(−γ u) in normalised time u = t/τ.

The phase starts at 1 and decays to ``final_phase`` at the end of the demonstrated duration
(u = 1); it drives the basis functions and switches the forcing term off as s → 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sas.arrays import FloatArray
from sas.errors import InputError


@dataclass(frozen=True)
class CanonicalSystem:
    """ṡ = −γ s with decay rate ``gamma`` per unit of normalised time."""

    gamma: float

    def __post_init__(self) -> None:
        if not (np.isfinite(self.gamma) and self.gamma > 0.0):
            raise InputError(f"phase decay rate γ must be positive, got {self.gamma!r}")

    @classmethod
    def reaching(cls, final_phase: float) -> CanonicalSystem:
        """The system whose phase is ``final_phase`` (0 < s < 1) at the end of the motion."""
        if not 0.0 < final_phase < 1.0:
            raise InputError(f"final phase must lie in (0, 1), got {final_phase!r}")
        return cls(float(-np.log(final_phase)))

    def phase(self, normalised_time: FloatArray | float) -> FloatArray:
        """s(u) = exp(−γ u)."""
        return np.exp(-self.gamma * np.asarray(normalised_time, dtype=np.float64))

"""Gaussian basis functions in the phase s for the DMP forcing term of Eq. (2b).

f(s) = Σ_i w_i ψ_i(s) s / Σ_i ψ_i(s),  ψ_i(s) = exp(−h_i (s − c_i)²).

Centres c_i are spread evenly in *time* (c_i = exp(−γ u_i), u_i evenly in [0, 1]) and the widths
give neighbouring functions an overlap of ``overlap`` at their midpoint. The factor s makes f
vanish as s → 0, which is what guarantees convergence to the goal.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sas.arrays import FloatArray
from sas.errors import InputError
from sas.primitives.phase import CanonicalSystem

DEFAULT_OVERLAP = 0.8


@dataclass(frozen=True, eq=False)
class GaussianBasis:
    """Centres and widths of the basis functions, each shape (n_basis,)."""

    centres: FloatArray
    widths: FloatArray

    @classmethod
    def spread(
        cls, count: int, canonical: CanonicalSystem, overlap: float = DEFAULT_OVERLAP
    ) -> GaussianBasis:
        """``count`` functions evenly spaced in time over the motion."""
        if count < 2:
            raise InputError(f"a DMP needs at least 2 basis functions, got {count}")
        if not 0.0 < overlap < 1.0:
            raise InputError(f"basis overlap must lie in (0, 1), got {overlap!r}")
        centres = canonical.phase(np.linspace(0.0, 1.0, count))
        gaps = np.abs(np.diff(centres))
        gaps = np.append(gaps, gaps[-1])
        widths = -np.log(overlap) / (0.5 * gaps) ** 2
        return cls(centres, widths)

    @property
    def count(self) -> int:
        """Number of basis functions."""
        return int(self.centres.shape[0])

    def features(self, phase: FloatArray) -> FloatArray:
        """ψ_i(s) s / Σ_j ψ_j(s) for phases shape (m,), shape (m, n_basis); f = features @ w."""
        distances = phase[:, None] - self.centres[None, :]
        log_activations = -self.widths[None, :] * distances**2
        log_activations -= log_activations.max(axis=1, keepdims=True)
        activations = np.exp(log_activations)
        normalised: FloatArray = activations * (phase / activations.sum(axis=1))[:, None]
        return normalised

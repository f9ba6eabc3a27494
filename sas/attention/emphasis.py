"""Emphasis e_b = μ_b / λ_b: the activation frequency of a behaviour (paper Sec. II-B).

High for accessible (short period λ) and task-relevant (high magnitude μ) behaviours; the
contention scheduler gives exclusive resources to the behaviours with the highest emphasis.
"""

from __future__ import annotations

import numpy as np


def emphasis(magnitude: np.ndarray, period_s: np.ndarray) -> np.ndarray:
    """e = μ / λ (per second), elementwise for arrays of the same shape."""
    result: np.ndarray = np.asarray(magnitude, dtype=float) / np.asarray(period_s, dtype=float)
    return result

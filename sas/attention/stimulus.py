"""Stimulus σ_b: how accessible a behaviour's target is (paper Sec. II-B).

As in the paper (and [4]), the distance of the target estimates accessibility: the stimulation
is higher the closer the behaviour's arm hand is to its target,
``σ_b = exp(-d_b / d0)`` with ``d_b = ||p_hand(arm_b) - p_target(b)||``, so σ ∈ (0, 1] and
σ = 1 at the target (or for a behaviour without a target).
"""

from __future__ import annotations

import numpy as np


def distances_m(hands_m: np.ndarray, targets_m: np.ndarray) -> np.ndarray:
    """Euclidean distances, metres, shape (n,), between rows of two (n, 3) arrays.

    The squares are summed in a fixed order, x + z, then + y (the order ``np.einsum`` took on
    the machine the shipped traces were recorded on), so that a distance is the same float on
    every machine and a recorded trace replays exactly.
    """
    squares = np.subtract(hands_m, targets_m, dtype=float)
    squares *= squares
    result: np.ndarray = squares[:, 0] + squares[:, 2]
    result += squares[:, 1]
    return np.sqrt(result, out=result)


def stimulus(distance_m: np.ndarray, distance_scale_m: float) -> np.ndarray:
    """σ = exp(-d / d0) for distances d (metres, any shape); values in (0, 1]."""
    result = np.divide(distance_m, -distance_scale_m, out=np.empty(np.shape(distance_m)))
    # d / (-d0) is exactly -(d / d0): the sign of a quotient is set apart from its rounding
    return np.exp(result, out=result)

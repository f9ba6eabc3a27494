"""The numpy array types of sas's public signatures, defined once for every package, and the
length of a small vector."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

#: A float64 array of any shape (positions in m, rotations, samples).
FloatArray = NDArray[np.float64]
#: An int64 array of any shape (indices).
IntArray = NDArray[np.int64]


def length(vector: FloatArray) -> float:
    """Euclidean length of a 1-D float vector: the same number as ``np.linalg.norm`` (which
    works it out as ``sqrt(x.dot(x))`` too), without its per-call checks, for loops that take
    a length every control period or every sample."""
    return math.sqrt(float(vector.dot(vector)))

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


def length3(x: float, y: float, z: float) -> float:
    """:func:`length` of the vector (x, y, z) given as Python floats, the same number: the dot
    of three numbers adds their squares in this order. For a length asked every control period
    of numbers already out of their arrays (a quarter of the cost of a subtraction and a dot)."""
    return math.sqrt(x * x + y * y + z * z)

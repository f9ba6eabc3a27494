"""The numpy array types of sas's public signatures, defined once for every package."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

#: A float64 array of any shape (positions in m, rotations, samples).
FloatArray = NDArray[np.float64]
#: An int64 array of any shape (indices).
IntArray = NDArray[np.int64]

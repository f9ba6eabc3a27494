"""The small dense linear algebra of the whole-body IK step (:mod:`sas.robot.ik`), called every
control period: numpy's solve without its wrapper, a norm clip and cached identities.

The step's products are written ``a.dot(b)``: the BLAS call of ``a @ b`` with the same numbers
(tests/robot/test_ik_fast_paths.py checks the shapes used), at half the dispatch cost of the
matmul ufunc on these small matrices.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numpy.linalg import _umath_linalg

from sas.arrays import FloatArray


def solve(systems: FloatArray, right: FloatArray) -> FloatArray:
    """``np.linalg.solve(systems, right)`` for float64 matrices: the same LAPACK gufunc (the
    same numbers), called without the wrapper's checks and error state, which cost a third of
    a solve, and the IK solves once or twice every control period. The wrapper's one use here
    would be raising on a singular system, and these never are: each is a Gram matrix plus a
    positive multiple of the identity (``lambda^2``, which :class:`IKSettings` keeps positive,
    or the projector's damping squared)."""
    solved: FloatArray = _umath_linalg.solve(systems, right, signature="dd->d")
    return solved


def clip_norm(vector: FloatArray, limit: float) -> FloatArray:
    """``vector`` shortened to length ``limit`` if it is longer (:func:`norm`, inlined)."""
    length = math.sqrt(float(vector.dot(vector)))
    return vector if length <= limit else vector * (limit / length)


@functools.cache
def identity_matrix(size: int) -> FloatArray:
    """Identity matrix of ``size`` (cached: the IK asks for the same few sizes every step)."""
    matrix = np.eye(size)
    matrix.flags.writeable = False
    return matrix

"""The controller's shortcuts give the numbers of the plain computations they replace.

Code that runs every control period writes products ``a.dot(b)`` (half the dispatch of the
matmul ufunc on small matrices); a run's trace depends on every last bit, so the shapes used
are checked against ``@`` here. The IK step itself is compiled (tests/robot/test_ik_kernel.py).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.errors import InputError
from sas.robot.ik import IKSettings


@settings(max_examples=40)
@given(seed=st.integers(0, 2**32 - 1), rows=st.sampled_from([3, 6, 9, 12, 13, 14]))
def test_dot_is_matmul_bit_for_bit_on_the_shapes_used(seed: int, rows: int) -> None:
    """``a.dot(b)`` stands for ``a @ b`` in the controller and the tasks: the same numbers for
    stacked Jacobians and their transposes, inverses (transposed views), vectors and 3x3
    rotations (Pinocchio hands those out in Fortran order)."""
    rng = np.random.default_rng(seed)
    jacobian = rng.normal(size=(rows, 16))
    inverse = rng.normal(size=(rows, 16)).T  # a transposed view, as solve's result is used
    square = rng.normal(size=(16, 16))
    error, velocity = rng.normal(size=rows), rng.normal(size=16)
    rotation = np.asfortranarray(pin.exp3(rng.normal(size=3)))
    other, offset = pin.exp3(rng.normal(size=3)), rng.normal(size=3)
    pairs = [
        (jacobian, jacobian.T),
        (inverse, jacobian),
        (inverse, error),
        (square, velocity),
        (error, jacobian),
        (velocity, velocity),
        (rotation, offset),
        (rotation.T, other),
        (other, rotation.T),
        (rotation, other),
    ]
    for a, b in pairs:
        assert np.array_equal(a.dot(b), a @ b), (a.shape, b.shape)


@pytest.mark.parametrize("damping", [0.0, -0.02, float("nan")])
def test_the_damping_that_keeps_the_systems_regular_must_be_positive(damping: float) -> None:
    """The compiled step's Cholesky solves need a positive damping to be regular at a singular
    posture: a damping that would let a singular system through is refused up front."""
    with pytest.raises(InputError, match="damping must be positive"):
        IKSettings(damping=damping)

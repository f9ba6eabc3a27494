"""The exact discretisation: matrix exponential and the FFT response against plain recursion."""

from __future__ import annotations

from unittest.mock import patch

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st
from primitive_demos import curved_demo

from sas.primitives import DMP
from sas.primitives import dmp as dmp_module
from sas.primitives.discretise import (
    ResponseKernel,
    _kept_kernel,
    discretise,
    expm,
    forced_response,
    free_response,
    response_kernel,
    shared_response_kernel,
)


@settings(max_examples=100)
@given(seed=st.integers(0, 2**32 - 1), scale=st.floats(1e-3, 30.0))
def test_expm_matches_scipy(seed: int, scale: float) -> None:
    matrix = np.random.default_rng(seed).normal(size=(4, 4)) * scale / 4.0
    np.testing.assert_allclose(
        expm(matrix[None])[0], scipy.linalg.expm(matrix), rtol=1e-10, atol=1e-12
    )


@settings(max_examples=100)
@given(
    seed=st.integers(0, 2**32 - 1),
    count=st.integers(1, 300),
    stiffness=st.floats(1.0, 1000.0),
    damping=st.floats(0.5, 100.0),
    step=st.floats(1e-4, 0.05),
)
def test_vectorised_response_equals_the_step_recursion(
    seed: int, count: int, stiffness: float, damping: float, step: float
) -> None:
    rng = np.random.default_rng(seed)
    discretisation = discretise(np.array([stiffness]), np.array([damping]), step)
    inputs = rng.normal(size=count)
    initial = rng.normal(size=(1, 2))
    kernel = response_kernel(discretisation, count)
    vectorised = (
        free_response(kernel, initial)[0] + forced_response(kernel, inputs[None, None])[0, 0]
    )
    state = initial.copy()
    for index in range(1, count):
        state = discretisation.step(state, inputs[index - 1 : index], inputs[index : index + 1])
        np.testing.assert_allclose(vectorised[:, index], state[0], rtol=1e-9, atol=1e-9)


def test_the_hold_is_exact_for_a_ramp_input() -> None:
    """x'' = −K x − D x' + b with b linear: one big step equals many small ones."""
    stiffness, damping = np.array([40.0]), np.array([3.0])
    big = discretise(stiffness, damping, 0.2)
    small = discretise(stiffness, damping, 0.2 / 1000)
    start = np.array([[1.0, -0.5]])
    one = big.step(start, np.array([2.0]), np.array([5.0]))
    many = start
    ramp = np.linspace(2.0, 5.0, 1001)
    for index in range(1000):
        many = small.step(many, ramp[index : index + 1], ramp[index + 1 : index + 2])
    np.testing.assert_allclose(one, many, rtol=1e-10)


def test_a_kept_response_kernel_gives_the_rollout_a_fresh_one_gives() -> None:
    """Two DMPs with the same gains run over the same duration share one kept kernel (a NOA
    segment's position and orientation primitives), and their rollouts are bit for bit those
    worked out with a kernel made afresh; the kept kernel cannot be written to."""
    first = DMP.fit(*curved_demo(1, duration_s=1.5))
    second = DMP.fit(*curved_demo(2, duration_s=1.5))
    start, goal = np.array([0.1, -0.2, 0.3]), np.array([0.5, 0.1, -0.1])

    def rollouts() -> list[np.ndarray]:
        made = [dmp.rollout(start, goal, 0.01, horizon_s=2.5) for dmp in (first, second)]
        return [array for r in made for array in (r.positions, r.velocities)]

    with patch.object(dmp_module, "shared_response_kernel", _fresh_kernel):
        fresh = rollouts()
    _kept_kernel.cache_clear()
    kept = rollouts()
    assert _kept_kernel.cache_info().hits == 1 and _kept_kernel.cache_info().misses == 1
    assert all(a.tobytes() == b.tobytes() for a, b in zip(fresh, kept, strict=True))
    shared = shared_response_kernel(first.stiffness, first.damping, 0.005, 11)
    with pytest.raises(ValueError, match="read-only"):
        shared.powers[0, 0, 0, 0] = 1.0


def _fresh_kernel(
    stiffness: np.ndarray, damping: np.ndarray, step: float, count: int
) -> ResponseKernel:
    return response_kernel(discretise(stiffness, damping, step), count)

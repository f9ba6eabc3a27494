"""The DMP of Eq. (2): convergence, reproduction, goal changes, temporal scaling, integration."""

from __future__ import annotations

from unittest.mock import patch

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from primitive_demos import curved_demo, seeds

from sas.errors import InputError
from sas.primitives import DMP
from sas.primitives import dmp as dmp_module
from sas.primitives.basis import GaussianBasis
from sas.primitives.phase import CanonicalSystem


def _slowest_rate(dmp: DMP) -> float:
    """The slowest decay rate (normalised time) of the spring-damper and of the phase."""
    discriminant = dmp.damping**2 - 4.0 * dmp.stiffness
    real = np.where(
        discriminant > 0.0, (dmp.damping - np.sqrt(np.maximum(discriminant, 0.0))) / 2.0,
        dmp.damping / 2.0,
    )  # fmt: skip
    return float(min(real.min(), dmp.canonical.gamma))


@settings(max_examples=200)
@given(
    seed=seeds,
    dims=st.integers(1, 3),
    stiffness=st.floats(10.0, 1000.0),
    damping_ratio=st.floats(0.5, 2.0),
    duration_s=st.floats(0.3, 5.0),
    start=st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3),
    goal=st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3),
)
def test_every_rollout_converges_to_its_goal_and_stays_bounded(
    seed: int,
    dims: int,
    stiffness: float,
    damping_ratio: float,
    duration_s: float,
    start: list[float],
    goal: list[float],
) -> None:
    times, positions = curved_demo(seed, dims=dims, samples=120, duration_s=duration_s)
    dmp = DMP.fit(
        times, positions, stiffness=stiffness, damping=damping_ratio * 2.0 * np.sqrt(stiffness)
    )
    origin, target = np.array(start[:dims]), np.array(goal[:dims])
    horizon = duration_s * (1.0 + 25.0 / _slowest_rate(dmp))
    trajectory = dmp.rollout(origin, target, duration_s / 100.0, horizon_s=horizon)
    assert np.all(np.isfinite(trajectory.positions))
    assert np.linalg.norm(trajectory.positions[-1] - target) < 1e-3
    demo_extent = np.ptp(positions, axis=0).max()
    bound = 3.0 * (np.linalg.norm(target - origin) + demo_extent) + 0.05
    assert np.max(np.linalg.norm(trajectory.positions - target, axis=1)) < bound


@settings(max_examples=100)
@given(seed=seeds, jitter=st.floats(0.0, 0.8))
def test_fit_then_rollout_reproduces_the_demonstration(seed: int, jitter: float) -> None:
    """Within 0.1 mm RMSE on clean curved reaches even with jittered (non-uniform) time stamps."""
    times, positions = curved_demo(seed, samples=300, jitter=jitter)
    dmp = DMP.fit(times, positions)
    trajectory = dmp.rollout(dmp.start, dmp.goal, times[-1] / 1000.0)
    reproduced = np.stack(
        [np.interp(times, trajectory.times_s, trajectory.positions[:, j]) for j in range(3)], 1
    )
    rmse = np.sqrt(np.mean(np.sum((reproduced - positions) ** 2, axis=1)))
    assert rmse < 1e-4


def test_noisy_demonstration_is_reproduced_within_its_noise() -> None:
    times, clean = curved_demo(7, samples=300)
    _, noisy = curved_demo(7, samples=300, noise_m=1e-3)
    dmp = DMP.fit(times, noisy)
    trajectory = dmp.rollout(dmp.start, dmp.goal, times[1])
    rmse = np.sqrt(np.mean(np.sum((trajectory.positions - clean) ** 2, axis=1)))
    assert rmse < 1e-3


@settings(max_examples=100)
@given(
    seed=seeds,
    switch=st.floats(0.05, 0.95),
    shift=st.lists(st.floats(-0.3, 0.3), min_size=3, max_size=3),
)
def test_changing_the_goal_mid_run_converges_to_the_new_goal(
    seed: int, switch: float, shift: list[float]
) -> None:
    times, positions = curved_demo(seed, samples=100)
    dmp = DMP.fit(times, positions)
    dt = dmp.duration_s / 100.0
    state = dmp.initial_state(dmp.start, dmp.goal)
    new_goal = dmp.goal + np.array(shift)
    for index in range(400):
        if index == round(switch * 100):
            state = state.with_goal(new_goal)
        state = dmp.step(state, dt)
    assert np.linalg.norm(state.position - new_goal) < 1e-3
    assert np.linalg.norm(state.velocity) < 1e-2


@settings(max_examples=50)
@given(seed=seeds, scale=st.floats(0.25, 4.0))
def test_temporal_scaling_scales_the_duration_not_the_path(seed: int, scale: float) -> None:
    times, positions = curved_demo(seed, samples=100)
    dmp = DMP.fit(times, positions)
    normal = dmp.rollout(dmp.start, dmp.goal, dmp.duration_s / 200.0)
    scaled = dmp.rollout(
        dmp.start, dmp.goal, scale * dmp.duration_s / 200.0, duration_s=scale * dmp.duration_s
    )
    assert scaled.times_s[-1] == pytest.approx(scale * normal.times_s[-1])
    np.testing.assert_allclose(scaled.positions, normal.positions, atol=1e-9)
    np.testing.assert_allclose(scaled.velocities * scale, normal.velocities, atol=1e-7)


@settings(max_examples=40)
@given(seed=seeds, dims=st.integers(1, 3), samples=st.integers(10, 300))
def test_vectorised_rollout_agrees_with_repeated_steps(seed: int, dims: int, samples: int) -> None:
    times, positions = curved_demo(seed, dims=dims, samples=max(samples, 10))
    dmp = DMP.fit(times, positions, stiffness=np.linspace(50.0, 300.0, dims))
    dt = dmp.duration_s / 150.0
    trajectory = dmp.rollout(dmp.start, dmp.goal + 0.1, dt, horizon_s=1.5 * dmp.duration_s)
    state = dmp.initial_state(dmp.start, dmp.goal + 0.1)
    for index in range(1, trajectory.times_s.shape[0]):
        state = dmp.step(state, dt)
        np.testing.assert_allclose(state.position, trajectory.positions[index], atol=1e-10)
        np.testing.assert_allclose(state.velocity, trajectory.velocities[index], atol=1e-8)


def _fine_step_error(dmp: DMP, steps: int) -> float:
    """Largest distance between a rollout of ``steps`` steps and one with 64× smaller steps."""
    dt = dmp.duration_s / steps
    coarse = dmp.rollout(dmp.start, dmp.goal, dt)
    fine = dmp.rollout(dmp.start, dmp.goal, dt / 64.0)
    return float(np.abs(fine.positions[::64][: coarse.positions.shape[0]] - coarse.positions).max())


@settings(max_examples=50)
@given(seed=seeds, steps=st.integers(5, 400))
def test_integration_matches_a_fine_step_reference(seed: int, steps: int) -> None:
    """A coarse rollout lies on the curve of one with 64× smaller steps: coarse steps are split
    into substeps of at most 1/500 of the duration, where the second-order input hold
    is within 1e-4 of the extent (measured over 150 demos: median 4e-6, worst 4e-5)."""
    times, positions = curved_demo(seed, samples=200)
    dmp = DMP.fit(times, positions)
    extent = float(np.ptp(positions, axis=0).max())
    assert _fine_step_error(dmp, steps) < 1e-4 * extent


def test_integration_error_is_second_order_in_the_step() -> None:
    """Halving the step (beyond the substep size) quarters the error; an off-by-one phase in
    the forcing term would make it first order (halve it)."""
    times, positions = curved_demo(2, samples=200)
    dmp = DMP.fit(times, positions)
    ratio = _fine_step_error(dmp, 1000) / _fine_step_error(dmp, 2000)
    assert 3.6 < ratio < 4.4


def test_velocities_are_the_derivative_of_positions() -> None:
    times, positions = curved_demo(3, samples=200)
    dmp = DMP.fit(times, positions)
    trajectory = dmp.rollout(dmp.start, dmp.goal, 1e-4)
    numeric = np.gradient(trajectory.positions, trajectory.times_s, axis=0)
    np.testing.assert_allclose(trajectory.velocities[1:-1], numeric[1:-1], atol=1e-4)


def test_a_new_start_and_goal_start_at_rest_and_arrive() -> None:
    times, positions = curved_demo(11, samples=200)
    dmp = DMP.fit(times, positions)
    trajectory = dmp.rollout(dmp.start + 0.2, dmp.goal - 0.3, 0.005, horizon_s=3 * dmp.duration_s)
    np.testing.assert_allclose(trajectory.positions[0], dmp.start + 0.2)
    np.testing.assert_allclose(trajectory.velocities[0], 0.0, atol=1e-12)
    assert np.linalg.norm(trajectory.positions[-1] - (dmp.goal - 0.3)) < 1e-3


@pytest.mark.parametrize(
    ("times", "positions", "message"),
    [
        (np.arange(5.0), np.zeros((5, 2)), "at least 10"),
        (np.arange(12.0), np.zeros((11, 2)), "shape"),
        (np.r_[np.arange(11.0), 5.0], np.zeros((12, 2)), "strictly increase"),
        (np.arange(12.0), np.r_[np.zeros((11, 2)), [[np.nan, 0.0]]], "not finite at row 11"),
        (np.r_[np.arange(11.0), np.inf], np.zeros((12, 2)), "times are not finite"),
    ],
)
def test_bad_demonstrations_are_rejected_with_the_reason(
    times: np.ndarray, positions: np.ndarray, message: str
) -> None:
    with pytest.raises(InputError, match=message):
        DMP.fit(times, positions)


def test_bad_gains_and_steps_are_rejected() -> None:
    times, positions = curved_demo(1, samples=50)
    with pytest.raises(InputError, match="stiffness"):
        DMP.fit(times, positions, stiffness=-1.0)
    dmp = DMP.fit(times, positions)
    with pytest.raises(InputError, match="time step"):
        dmp.rollout(dmp.start, dmp.goal, 0.0)
    with pytest.raises(InputError, match="goal must have shape"):
        dmp.rollout(dmp.start, dmp.goal[:2], 0.01)


def test_a_new_goal_of_the_wrong_shape_is_rejected() -> None:
    times, positions = curved_demo(1, samples=50)
    dmp = DMP.fit(times, positions)
    state = dmp.initial_state(dmp.start, dmp.goal)
    with pytest.raises(InputError, match="new goal has shape"):
        state.with_goal([0.0, 1.0])


def test_a_moving_start_gives_the_same_motion_in_rollout_and_steps() -> None:
    times, positions = curved_demo(12, samples=100)
    dmp = DMP.fit(times, positions)
    velocity = np.array([0.3, -0.2, 0.1])
    trajectory = dmp.rollout(dmp.start, dmp.goal, 0.01, start_velocity=velocity)
    np.testing.assert_allclose(trajectory.velocities[0], velocity, atol=1e-12)
    state = dmp.initial_state(dmp.start, dmp.goal, velocity=velocity)
    for _ in range(1, trajectory.times_s.shape[0]):
        state = dmp.step(state, 0.01)
    np.testing.assert_allclose(state.position, trajectory.positions[-1], atol=1e-10)


def test_kept_phase_features_give_the_rollout_fresh_ones_give() -> None:
    """Two DMPs with the default basis run over the same duration share their phase and basis
    features (kept read-only), and their rollouts are bit for bit those with the features
    worked out afresh by forcing()'s basis."""
    first = DMP.fit(*curved_demo(4, duration_s=1.2))
    second = DMP.fit(*curved_demo(5, duration_s=1.2))
    start, goal = np.array([0.2, 0.0, -0.1]), np.array([-0.3, 0.4, 0.2])

    def fresh(
        basis: GaussianBasis, canonical: CanonicalSystem, step: float, count: int
    ) -> tuple[np.ndarray, np.ndarray]:
        phase = canonical.phase(np.arange(count) * step)
        return phase, basis.features(phase)

    def rollouts() -> list[bytes]:
        made = [dmp.rollout(start, goal, 0.01, horizon_s=2.0) for dmp in (first, second)]
        return [array.tobytes() for r in made for array in (r.positions, r.velocities)]

    with patch.object(dmp_module, "_phase_features", fresh):
        expected = rollouts()
    dmp_module._kept_phase_features.cache_clear()
    assert rollouts() == expected
    info = dmp_module._kept_phase_features.cache_info()
    assert (info.hits, info.misses) == (1, 1)
    phase, features = dmp_module._phase_features(first.basis, first.canonical, 0.004, 21)
    with pytest.raises(ValueError, match="read-only"):
        features[0, 0] = 1.0
    assert not phase.flags.writeable

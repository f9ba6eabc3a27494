"""LinearDS: positive definite gains, global convergence under the speed limit, a smooth start,
the demonstrated duration, and its reproduction error."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from primitive_demos import curved_demo, min_jerk, seeds

from sas.errors import InputError
from sas.primitives import LinearDS

points3 = st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3)


@settings(max_examples=300)
@given(seed=seeds, dims=st.integers(1, 3), noise=st.floats(0.0, 1e-2), jitter=st.floats(0.0, 0.8))
def test_fitted_gains_are_symmetric_positive_definite(
    seed: int, dims: int, noise: float, jitter: float
) -> None:
    times, positions = curved_demo(seed, dims=dims, samples=80, noise_m=noise, jitter=jitter)
    model = LinearDS.fit(times, positions)
    np.testing.assert_array_equal(model.gain, model.gain.T)
    assert np.linalg.eigvalsh(model.gain).min() > 0.0


@settings(max_examples=60)
@given(
    seed=seeds,
    start=points3,
    goal=points3,
    speed_factor=st.floats(0.1, 3.0),
    duration_scale=st.floats(0.3, 3.0),
)
def test_every_rollout_converges_to_its_goal_and_respects_the_speed_limit(
    seed: int, start: list[float], goal: list[float], speed_factor: float, duration_scale: float
) -> None:
    times, positions = curved_demo(seed, samples=80, duration_s=1.0)
    model = LinearDS.fit(times, positions, max_speed=speed_factor)
    origin, target = np.array(start), np.array(goal)
    duration = duration_scale * model.duration_s
    slowest = float(np.linalg.eigvalsh(model.gain).min())
    horizon = duration + np.linalg.norm(target - origin) / model.max_speed + 20.0 / slowest
    trajectory = model.rollout(origin, target, 0.01, duration_s=duration, horizon_s=horizon)
    distances = np.linalg.norm(trajectory.positions - target, axis=1)
    assert distances[-1] < 1e-3
    assert distances.max() <= np.linalg.norm(origin - target) + 1e-9
    steps = np.linalg.norm(np.diff(trajectory.positions, axis=0), axis=1)
    assert steps.max() <= model.max_speed * 0.01 * (1 + 1e-9)
    assert np.linalg.norm(trajectory.velocities, axis=1).max() <= model.max_speed * (1 + 1e-9)


@settings(max_examples=60)
@given(
    seed=seeds,
    gains=st.lists(st.floats(0.5, 50.0), min_size=3, max_size=3),
    start=points3,
    goal=points3,
)
def test_any_positive_definite_gain_converges(
    seed: int, gains: list[float], start: list[float], goal: list[float]
) -> None:
    """A random A = Q diag(λ) Qᵀ (not fitted) still reaches every goal and never overshoots."""
    axes, _ = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    gain = (axes * np.array(gains)) @ axes.T
    model = LinearDS(0.5 * (gain + gain.T), 2.0, 1.0, np.zeros(3), np.ones(3))
    origin, target = np.array(start), np.array(goal)
    horizon = 1.0 + np.linalg.norm(target - origin) / 2.0 + 16.0 / min(gains)
    trajectory = model.rollout(origin, target, 0.01, horizon_s=horizon)
    distances = np.linalg.norm(trajectory.positions - target, axis=1)
    assert distances[-1] < 1e-3
    assert distances.max() <= np.linalg.norm(origin - target) + 1e-9


@settings(max_examples=30)
@given(seed=seeds, start=points3)
def test_after_the_duration_the_distance_to_the_goal_never_grows(
    seed: int, start: list[float]
) -> None:
    """The Lyapunov argument of the docstring, on the discrete system: |p − g| decreases."""
    times, positions = curved_demo(seed, samples=80, duration_s=1.0)
    model = LinearDS.fit(times, positions, max_speed=0.5)
    state = model.initial_state(np.array(start), model.goal)
    state = type(state)(state.position, state.velocity, 1.0, state.start, state.goal, 1.0)
    previous = np.inf
    for _ in range(300):
        state = model.step(state, 0.01)
        distance = float(np.linalg.norm(state.position - model.goal))
        assert distance <= previous
        previous = distance


def test_motion_starts_smoothly_and_arrives_after_the_demonstrated_duration() -> None:
    times = np.linspace(0.0, 2.0, 201)
    start, goal = np.array([0.1, 0.2, 0.3]), np.array([0.5, -0.1, 0.4])
    positions = start + np.outer(min_jerk(times / 2.0), goal - start)
    model = LinearDS.fit(times, positions)
    trajectory = model.rollout(start, goal, 0.01, horizon_s=3.0)
    speeds = np.linalg.norm(trajectory.velocities, axis=1)
    assert speeds[0] == 0.0
    assert speeds[1] < 0.01 * speeds.max()
    peak_time = trajectory.times_s[np.argmax(speeds)]
    assert 0.8 < peak_time < 1.2
    arrival = trajectory.times_s[
        np.argmax(np.linalg.norm(trajectory.positions - goal, axis=1) < 1e-3)
    ]
    assert 1.8 < arrival <= 2.0 + 1e-9


def test_reproduction_error_of_a_noisy_min_jerk_reach_is_below_its_noise() -> None:
    """The path is the straight min-jerk line: a noisy (1 mm) human-like reach is reproduced
    within 1 mm RMSE (the stated LinearDS reproduction error on straight reaches)."""
    rng = np.random.default_rng(5)
    times = np.sort(rng.uniform(0.0, 1.2, 150))
    times[0], times[-1] = 0.0, 1.2
    start, goal = np.array([0.3, -0.2, 0.1]), np.array([0.1, 0.25, 0.35])
    clean = start + np.outer(min_jerk(times / 1.2), goal - start)
    model = LinearDS.fit(times, clean + rng.normal(0.0, 1e-3, clean.shape))
    trajectory = model.rollout(clean[0], clean[-1], 0.001)
    reproduced = np.stack(
        [np.interp(times, trajectory.times_s, trajectory.positions[:, j]) for j in range(3)], 1
    )
    assert np.sqrt(np.mean(np.sum((reproduced - clean) ** 2, axis=1))) < 1e-3


@settings(max_examples=40)
@given(seed=seeds, switch=st.floats(0.0, 1.5), goal=points3)
def test_changing_the_goal_mid_run_converges(seed: int, switch: float, goal: list[float]) -> None:
    times, positions = curved_demo(seed, samples=80, duration_s=1.0)
    model = LinearDS.fit(times, positions)
    state = model.initial_state(model.start, model.goal)
    target = np.array(goal)
    slowest = float(np.linalg.eigvalsh(model.gain).min())
    total = 1.5 + np.linalg.norm(target - model.start) / model.max_speed + 20.0 / slowest
    for index in range(int(total / 0.01)):
        if index == round(switch / 0.01):
            state = state.with_goal(target)
        state = model.step(state, 0.01)
    assert np.linalg.norm(state.position - target) < 1e-3


@settings(max_examples=30)
@given(seed=seeds, scale=st.floats(0.3, 3.0))
def test_temporal_scaling_scales_the_duration(seed: int, scale: float) -> None:
    times, positions = curved_demo(seed, samples=80, duration_s=1.0)
    model = LinearDS.fit(times, positions, max_speed=100.0)
    normal = model.rollout(model.start, model.goal, 0.01)
    scaled = model.rollout(model.start, model.goal, 0.01 * scale, duration_s=scale)
    np.testing.assert_allclose(scaled.positions, normal.positions, atol=1e-4)


@settings(max_examples=30)
@given(seed=seeds, goal=points3)
def test_rollout_agrees_with_repeated_steps(seed: int, goal: list[float]) -> None:
    times, positions = curved_demo(seed, samples=80, duration_s=1.0)
    model = LinearDS.fit(times, positions)
    trajectory = model.rollout(model.start, np.array(goal), 0.02, horizon_s=2.0)
    state = model.initial_state(model.start, np.array(goal))
    for index in range(1, trajectory.times_s.shape[0]):
        state = model.step(state, 0.02)
        np.testing.assert_array_equal(state.position, trajectory.positions[index])
        np.testing.assert_array_equal(state.velocity, trajectory.velocities[index])


def test_the_batched_attractors_are_those_of_each_time() -> None:
    """The rollout's attractors, worked out for all times at once, are bit for bit those of
    :meth:`LinearDS.attractor` at each time (Python floats, ``**`` by ``pow``), over times
    before, across and after the duration (where x * x and pow(x, 2) can differ)."""
    times, positions = curved_demo(3, samples=80, duration_s=1.3)
    model = LinearDS.fit(times, positions)
    state = model.initial_state(model.start, model.goal + 0.05)
    clock = [0.000317 * k for k in range(5000)]  # to 1.6 s: nine where the two squares differ
    batched = model._attractors(state, clock)
    for time_s, row in zip(clock, batched, strict=True):
        assert model.attractor(state, time_s).tobytes() == row.tobytes()


def test_a_gain_that_is_not_positive_definite_is_rejected() -> None:
    with pytest.raises(InputError, match="positive definite"):
        LinearDS(np.diag([1.0, -1.0]), 1.0, 1.0, np.zeros(2), np.ones(2))
    with pytest.raises(InputError, match="speed limit"):
        LinearDS(np.eye(2), 0.0, 1.0, np.zeros(2), np.ones(2))


def test_a_demonstration_that_does_not_move_needs_an_explicit_speed_limit() -> None:
    times, still = np.linspace(0.0, 1.0, 20), np.ones((20, 3))
    with pytest.raises(InputError, match="does not move"):
        LinearDS.fit(times, still)
    model = LinearDS.fit(times, still, max_speed=0.5)
    assert np.linalg.eigvalsh(model.gain).min() > 0.0
    trajectory = model.rollout(model.start, model.goal + 0.1, 0.01, horizon_s=5.0)
    assert np.linalg.norm(trajectory.positions[-1] - (model.goal + 0.1)) < 1e-3

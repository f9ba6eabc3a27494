"""Each attentional term moves emphasis e = μ/λ the right way (paper Sec. II-B)."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sas.attention import AttentionConfig, emphasis, magnitude, period_s, stimulus
from sas.attention.stimulus import distances_m
from sas.errors import InputError
from sas.executive import ExecutiveConfig

CONFIG = AttentionConfig()
distance = st.floats(0.0, 5.0, allow_nan=False)
positive = st.floats(0.01, 100.0, allow_nan=False)


@given(distance, distance)
def test_stimulus_is_in_unit_interval_and_falls_with_distance(d1: float, d2: float) -> None:
    near, far = sorted((d1, d2))
    s_near, s_far = stimulus(np.array([near, far]), CONFIG.distance_scale_m)
    assert 0.0 < s_far <= s_near <= 1.0
    if far - near > 1e-6:
        assert s_far < s_near


def test_stimulus_is_one_at_the_target() -> None:
    assert stimulus(np.array([0.0]), 0.25)[0] == 1.0


@given(st.floats(0.0, 1.0), st.floats(0.0, 1.0), st.booleans())
def test_period_is_positive_bounded_and_shrinks_with_stimulus(
    a: float, b: float, running: bool
) -> None:
    low, high = sorted((a, b))
    flags = np.array([running, running])
    p_low, p_high = period_s(np.array([low, high]), flags, CONFIG)
    factor = CONFIG.running_factor if running else 1.0
    assert CONFIG.period_min_s * factor <= p_high <= p_low <= CONFIG.period_max_s * factor
    assert p_high > 0


@given(st.floats(0.0, 1.0))
def test_running_shortens_the_period(sigma: float) -> None:
    waiting, running = period_s(np.array([sigma, sigma]), np.array([False, True]), CONFIG)
    assert running < waiting


@given(positive, positive, st.floats(1.01, 10.0), st.integers(0, 3), st.booleans())
def test_magnitude_grows_with_parent_weight_cue_awaited_depth_and_engagement(
    parent: float, weight: float, factor: float, depth: int, engaged: bool
) -> None:
    base = magnitude(parent, weight, 1.0, depth, engaged, CONFIG)
    assert magnitude(parent * factor, weight, 1.0, depth, engaged, CONFIG) > base
    assert magnitude(parent, weight * factor, 1.0, depth, engaged, CONFIG) > base
    assert magnitude(parent, weight, factor, depth, engaged, CONFIG) > base
    assert magnitude(parent, weight, 1.0, depth + 1, engaged, CONFIG) > base
    assert magnitude(parent, weight, 1.0, depth, True, CONFIG) > magnitude(
        parent, weight, 1.0, depth, False, CONFIG
    )


@given(positive, st.integers(0, 3))
def test_an_awaited_gain_of_one_turns_the_awaited_cue_off(parent: float, depth: int) -> None:
    off = AttentionConfig(awaited_gain=1.0)
    assert magnitude(parent, 1.0, 1.0, depth, False, off) == magnitude(
        parent, 1.0, 1.0, 0, False, off
    )


@given(positive, positive, st.floats(1.01, 10.0))
def test_emphasis_rises_with_magnitude_and_falls_with_period(
    mu: float, lam: float, factor: float
) -> None:
    e = emphasis(np.array([mu]), np.array([lam]))[0]
    assert e == pytest.approx(mu / lam)
    assert emphasis(np.array([mu * factor]), np.array([lam]))[0] > e
    assert emphasis(np.array([mu]), np.array([lam * factor]))[0] < e


@given(distance, distance)
def test_closer_target_gives_higher_emphasis_end_to_end(d1: float, d2: float) -> None:
    near, far = sorted((d1, d2))
    sigma = stimulus(np.array([near, far]), CONFIG.distance_scale_m)
    lam = period_s(sigma, np.array([False, False]), CONFIG)
    e_near, e_far = emphasis(np.ones(2), lam)
    assert e_near >= e_far


def test_distances_of_rows() -> None:
    a = np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]])
    b = np.array([[3.0, 4.0, 0.0], [1.0, 1.0, 1.0]])
    assert distances_m(a, b).tolist() == [5.0, 0.0]


coordinate = st.floats(-3.0, 3.0, allow_nan=False)
point = st.tuples(coordinate, coordinate, coordinate)


@given(st.lists(st.tuples(point, point, st.booleans(), positive), min_size=1, max_size=20))
def test_the_array_terms_are_the_plain_formulas_float_for_float(
    rows: list[tuple[tuple[float, float, float], tuple[float, float, float], bool, float]],
) -> None:
    """σ, λ and e over arrays equal the formulas of the paper worked out one float at a time
    (the squares summed x, z, y), to the last bit: a cycle replays exactly on any machine."""
    hands = np.array([hand for hand, _, _, _ in rows])
    targets = np.array([target for _, target, _, _ in rows])
    running = np.array([flag for _, _, flag, _ in rows])
    magnitudes = np.array([mu for _, _, _, mu in rows])
    d = distances_m(hands, targets)
    sigma = stimulus(d, CONFIG.distance_scale_m)
    lam = period_s(sigma, running, CONFIG)
    e = emphasis(magnitudes, lam)
    span = CONFIG.period_max_s - CONFIG.period_min_s
    for i, (hand, target, flag, mu) in enumerate(rows):
        dx, dy, dz = (h - t for h, t in zip(hand, target, strict=True))
        plain_d = math.sqrt((dx * dx + dz * dz) + dy * dy)
        plain_sigma = math.exp(-plain_d / CONFIG.distance_scale_m)
        assert d[i] == plain_d
        assert sigma[i] == np.exp(-np.float64(plain_d) / CONFIG.distance_scale_m)
        assert math.isclose(sigma[i], plain_sigma, rel_tol=1e-15)
        plain_lam = CONFIG.period_min_s + span * (1.0 - sigma[i])
        if flag:
            plain_lam *= CONFIG.running_factor
        assert lam[i] == plain_lam
        assert e[i] == mu / plain_lam


def test_weights_by_task_then_functor() -> None:
    config = AttentionConfig(weights=(("add", 2.0), ("add(left,tomato)", 3.0)))
    assert config.weight("add(left,tomato)", "add") == 3.0
    assert config.weight("add(left,oil)", "add") == 2.0
    assert config.weight("subtask(left,take,oil)", "subtask") == 1.0


def test_config_round_trip_and_validation() -> None:
    config = AttentionConfig(distance_scale_m=0.5, weights=(("add", 2.0),))
    assert AttentionConfig.from_data(config.to_data()) == config
    for bad, field_name in (
        ({"distance_scale_m": 0.0}, "distance_scale_m"),
        ({"distance_scale_m": float("nan")}, "distance_scale_m"),
        ({"period_min_s": 0.0}, "period_min_s"),
        ({"period_min_s": 2.0, "period_max_s": 1.0}, "period_max_s"),
        ({"running_factor": 0.0}, "running_factor"),
        ({"engaged_gain": -1.0}, "engaged_gain"),
        ({"awaited_gain": 0.0}, "awaited_gain"),
        ({"root_magnitude": 0.0}, "root_magnitude"),
        ({"weights": (("add", 0.0),)}, "weights['add']"),
    ):
        with pytest.raises(InputError, match=re.escape(f"AttentionConfig.{field_name} ")):
            AttentionConfig(**bad)  # type: ignore[arg-type]


def test_executive_config_names_the_bad_field() -> None:
    for bad, field_name in (
        ({"rate_hz": 0.0}, "rate_hz"),
        ({"rate_hz": float("nan")}, "rate_hz"),
        ({"max_attempts": 0}, "max_attempts"),
        ({"max_restarts": -1}, "max_restarts"),
        ({"preemption_margin": 0.5}, "preemption_margin"),
    ):
        with pytest.raises(InputError, match=re.escape(f"ExecutiveConfig.{field_name} ")):
            ExecutiveConfig(**bad)  # type: ignore[arg-type]

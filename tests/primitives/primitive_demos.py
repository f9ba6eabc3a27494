"""Synthetic demonstrations for the primitive tests: smooth, seeded, optionally noisy."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from sas.arrays import FloatArray


def min_jerk(fraction: FloatArray) -> FloatArray:
    """σ(x) = 10x³ − 15x⁴ + 6x⁵ on [0, 1]."""
    clipped = np.clip(fraction, 0.0, 1.0)
    return clipped**3 * (10.0 - 15.0 * clipped + 6.0 * clipped**2)


def curved_demo(
    seed: int,
    dims: int = 3,
    samples: int = 200,
    duration_s: float = 1.5,
    noise_m: float = 0.0,
    jitter: float = 0.0,
) -> tuple[FloatArray, FloatArray]:
    """A min-jerk reach plus a few smooth bumps that vanish at both ends (a curved, human-like
    path), at rest at start and end; time stamps jittered by ``jitter`` × the mean step and
    positions noisy by ``noise_m``. Returns times shape (n,), positions shape (n, dims)."""
    rng = np.random.default_rng(seed)
    step = duration_s / (samples - 1)
    times = np.linspace(0.0, duration_s, samples)
    times[1:-1] += rng.uniform(-0.5, 0.5, samples - 2) * jitter * step
    fraction = times / duration_s
    start = rng.uniform(-0.5, 0.5, dims)
    goal = rng.uniform(-0.5, 0.5, dims)
    positions = start + np.outer(min_jerk(fraction), goal - start)
    window = (fraction * (1.0 - fraction)) ** 2 * 16.0
    for _ in range(3):
        centre, width = rng.uniform(0.2, 0.8), rng.uniform(0.1, 0.3)
        amplitude = rng.uniform(-0.1, 0.1, dims)
        positions += np.outer(window * np.exp(-(((fraction - centre) / width) ** 2)), amplitude)
    positions += rng.normal(0.0, noise_m, positions.shape)
    return times, positions


seeds = st.integers(min_value=0, max_value=2**32 - 1)

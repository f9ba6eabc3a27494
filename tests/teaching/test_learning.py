"""Each segment learned at once: NOA reproduces its segment, FOA converges without a jump."""

from __future__ import annotations

import numpy as np
import pytest

from sas.language.ast import PrimitiveKind
from sas.primitives import DMP, LinearDS
from sas.teaching.arm_manager import Boundary, Segment
from sas.teaching.learning import learn_segment

from .conftest import TaughtPizza


def _all_motions(taught: TaughtPizza):
    for outcome in taught.outcomes.values():
        yield from outcome.teaching.motions.values()


def test_every_noa_reproduces_its_segment_within_1_cm(taught_pizza: TaughtPizza) -> None:
    count = 0
    for motion in _all_motions(taught_pizza):
        if motion.segment.kind is not PrimitiveKind.NOA:
            continue
        assert isinstance(motion.position, DMP)
        times, positions = motion.reproduce(0.01)
        demo_times = motion.segment.times_s - motion.segment.times_s[0]
        replay = np.stack([np.interp(demo_times, times, positions[:, j]) for j in range(3)], 1)
        rmse = np.sqrt(np.mean(np.sum((replay - motion.segment.positions_m) ** 2, axis=1)))
        assert rmse < 0.01
        count += 1
    assert count == 24


def test_every_foa_converges_within_20_percent_and_starts_smoothly(
    taught_pizza: TaughtPizza,
) -> None:
    count = 0
    for motion in _all_motions(taught_pizza):
        segment = motion.segment
        if segment.kind is not PrimitiveKind.FOA:
            continue
        assert isinstance(motion.position, LinearDS)
        start = segment.start_position_m - motion.origin_m
        goal = segment.goal_position_m - motion.origin_m
        dt = 0.01
        rollout = motion.position.rollout(start, goal, dt, horizon_s=1.2 * segment.duration_s)
        assert np.linalg.norm(rollout.positions[-1] - goal) < 1e-3
        speeds = np.linalg.norm(rollout.velocities, axis=1)
        # Starts at rest and picks up speed smoothly: no step in velocity.
        assert speeds[0] == 0.0
        assert np.max(np.abs(np.diff(speeds))) < 0.05 * max(speeds.max(), 1e-9) + 1e-4
        count += 1
    assert count == 32


def test_noa_primitives_live_in_the_target_frame(taught_pizza: TaughtPizza) -> None:
    for motion in _all_motions(taught_pizza):
        if motion.segment.target is not None:
            np.testing.assert_allclose(motion.origin_m, motion.segment.target_position_m)
            # The pizza did not move: its frame is where the scene put it.
            if motion.segment.target == "pizza":
                np.testing.assert_allclose(motion.origin_m, [0.45, 0.0, 0.755])


@pytest.mark.parametrize("count", [1, 2, 5])
def test_a_very_short_segment_is_still_learned(count: int) -> None:
    times = np.arange(count) * 0.01
    positions = np.linspace([0.3, 0.2, 0.9], [0.31, 0.2, 0.9], count)
    segment = Segment(
        "left", 0, PrimitiveKind.NOA, "cup", 0, count, times, positions,
        np.tile(np.eye(3), (count, 1, 1)), Boundary.ENTER, Boundary.COMMAND,
        np.array([0.3, 0.2, 0.85]),
    )  # fmt: skip
    motion = learn_segment(segment)
    assert motion.position.duration_s == pytest.approx(0.09)
    start, goal = positions[0] - motion.origin_m, positions[-1] - motion.origin_m
    rolled = motion.position.rollout(start, goal, 0.01, horizon_s=0.5)
    np.testing.assert_allclose(rolled.positions[-1], goal, atol=1e-3)

"""A FOA started much farther from its goal than taught is still short of the goal when the
settling second ends (it runs at its speed limit); it arrives later and succeeds instead of
holding its last sample until it times out. A segment that arrives in time is generated as
before, over the demonstrated duration plus the settling second."""

from __future__ import annotations

import numpy as np

from sas.execution.behaviours import MotionSettings, PrimitiveMotion
from sas.world.protocol import BehaviourStatus

from .plants import PERIOD_S, PointPlant, run_segment, take_spec, taught_reach

BOTTLE_M = np.array([0.45, -0.30, 0.84])
TAUGHT_START = np.array([-0.10, 0.0, 0.15])
TAUGHT_GOAL = np.array([-0.02, 0.0, 0.10])


def _run(start_local_m: np.ndarray) -> tuple[PrimitiveMotion, PointPlant, int]:
    """The taught reach of the oil bottle, from ``start_local_m`` (relative to the bottle)."""
    position, orientation = taught_reach(TAUGHT_START, TAUGHT_GOAL)
    plant = PointPlant(BOTTLE_M + start_local_m, BOTTLE_M)
    segment = PrimitiveMotion(take_spec("oil"), plant, position, orientation)  # type: ignore[arg-type]
    return segment, plant, run_segment(segment, 2000)


def test_a_far_start_still_short_after_the_settling_second_arrives_and_succeeds() -> None:
    position, _ = taught_reach(TAUGHT_START, TAUGHT_GOAL)
    settings = MotionSettings()
    start = TAUGHT_GOAL + np.array([-0.6, 0.0, 0.05])  # 60 cm off, the taught reach is 9 cm
    settled = position.rollout(
        start, TAUGHT_GOAL, PERIOD_S, horizon_s=position.duration_s + settings.settle_horizon_s
    ).positions[-1]
    assert np.linalg.norm(settled - TAUGHT_GOAL) > settings.goal_tolerance_m  # the case at hand
    segment, plant, ticks = _run(start)
    assert segment.status is BehaviourStatus.SUCCESS, segment.failure_reason
    assert np.linalg.norm(plant.hand[0] - (BOTTLE_M + TAUGHT_GOAL)) <= settings.goal_tolerance_m
    limit_ticks = round(
        (settings.timeout_factor * position.duration_s + settings.timeout_margin_s) / PERIOD_S
    )
    assert (position.duration_s + settings.settle_horizon_s) / PERIOD_S < ticks < limit_ticks


def test_a_segment_that_arrives_in_time_runs_its_usual_rollout() -> None:
    position, _ = taught_reach(TAUGHT_START, TAUGHT_GOAL)
    settings = MotionSettings()
    start = TAUGHT_START + np.array([0.05, 0.02, 0.0])
    segment, plant, _ = _run(start)
    assert segment.status is BehaviourStatus.SUCCESS
    expected = position.rollout(
        start, TAUGHT_GOAL, PERIOD_S, horizon_s=position.duration_s + settings.settle_horizon_s
    ).positions
    sent = np.array(plant.sent)
    assert len(sent) <= len(expected)
    np.testing.assert_allclose(sent - BOTTLE_M, expected[: len(sent)], atol=1e-12)

"""A segment whose target has fallen off the table fails at once and says so (issue #14: a cup
knocked to the floor by a slide was reported as "the IK does not reach" a point by the robot's
feet), while the same segment at the object standing on the table runs to its goal."""

from __future__ import annotations

import numpy as np

from sas.execution.behaviours import PrimitiveMotion
from sas.world.protocol import BehaviourStatus

from .plants import PointPlant, run_segment, take_spec, taught_reach

TAUGHT_START = np.array([-0.12, 0.0, 0.15])
TAUGHT_GOAL = np.array([-0.02, 0.0, 0.10])


def _reach_cup_at(cup_m: np.ndarray) -> tuple[PrimitiveMotion, int]:
    """The taught reach of the cup, started where it was taught to start, the cup at ``cup_m``."""
    position, orientation = taught_reach(TAUGHT_START, TAUGHT_GOAL)
    plant = PointPlant(cup_m + TAUGHT_START, cup_m)
    segment = PrimitiveMotion(take_spec("cup"), plant, position, orientation)  # type: ignore[arg-type]
    return segment, run_segment(segment, 2000)


def test_a_reach_at_a_cup_on_the_floor_fails_at_once_naming_the_fall() -> None:
    segment, ticks = _reach_cup_at(np.array([0.016, 0.229, 0.043]))  # the table top at 0.75 m
    assert segment.status is BehaviourStatus.FAILURE
    assert ticks == 0
    reason = segment.failure_reason or ""
    assert "cup: it has fallen off the table" in reason
    assert "0.71 m below the table top" in reason
    assert "IK" not in reason


def test_the_same_reach_at_the_cup_standing_on_the_table_succeeds() -> None:
    cup_m = np.array([0.40, 0.245, 0.795])
    segment, ticks = _reach_cup_at(cup_m)
    assert segment.status is BehaviourStatus.SUCCESS, segment.failure_reason
    assert ticks >= 100  # its demonstrated second

"""A segment turns its samples into the world's axes once, at its start (its frame's yaw stays
while the origin follows the object): every hand target it sends is, bit for bit, what the
segment frame makes of that sample when it is sent (``to_world``, ``rotation_to_world``)."""

from __future__ import annotations

import numpy as np
import pytest

from sas.execution.behaviours import PrimitiveMotion
from sas.language.ast import PrimitiveKind
from sas.world.protocol import BehaviourStatus

from .plants import PointPlant, run_segment, take_spec, taught_reach

BOTTLE_M = np.array([0.45, -0.30, 0.84])
TAUGHT_START = np.array([-0.10, 0.03, 0.15])
TAUGHT_GOAL = np.array([-0.02, 0.0, 0.10])


class TurningPlant(PointPlant):
    """The point plant approaching its object along ``heading_rad``; it keeps every rotation
    it was sent as well."""

    def __init__(self, heading_rad: float) -> None:
        super().__init__(BOTTLE_M + TAUGHT_START, BOTTLE_M)
        self.heading_rad = heading_rad
        self.rotations: list[np.ndarray] = []

    def approach_heading(self, arm: str, target: str, origin_m: np.ndarray) -> float | None:
        return self.heading_rad

    def set_hand_target(self, arm: str, position_m: np.ndarray, rotation: np.ndarray) -> None:
        super().set_hand_target(arm, position_m, rotation)
        self.rotations.append(self.hand[1])


@pytest.mark.parametrize("heading_rad", [0.4, -1.3, 2.9])
def test_every_target_sent_is_the_frame_turning_its_sample(heading_rad: float) -> None:
    turn = np.array([0.3, -0.5, 1.1])  # the hand turns on the way
    position, orientation = taught_reach(TAUGHT_START, TAUGHT_GOAL, turn)
    plant = TurningPlant(heading_rad)
    spec = take_spec("oil", PrimitiveKind.NOA)
    segment = PrimitiveMotion(spec, plant, position, orientation)  # type: ignore[arg-type]
    run_segment(segment, 400)
    assert segment.status is BehaviourStatus.SUCCESS, segment.failure_reason
    frame = segment.frame
    assert frame.yaw_rad != 0.0  # the frame does turn the samples
    last = len(segment._shaped_m) - 1
    for step, (sent_m, sent_rotation) in enumerate(zip(plant.sent, plant.rotations, strict=True)):
        index = min(step, last)
        assert np.array_equal(sent_m, frame.to_world(segment._shaped_m[index])), step
        assert np.array_equal(sent_rotation, frame.rotation_to_world(segment._rotations[index]))

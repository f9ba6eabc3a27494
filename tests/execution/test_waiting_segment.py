"""A segment the plant keeps out of the shared area holds its hand at its start, its clock
stopped, and then runs exactly as it would have (the wait is counted apart from the motion)."""

from __future__ import annotations

import numpy as np

from sas.execution.behaviours import PrimitiveMotion
from sas.language.ast import PrimitiveKind, TrueCond
from sas.primitives import DMP, EulerDMP
from sas.primitives.rotations import rotation_about_z
from sas.world.behaviour import Behaviour
from sas.world.protocol import BehaviourSpec, BehaviourStatus

PERIOD_S = 0.01
PIZZA_M = np.array([0.45, 0.0, 0.755])


class _Plant:
    """A hand that is where it is told to be, next to a pizza; the shared area is held by the
    other arm for the first ``blocked_steps`` asks."""

    control_period_s = PERIOD_S

    def __init__(self, blocked_steps: int) -> None:
        self.blocked_steps = blocked_steps
        self.hand = (PIZZA_M + np.array([-0.05, 0.0, 0.30]), rotation_about_z(0.0))
        self.sent: list[np.ndarray] = []

    def commanded_hand_pose(self, arm: str) -> tuple[np.ndarray, np.ndarray]:
        return self.hand[0].copy(), self.hand[1].copy()

    def measured_hand_pose(self, arm: str) -> tuple[np.ndarray, np.ndarray]:
        return self.commanded_hand_pose(arm)

    def measured_hand_position(self, arm: str) -> np.ndarray:
        return self.hand[0].copy()

    def object_position(self, name: str) -> np.ndarray:
        return PIZZA_M.copy()

    def holder(self, name: str) -> str | None:
        return None

    def approach_heading(self, arm: str, target: str, origin_m: np.ndarray) -> float | None:
        return None

    def set_hand_target(self, arm: str, position_m: np.ndarray, rotation: np.ndarray) -> None:
        self.hand = (np.asarray(position_m).copy(), np.asarray(rotation).copy())
        self.sent.append(self.hand[0])

    def hold_arm(self, arm: str) -> None:
        """The hand stays where it is."""

    def shared_area_blocker(self, behaviour: Behaviour, target_m: np.ndarray) -> str | None:
        if self.blocked_steps > 0:
            self.blocked_steps -= 1
            return "right"
        return None


def _segment(plant: _Plant) -> PrimitiveMotion:
    times = np.linspace(0.0, 1.0, 50)
    start, goal = np.array([-0.05, 0.0, 0.30]), np.array([0.0, 0.04, 0.08])
    positions = start + (goal - start) * (times / times[-1])[:, None]
    orientation = EulerDMP.fit(times, np.zeros((50, 3)))
    spec = BehaviourSpec(
        7, "segment(subtask(left,pour,tomato),2)", "left", ("pizza",), PrimitiveKind.NOA,
        "noa", "pizza", "p", TrueCond(),
    )  # fmt: skip
    return PrimitiveMotion(spec, plant, DMP.fit(times, positions), orientation)  # type: ignore[arg-type]


def _run(plant: _Plant) -> tuple[PrimitiveMotion, int]:
    segment = _segment(plant)
    ticks = 0
    while segment.tick(ticks * PERIOD_S) is BehaviourStatus.RUNNING and ticks < 1000:
        ticks += 1
    return segment, ticks


def test_a_kept_out_segment_waits_at_its_start_and_then_runs_as_taught() -> None:
    free, free_ticks = _run(_Plant(0))
    plant = _Plant(40)
    start = plant.hand[0].copy()
    waited, waited_ticks = _run(plant)
    assert free.status is BehaviourStatus.SUCCESS and waited.status is BehaviourStatus.SUCCESS
    assert free.waited_s == 0.0
    assert abs(waited.waited_s - 40 * PERIOD_S) < 1e-9
    assert waited_ticks == free_ticks + 40
    np.testing.assert_allclose(np.array(plant.sent[:40]), np.tile(start, (40, 1)), atol=1e-9)

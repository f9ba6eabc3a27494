"""A plant for running one learned segment without MuJoCo: a hand that is exactly where it is
told to be, one object on an otherwise empty table, and a shared area that another arm holds
for the first ``blocked_asks`` asks; and a taught reach to run on it."""

from __future__ import annotations

import numpy as np

from sas.execution.behaviours import PrimitiveMotion
from sas.execution.clearance import Surroundings
from sas.execution.withdrawal import minimum_jerk
from sas.language.ast import PrimitiveKind, TrueCond
from sas.primitives import EulerDMP, LinearDS
from sas.primitives.rotations import rotation_about_z
from sas.world.behaviour import Behaviour
from sas.world.protocol import BehaviourSpec, BehaviourStatus

PERIOD_S = 0.01


class PointPlant:
    """The hand starts at ``hand_m``; every object stands at ``object_m``."""

    control_period_s = PERIOD_S

    def __init__(self, hand_m: np.ndarray, object_m: np.ndarray, blocked_asks: int = 0) -> None:
        self.hand = (np.asarray(hand_m, dtype=np.float64), rotation_about_z(0.0))
        self.object_m = np.asarray(object_m, dtype=np.float64)
        self.blocked_asks = blocked_asks
        self.sent: list[np.ndarray] = []

    def commanded_hand_pose(self, arm: str) -> tuple[np.ndarray, np.ndarray]:
        return self.hand[0].copy(), self.hand[1].copy()

    def measured_hand_pose(self, arm: str) -> tuple[np.ndarray, np.ndarray]:
        return self.commanded_hand_pose(arm)

    def measured_hand_position(self, arm: str) -> np.ndarray:
        return self.hand[0].copy()

    def object_position(self, name: str) -> np.ndarray:
        return self.object_m.copy()

    def holder(self, name: str) -> str | None:
        return None

    def approach_heading(self, arm: str, target: str, origin_m: np.ndarray) -> float | None:
        return None

    def surroundings(self, arm: str) -> Surroundings:
        """No obstacle; a support far off the table's edge."""
        nothing = np.zeros(0)
        disc = np.array([[0.45, 2.0, 0.755]])
        return Surroundings(np.zeros((0, 3)), nothing, nothing, disc, np.array([0.15]), 0.75)

    def carried(self, arm: str) -> None:
        return None

    def set_hand_target(self, arm: str, position_m: np.ndarray, rotation: np.ndarray) -> None:
        self.hand = (np.asarray(position_m).copy(), np.asarray(rotation).copy())
        self.sent.append(self.hand[0])

    def hold_arm(self, arm: str) -> None:
        """The hand stays where it is."""

    def shared_area_blocker(self, behaviour: Behaviour, target_m: np.ndarray) -> str | None:
        if self.blocked_asks > 0:
            self.blocked_asks -= 1
            return "right"
        return None


def run_segment(segment: PrimitiveMotion, max_ticks: int) -> int:
    """Tick ``segment`` every control period until it ends (or ``max_ticks``); the ticks."""
    ticks = 0
    while segment.tick(ticks * PERIOD_S) is BehaviourStatus.RUNNING and ticks < max_ticks:
        ticks += 1
    return ticks


def taught_reach(
    start_m: np.ndarray, goal_m: np.ndarray, turn_rad: np.ndarray | None = None
) -> tuple[LinearDS, EulerDMP]:
    """A reach taught in 1 s (101 samples) along a minimum-jerk line from ``start_m`` to
    ``goal_m`` (the object's frame), the hand turning by Euler angles ``turn_rad`` (3,) on the
    way, or not at all."""
    times = np.linspace(0.0, 1.0, 101)
    profile = minimum_jerk(times)[:, None]
    angles = np.zeros((101, 3)) if turn_rad is None else profile * turn_rad
    return LinearDS.fit(times, start_m + (goal_m - start_m) * profile), EulerDMP.fit(times, angles)


def take_spec(obj: str, kind: PrimitiveKind = PrimitiveKind.FOA) -> BehaviourSpec:
    """The spec of the left arm's first segment of taking ``obj``, a ``kind`` primitive."""
    return BehaviourSpec(
        3, f"segment(subtask(left,take,{obj}),1)", "left", (obj,), kind,
        kind.value, obj, "p", TrueCond(),
    )  # fmt: skip

"""An idle arm withdraws home: up off the table first, over at a safe height, down to home."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.execution.withdrawal import (
    Withdrawals,
    WithdrawalSettings,
    minimum_jerk,
    withdrawal_path,
)

PERIOD_S = 0.01
HOME_M = np.array([0.25, 0.30, 0.95])

table_points = st.tuples(st.floats(0.30, 0.60), st.floats(-0.45, 0.45), st.floats(0.78, 1.10)).map(
    np.array
)


@settings(max_examples=200)
@given(table_points)
def test_the_path_rises_first_travels_high_and_ends_at_home(start: np.ndarray) -> None:
    chosen = WithdrawalSettings()
    path = withdrawal_path(start, HOME_M, PERIOD_S, chosen)
    np.testing.assert_allclose(path[-1], HOME_M, atol=1e-12)
    height = max(start[2] + chosen.lift_m, chosen.travel_height_m)
    steps = np.linalg.norm(np.diff(np.vstack([start, path]), axis=0), axis=1)
    assert float(steps.max()) <= 1.875 * chosen.speed_m_s * PERIOD_S + 1e-9  # min-jerk peak
    # until it is at the travel height it only rises; it leaves the table only that high
    rising = path[:, 2] < height - 1e-9
    first_high = int(np.argmin(rising)) if not rising.all() else len(path)
    np.testing.assert_allclose(path[:first_high, :2], np.tile(start[:2], (first_high, 1)))
    moving = np.linalg.norm(path[:, :2] - start[:2], axis=1) > 1e-9
    over_home = np.linalg.norm(path[:, :2] - HOME_M[:2], axis=1) < 1e-9
    assert np.all(path[moving & ~over_home, 2] >= height - 1e-9)


def test_minimum_jerk_is_smooth_and_monotone() -> None:
    progress = np.linspace(-0.5, 1.5, 201)
    shaped = minimum_jerk(progress)
    assert shaped[0] == 0.0 and shaped[-1] == 1.0
    assert np.all(np.diff(shaped) >= 0.0)


class _Plant:
    """The hand targets an arm gets, and whether it was told to hold still."""

    control_period_s = PERIOD_S

    def __init__(self) -> None:
        self.targets: list[np.ndarray] = []
        self.held = 0

    def commanded_hand_pose(self, arm: str) -> tuple[np.ndarray, np.ndarray]:
        return np.array([0.50, 0.25, 0.84]), np.eye(3)

    def set_hand_target(self, arm: str, position_m: np.ndarray, rotation: np.ndarray) -> None:
        self.targets.append(position_m)

    def hold_arm(self, arm: str) -> None:
        self.held += 1


def test_an_idle_arm_waits_a_moment_then_goes_home_once_and_a_behaviour_takes_over() -> None:
    plant = _Plant()
    withdrawals = Withdrawals(plant, {"left": (0.25, 0.30, 0.95)})  # type: ignore[arg-type]
    idle_steps = round(withdrawals.settings.idle_s / PERIOD_S)
    for _ in range(idle_steps - 1):
        withdrawals.step("left", idle=True)
        withdrawals.step("right", idle=True)  # an arm without a home stays put
    assert plant.targets == [] and not withdrawals.withdrawing("left")
    assert withdrawals.settled("right") and not withdrawals.settled("left")  # about to go
    withdrawals.step("left", idle=True)
    assert withdrawals.withdrawing("left") and not withdrawals.settled("left")
    for _ in range(2000):
        withdrawals.step("left", idle=True)
    np.testing.assert_allclose(plant.targets[-1], HOME_M)
    assert plant.held == 1 and not withdrawals.withdrawing("left")
    assert withdrawals.settled("left")  # home: nowhere further to go
    sent = len(plant.targets)
    withdrawals.step("left", idle=False)  # a behaviour runs: it drives the arm
    withdrawals.step("left", idle=True)
    assert len(plant.targets) == sent


class _TwoHands(_Plant):
    """Two hands: the right one ``gap_m`` above the left one's place."""

    def __init__(self, gap_m: float) -> None:
        super().__init__()
        self.gap_m = gap_m

    def measured_hand_position(self, arm: str) -> np.ndarray:
        left, _ = self.commanded_hand_pose(arm)
        return left + np.array([0.0, 0.0, self.gap_m if arm == "right" else 0.0])


def test_an_idle_hand_beside_the_other_hand_backs_out_along_its_approach_first() -> None:
    plant = _TwoHands(0.05)  # a handover's giver, let go under the receiver's hand
    approach = np.array([0.3, -1.0, 0.0]) / np.linalg.norm([0.3, -1.0, 0.0])
    rotation = np.column_stack([approach, np.cross([0.0, 0.0, 1.0], approach), [0.0, 0.0, 1.0]])
    plant.commanded_hand_pose = lambda arm: (np.array([0.50, 0.25, 0.84]), rotation)  # type: ignore[method-assign]
    homes = {"left": (0.25, 0.30, 0.95), "right": (0.25, -0.30, 0.95)}
    withdrawals = Withdrawals(plant, homes)  # type: ignore[arg-type]
    for _ in range(3000):
        withdrawals.step("left", idle=True)
    path = np.array(plant.targets)
    start = np.array([0.50, 0.25, 0.84])
    back = withdrawals.settings.back_out_m
    # first only horizontally, against the approach, by back_out_m; then up; home at the end
    level = np.abs(path[:, 2] - start[2]) < 1e-9
    first_up = int(np.argmin(level))
    assert first_up > 0 and np.all(level[:first_up])
    np.testing.assert_allclose(path[first_up - 1], start - back * approach, atol=1e-9)
    offsets = path[:first_up] - start
    np.testing.assert_allclose(np.cross(offsets, approach)[:, 2], 0.0, atol=1e-9)
    np.testing.assert_allclose(path[-1], HOME_M)
    # far from the other hand there is no such leg: it rises at once
    plant.gap_m = withdrawals.settings.clearance_m + 0.01
    plant.targets.clear()
    again = Withdrawals(plant, homes)  # type: ignore[arg-type]
    for _ in range(20):
        again.step("left", idle=True)
    np.testing.assert_allclose(
        np.array(plant.targets)[:, :2], np.tile(start[:2], (len(plant.targets), 1))
    )

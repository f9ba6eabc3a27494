"""An idle arm withdraws to its home, out of the other arm's way (dual-arm runs).

The teacher ends every put-back by lifting the hand off the bottle and going home
(:mod:`sas.teaching.plan`), but ``subtask(A,place,O)`` is done as soon as the hand is free
(its postcondition ``A.hand.free``), so the executive retires it at the release and the learned
retreat segments never run: the hand would stay low beside the bottle it put back. A bottle at
the inner edge of a side area is grasped from the central side, so that arm's forearm then lies
along the edge of the shared central area, where the other arm comes to pour (the arm-against-arm
contacts of the pizza task). The paper divides the table into areas instead of avoiding
collisions (Sec. IV); an arm that works in no area keeps out of all of them: after
``idle_s`` without a behaviour its hand rises straight up by ``lift_m`` and at least to
``travel_height_m`` (off the bottle it let go of and over every standing one, as the teacher's
retreat and carries), travels at that height to above its home (the scene's ``home_m``, where
every demonstration starts and ends, beside the table) and comes down to it, each leg a
minimum-jerk move at ``speed_m_s``, the hand's rotation kept. A behaviour started on the arm
takes over from wherever the hand is (a segment starts from the hand's pose, and a FOA's
duration does not depend on its start). An idle hand within ``clearance_m`` of another arm's
hand first backs out horizontally along its own approach axis (the hand frame's x, the way it
came in) by ``back_out_m``: a handover's giver, let go beside the receiver's hand, has its
fingers under the receiver's (the two-arm leaf retires at the release, before its taught
retreat), so rising it would hit them, and the receiver's next motion comes down across them.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from sas.arrays import FloatArray
from sas.execution.plant import Plant


@dataclass(frozen=True)
class WithdrawalSettings:
    """When and how an idle arm withdraws: after ``idle_s`` (s) without a behaviour, up by
    ``lift_m`` (m) and at least to ``travel_height_m`` (m, the hand frame in the robot base
    frame: the kitchen's bottle tops stand at 0.93 m, the fingers reach 10 cm below the
    frame), over to above home and down, at ``speed_m_s`` (m/s) on each leg; a hand within
    ``clearance_m`` (m) of another arm's hand backs out by ``back_out_m`` (m) first."""

    idle_s: float = 0.1
    lift_m: float = 0.15
    travel_height_m: float = 1.08
    speed_m_s: float = 0.4
    clearance_m: float = 0.10
    back_out_m: float = 0.10


def minimum_jerk(progress: FloatArray) -> FloatArray:
    """The minimum-jerk profile ``10 τ³ − 15 τ⁴ + 6 τ⁵`` of ``progress`` τ in [0, 1]."""
    tau = np.clip(progress, 0.0, 1.0)
    shaped: FloatArray = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
    return shaped


def withdrawal_path(
    start_m: FloatArray,
    home_m: FloatArray,
    period_s: float,
    settings: WithdrawalSettings | None = None,
    back_out_m: FloatArray | None = None,
) -> FloatArray:
    """Hand positions, shape (n, 3) m, one per control period ``period_s``: from ``start_m``
    (3,) by ``back_out_m`` (3,, horizontal; none: no such leg), then up to the travel height
    (see :class:`WithdrawalSettings`), across to above ``home_m`` (3,) and down to it, where
    it ends exactly."""
    chosen = settings or WithdrawalSettings()
    start = np.asarray(start_m, dtype=np.float64)
    home = np.asarray(home_m, dtype=np.float64)
    backed = start if back_out_m is None else start + np.asarray(back_out_m, dtype=np.float64)
    height = max(float(start[2]) + chosen.lift_m, chosen.travel_height_m, float(home[2]))
    lifted = np.array([backed[0], backed[1], height])
    over_home = np.array([home[0], home[1], height])
    legs = []
    ends = ((start, backed), (backed, lifted), (lifted, over_home), (over_home, home))
    for begin, end in ends if back_out_m is not None else ends[1:]:
        steps = max(
            1, int(np.ceil(float(np.linalg.norm(end - begin)) / chosen.speed_m_s / period_s))
        )
        shaped = minimum_jerk(np.arange(1, steps + 1) / steps)
        legs.append(begin + shaped[:, None] * (end - begin))
    path: FloatArray = np.concatenate(legs)
    return path


class Withdrawals:
    """The idle arms of a plant withdrawing to their ``homes`` (arm -> (3,) m; an arm without
    one stays put): call :meth:`step` for every arm each control period, before the IK."""

    def __init__(
        self,
        plant: Plant,
        homes: Mapping[str, tuple[float, float, float]],
        settings: WithdrawalSettings | None = None,
    ) -> None:
        self.plant = plant
        self.homes = dict(homes)
        self.settings = settings or WithdrawalSettings()
        self._idle_s: dict[str, float] = {}
        self._paths: dict[str, tuple[FloatArray, FloatArray]] = {}
        self._steps: dict[str, int] = {}  # kept once home: one withdrawal per idle spell

    def withdrawing(self, arm: str) -> bool:
        """Whether ``arm`` is on its way home now."""
        return arm in self._paths

    def settled(self, arm: str) -> bool:
        """Whether idle ``arm`` has nowhere further to go: home (or without one). Meaningful
        for an idle arm only: a busy arm's withdrawal is forgotten."""
        return arm not in self._paths and (arm in self._steps or arm not in self.homes)

    def step(self, arm: str, idle: bool) -> None:
        """One control period of ``arm``: ``idle`` when no behaviour runs on it. A busy arm
        forgets its withdrawal (the behaviour drives it); an arm idle for ``idle_s`` starts
        one; a withdrawing arm gets its next hand target, and is held once home."""
        if not idle or arm not in self.homes:
            self._idle_s.pop(arm, None)
            self._paths.pop(arm, None)
            self._steps.pop(arm, None)
            return
        period = self.plant.control_period_s
        self._idle_s[arm] = self._idle_s.get(arm, 0.0) + period
        if arm not in self._paths and arm not in self._steps:
            if self._idle_s[arm] < self.settings.idle_s - 1e-9:
                return
            start_m, rotation = self.plant.commanded_hand_pose(arm)
            home = np.array(self.homes[arm], dtype=np.float64)
            back = self._back_out(arm, rotation)
            path = withdrawal_path(start_m, home, period, self.settings, back)
            self._paths[arm] = (path, rotation)
            self._steps[arm] = 0
        if arm not in self._paths:
            return
        path, rotation = self._paths[arm]
        index = self._steps[arm]
        if index >= len(path):
            del self._paths[arm]
            self.plant.hold_arm(arm)
            return
        self.plant.set_hand_target(arm, path[index], rotation)
        self._steps[arm] = index + 1

    def _back_out(self, arm: str, rotation: FloatArray) -> FloatArray | None:
        """``back_out_m`` against the hand's horizontal approach axis if another arm's hand is
        within ``clearance_m`` of ``arm``'s now (None otherwise, or if the hand points down)."""
        others = [other for other in self.homes if other != arm]
        if not others:
            return None
        hand = self.plant.measured_hand_position(arm)
        if all(
            float(np.linalg.norm(self.plant.measured_hand_position(other) - hand))
            >= self.settings.clearance_m
            for other in others
        ):
            return None
        approach = np.array([rotation[0, 0], rotation[1, 0], 0.0])
        norm = float(np.linalg.norm(approach))
        if norm < 1e-6:
            return None
        back: FloatArray = -approach / norm * self.settings.back_out_m
        return back

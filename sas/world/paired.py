"""A two-arm action of the symbolic world: both hands travel together, then dwell.

A two-arm behaviour (``subtask(left,right,handover,cup)``, :mod:`sas.ltm.arms`) is one
:class:`PairedAction` on both arms: each hand travels in a straight line from where it is to its
own goal, both at the same fraction of the way at every moment (so an object held by both
moves rigidly with them), taking as long as the farther hand needs at the scene's speed, and
then both dwell ``duration_s``. The goals (:func:`grip_goals`) are the action's point (the
target's work point, or a handover's meeting point ``meet_m``) offset sideways by the subject's
footprint radius, each arm on its own side (the arm whose home is further to +y on +y), so the
two hands hold the object at its two sides.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np

from sas.world.protocol import BehaviourSpec
from sas.world.timed import TravelThenDwell


class PairedAction(TravelThenDwell):
    """Both hands of ``spec.arms`` from ``starts_m`` to ``goals_m`` (arm -> (3,) m), together."""

    def __init__(
        self,
        spec: BehaviourSpec,
        starts_m: Mapping[str, np.ndarray],
        goals_m: Mapping[str, np.ndarray],
        speed_m_s: float,
        dwell_s: float,
        outcome: Callable[[], str] = lambda: "",
    ) -> None:
        super().__init__(spec, speed_m_s, dwell_s, outcome)
        self.starts_m: dict[str, np.ndarray] = {}
        self.goals_m: dict[str, np.ndarray] = {}
        self._aim(starts_m, goals_m)

    def _aim(self, starts_m: Mapping[str, np.ndarray], goals_m: Mapping[str, np.ndarray]) -> None:
        self.starts_m = {arm: starts_m[arm].copy() for arm in self.spec.arms}
        self.goals_m = {arm: goals_m[arm].copy() for arm in self.spec.arms}
        self.travel_s = travel_time_s(self.starts_m, self.goals_m, self.speed_m_s)

    def reaim(
        self, time_s: float, starts_m: Mapping[str, np.ndarray], goals_m: Mapping[str, np.ndarray]
    ) -> None:
        """Travel on from ``starts_m`` (the hands now) to new goals, then dwell in full."""
        self._aim(starts_m, goals_m)
        self.started_s = time_s

    def hands_at(self, time_s: float) -> dict[str, np.ndarray]:
        """Each hand's position (m, shape (3,)) at ``time_s``: together along their lines."""
        return hands_along(self.starts_m, self.goals_m, time_s - self.started_s, self.travel_s)


def travel_time_s(
    starts_m: Mapping[str, np.ndarray], goals_m: Mapping[str, np.ndarray], speed_m_s: float
) -> float:
    """How long hands travelling together take: as long as the farther one needs at
    ``speed_m_s`` (each arm of ``goals_m`` from its start, metres)."""
    return max(float(np.linalg.norm(goals_m[a] - starts_m[a])) / speed_m_s for a in goals_m)


def hands_along(
    starts_m: Mapping[str, np.ndarray],
    goals_m: Mapping[str, np.ndarray],
    elapsed_s: float,
    travel_s: float,
) -> dict[str, np.ndarray]:
    """Each hand of ``goals_m`` ``elapsed_s`` into a travel of ``travel_s`` from its start to
    its goal, all at the same fraction of the way (metres, (3,) each)."""
    if travel_s <= 0.0:
        return {arm: goal.copy() for arm, goal in goals_m.items()}
    fraction = min(1.0, max(0.0, elapsed_s / travel_s))
    return {arm: starts_m[arm] + fraction * (goal - starts_m[arm]) for arm, goal in goals_m.items()}


def grip_goals(
    point_m: np.ndarray, arms: tuple[str, ...], homes_y_m: Mapping[str, float], half_width_m: float
) -> dict[str, np.ndarray]:
    """Each arm's goal: ``point_m`` moved by ``half_width_m`` along y, +y for the arm whose home
    is further to +y, −y for the other (metres, shape (3,) each)."""
    ordered = sorted(arms, key=lambda arm: -homes_y_m[arm])
    goals = {}
    for arm, side in zip(ordered, (1.0, -1.0), strict=True):
        goal = point_m.copy()
        goal[1] += side * half_width_m
        goals[arm] = goal
    return goals

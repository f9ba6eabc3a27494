"""A learned two-arm leaf in the symbolic world: a paired primitive's phases, one after another.

A learned two-arm leaf (a ``pair`` primitive, :mod:`sas.primitives.paired`) is one
:class:`PhasedPairAction` on both arms. Each phase runs as the symbolic world runs any action:
both hands travel together in straight lines to the phase's end points (:func:`phase_goals`), at
the scene's speed, taking as long as the farther hand needs; a phase with a gripper command then
dwells; and at its end its ``grasp``/``release`` steps change who holds what
(:func:`phase_commands`, applied by the world in step order: the leader's first). The end points
are those of the learned steps, taken when the phase starts:

* ``move`` — the position primitive's goal, relative to the position of its ``frame`` object
  now (the robot base frame if the frame is empty), as one-arm segments are retargeted; an
  object the other hand holds is taken where that hand brings it in this phase (a receiver
  reaches for the cup where the giver holds it out);
* ``follow`` — the other hand's end point plus this hand's offset from it now, so a hand that
  holds an object the other hand moves keeps the pose it has to it (the symbolic world has no
  orientations, so the offset is the relative pose);
* ``stay``, ``grasp``, ``release`` — where the hand is.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np

from sas.primitives.paired import ROLES, PairedPhase
from sas.world.behaviour import Behaviour
from sas.world.paired import hands_along, travel_time_s
from sas.world.protocol import BehaviourSpec, BehaviourStatus

#: Where the object ``frame`` is for ``arm`` (metres, (3,)), None if there is no such object.
FrameOf = Callable[[str, str], np.ndarray | None]

#: The arm that holds an object now, None if none does.
HolderOf = Callable[[str], str | None]


def roles_of(spec: BehaviourSpec) -> dict[str, str]:
    """role -> arm: the leader is the spec's first arm, the follower its second."""
    return dict(zip(ROLES, spec.arms, strict=True))


def phase_goals(
    phase: PairedPhase,
    roles: Mapping[str, str],
    hands_m: Mapping[str, np.ndarray],
    frame_of: FrameOf,
    holder_of: HolderOf,
) -> dict[str, np.ndarray] | str:
    """Each arm's end point of ``phase`` (module docstring), or why there is none."""
    goals: dict[str, np.ndarray] = {}
    other_of = {arm: next(a for a in roles.values() if a != arm) for arm in roles.values()}
    moves = [(role, arm) for role, arm in roles.items() if phase.step(role).action == "move"]
    carried = [
        m
        for m in moves
        if phase.step(m[0]).frame and holder_of(phase.step(m[0]).frame) == other_of[m[1]]
    ]
    for role, arm in [m for m in moves if m not in carried] + carried:
        step = phase.step(role)
        assert step.position is not None
        origin = np.zeros(3)
        if step.frame:
            found = frame_of(arm, step.frame)
            if found is None:
                return f"there is no {step.frame} for the {arm} hand to move to"
            origin = found
            other = other_of[arm]
            if (role, arm) in carried and other in goals:
                origin = origin + (goals[other] - hands_m[other])
        goal = np.asarray(step.position.goal, dtype=float)
        if goal.shape != (3,):
            return f"the {arm} hand's learned motion has {goal.shape[0]} dimensions, not 3"
        goals[arm] = origin + goal
    for role, arm in roles.items():
        if arm in goals:
            continue
        other = other_of[arm]
        if phase.step(role).action == "follow" and other in goals:
            goals[arm] = goals[other] + (hands_m[arm] - hands_m[other])
        else:
            goals[arm] = hands_m[arm].copy()
    return goals


def phase_commands(phase: PairedPhase, roles: Mapping[str, str]) -> list[tuple[str, str]]:
    """(arm, ``grasp``/``release``) of the phase's gripper steps, the leader's first."""
    return [
        (arm, phase.step(role).action)
        for role, arm in roles.items()
        if phase.step(role).action in ("grasp", "release")
    ]


class PhasedPairAction(Behaviour):
    """The ``phases`` of a paired primitive on both arms of ``spec`` (module docstring).

    ``begin(k)`` gives phase ``k``'s end points (or why it cannot start), ``finish(k)`` applies its
    gripper commands and says why it failed ("" if it did not); ``dwell_s`` is the wait of a
    phase with a gripper command.
    """

    def __init__(
        self,
        spec: BehaviourSpec,
        phases: Sequence[PairedPhase],
        hands_m: Callable[[], Mapping[str, np.ndarray]],
        begin: Callable[[int], dict[str, np.ndarray] | str],
        finish: Callable[[int], str],
        speed_m_s: float,
        dwell_s: float,
    ) -> None:
        super().__init__(spec)
        self.phases = tuple(phases)
        self._hands_m = hands_m
        self._begin = begin
        self._finish = finish
        self.speed_m_s = speed_m_s
        self.dwell_s = dwell_s
        self.phase = 0
        self.started_s = 0.0
        self.travel_s = 0.0
        self.wait_s = 0.0
        self.starts_m: dict[str, np.ndarray] = {}
        self.goals_m: dict[str, np.ndarray] = {}

    @property
    def end_s(self) -> float:
        """World time at which the current phase ends."""
        return self.started_s + self.travel_s + self.wait_s

    def initialise(self, time_s: float) -> None:
        self._start_phase(0, time_s)

    def update(self, time_s: float) -> BehaviourStatus:
        while not self.failure_reason and time_s >= self.end_s - 1e-12:
            self.failure_reason = self._finish(self.phase)
            if self.failure_reason or self.phase + 1 == len(self.phases):
                break
            self._start_phase(self.phase + 1, self.end_s)
        if self.failure_reason:
            return BehaviourStatus.FAILURE
        if time_s >= self.end_s - 1e-12:
            return BehaviourStatus.SUCCESS
        return BehaviourStatus.RUNNING

    def terminate(self, status: BehaviourStatus) -> None:
        """Nothing to release: a symbolic action holds no simulator resources."""

    def hands_at(self, time_s: float) -> dict[str, np.ndarray]:
        """Each hand's position (m, shape (3,)) at ``time_s``: together along their lines."""
        return hands_along(self.starts_m, self.goals_m, time_s - self.started_s, self.travel_s)

    def _start_phase(self, phase: int, time_s: float) -> None:
        self.phase = phase
        self.started_s = time_s
        hands = self._hands_m()
        self.starts_m = {arm: np.asarray(hands[arm], dtype=float).copy() for arm in self.spec.arms}
        goals = self._begin(phase)
        if isinstance(goals, str):
            self.failure_reason = goals
            self.goals_m = {arm: p.copy() for arm, p in self.starts_m.items()}
            self.travel_s = self.wait_s = 0.0
            return
        self.goals_m = goals
        self.travel_s = travel_time_s(self.starts_m, goals, self.speed_m_s)
        commands = phase_commands(self.phases[phase], roles_of(self.spec))
        self.wait_s = self.dwell_s if commands else 0.0

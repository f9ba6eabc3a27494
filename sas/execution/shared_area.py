"""The object in the shared central area as a resource of the arms' bodies too.

The paper keeps the arms apart by dividing the table (Sec. IV): each side area is one arm's,
the central one (the pizza) is shared, and contention over the pizza lets one arm pour at a
time. But the pizza is free as soon as a pour is done, while the arm that poured is still over
it; and an arm working a bottle at the inner edge of its own area next to the pizza has its
forearm over the pizza (a side grasp from the shoulder, turned away from the bottle's
neighbours). The arm-against-arm contacts of the pizza task were those cases. So the space over
each shared object (its *spot*: a disc about it, its footprint radius) is contended by the
arms' bodies as well:

* an arm *occupies* a spot while any point of its links (:func:`sas.sim.contacts.link_points`)
  lies over the disc grown by ``body_margin_m`` (a link's radius and a little), at any height;
* a segment whose target stands within ``near_margin_m`` of a spot's disc (the pizza itself, or
  a bottle next to it) *enters* the spot and *holds* it while it runs; it starts moving only
  when no other arm holds the spot. Two entries asked for in the same control period: the
  first gets the spot, the second waits; an arm already holding never waits at its start;
* a holder moves on until its hand comes within ``arrival_margin_m`` of the spot's disc; it
  pauses there while the arm that held the spot before it still has its body over it (an arm
  carrying its bottle back from the pizza leaves with its hand first, and its upper arm trails
  over the pizza for a second or two, where the incoming hand met it), or while an idle arm
  is over it (it withdraws: :mod:`sas.execution.withdrawal`). Pausing on arrival rather than
  waiting at the start lets the approach overlap the other arm's leaving. An arm working
  elsewhere with its forearm near the spot (a bottle just outside ``near_margin_m``) is not
  waited for: it is not over the pizza's middle, where the pour goes;
* with several shared objects (the tidy task's base and bin) their own contention no longer
  keeps the arms' bodies apart: one arm may work at the bin while the other works at the base,
  their forearms crossing over the middle. So there the spots stay held from one segment of
  the holder's arm to its next (for ``gap_s`` after a segment ended, the time the executive
  takes to start the next one): a put or drop, all of whose segments enter, holds the spots
  from its first to its last. With one shared object (the pizza) a hold ends with its
  segment;
* an arm that does not move by itself any more is not waited for: an idle arm back at its home
  (:mod:`sas.execution.withdrawal`; a pizza near the robot's shoulder lies under the home
  posture's wrist, 20 cm below it) cannot go further, and an arm whose own segment waits for
  the spot stays put, so two arms never wait for each other.

A segment waits with its clock stopped, so the learned motion itself is unchanged; only when it
progresses moves.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from sas.arrays import FloatArray
from sas.world.behaviour import Behaviour
from sas.world.protocol import BehaviourStatus


@dataclass(frozen=True)
class SharedAreaSettings:
    """``body_margin_m``: how close (m) to a spot's disc a link counts as over it (a link's
    radius); ``near_margin_m``: how close to it a segment's target must be for the segment to
    enter (a bottle whose rim is 5 cm from the pizza's: nearer ones are worked with the
    forearm over the pizza); ``arrival_margin_m``: how close to it the hand of a holder comes
    before it pauses for an arm over it (at the rim: pausing earlier costs time, later lets a
    pour touch an upper arm leaving the pizza); ``gap_s``: how long after its segment ended a
    holder's arm keeps several spots for its next segment (one and a half control periods).
    How the margins were chosen, and on which runs: docs/execution.md, *Where the settings
    come from*."""

    body_margin_m: float = 0.04
    near_margin_m: float = 0.08
    arrival_margin_m: float = 0.0
    gap_s: float = 0.015


@dataclass(frozen=True)
class Spot:
    """A shared object's space: its position now (``position_m()``, (3,) m, read at once and
    never kept: it may be the physics' own row) and radius (m)."""

    name: str
    position_m: Callable[[], FloatArray]
    radius_m: float

    def within(self, points_m: FloatArray, margin_m: float) -> bool:
        """Whether any of ``points_m`` (n, 3) lies over the disc grown by ``margin_m``."""
        points = np.asarray(points_m, dtype=np.float64).reshape(-1, 3)
        offsets = points[:, :2] - np.asarray(self.position_m(), dtype=np.float64)[:2]
        return bool(
            np.any(np.einsum("ij,ij->i", offsets, offsets) <= (self.radius_m + margin_m) ** 2)
        )

    def covers(self, point_m: FloatArray, margin_m: float) -> bool:
        """:meth:`within` for one point (3,), in plain floats: asked several times every
        control period, where numpy's per-call cost is most of the work."""
        x, y, _ = point_m.tolist()  # one call per vector, not a numpy scalar per number
        cx, cy, _ = self.position_m().tolist()
        dx = x - cx
        dy = y - cy
        return dx * dx + dy * dy <= (self.radius_m + margin_m) ** 2


class SharedArea:
    """The ``spots`` of the shared area contended by the bodies of ``arms`` (module
    docstring); ``link_points(arm)`` gives the points (n, 3) m of an arm's links now,
    ``moving(arm)`` whether the arm moves by itself now or soon (a behaviour runs on it and
    does not wait for a spot, or it withdraws or is about to) and so may be waited for,
    ``task(arm)`` the task running on it (``None`` if idle), ``now()`` the world's time (s)."""

    def __init__(
        self,
        spots: Sequence[Spot],
        arms: Sequence[str],
        link_points: Callable[[str], FloatArray],
        moving: Callable[[str], bool],
        task: Callable[[str], str | None],
        settings: SharedAreaSettings | None = None,
        now: Callable[[], float] | None = None,
    ) -> None:
        self.spots = tuple(spots)
        self.arms = tuple(arms)
        self.link_points = link_points
        self.settings = settings or SharedAreaSettings()
        self.moving = moving
        self.task = task
        self._holder: Behaviour | None = None
        #: When the holder's segment was first seen ended (several spots only).
        self._ended_s: float | None = None
        self.now = now
        self._arrived: Behaviour | None = None
        #: The arm that held the spots before the holder, and the task it leaves with.
        self._leaving: tuple[str, str | None] | None = None

    def holder(self) -> str | None:
        """The arm running a segment that holds the spots now, if any."""
        held = self._holder
        if held is None:
            return None
        if held.status is BehaviourStatus.RUNNING:
            return held.spec.arm
        if len(self.spots) < 2 or self.now is None:
            return None
        now = self.now()
        if self._ended_s is None:
            self._ended_s = now
        return held.spec.arm if now - self._ended_s <= self.settings.gap_s else None

    def occupied_by(self, arm: str) -> bool:
        """Whether a link of ``arm`` is over a spot now."""
        points = self.link_points(arm)
        return any(s.within(points, self.settings.body_margin_m) for s in self.spots)

    def enters(self, target_m: FloatArray) -> bool:
        """Whether a segment with its target at ``target_m`` (3,) enters a spot."""
        margin = self.settings.near_margin_m
        # a loop, not any(): asked every control period, where the generator costs most
        for spot in self.spots:  # noqa: SIM110
            if spot.covers(target_m, margin):
                return True
        return False

    def blocker(self, behaviour: Behaviour, target_m: FloatArray, hand_m: FloatArray) -> str | None:
        """The arm that keeps ``behaviour`` (target at ``target_m`` (3,), its hand at ``hand_m``
        (3,)) from moving on now, or ``None`` (module docstring); asked every control period
        until the hand has arrived at the spot. A segment let go holds the spots if it enters."""
        if not self.spots or behaviour is self._arrived or not self.enters(target_m):
            return None
        arm = behaviour.spec.arm
        holder = self.holder()
        if holder is not None and holder != arm:
            return holder
        previous = self._holder
        if previous is not None and previous is not behaviour and previous.spec.arm != arm:
            self._leaving = (previous.spec.arm, None)
        self._holder = behaviour
        self._ended_s = None
        if not any(s.covers(hand_m, self.settings.arrival_margin_m) for s in self.spots):
            return None
        for other in self.arms:
            if other == arm or not self.moving(other) or not self.occupied_by(other):
                continue
            if self._is_leaving(other):
                return other
        self._leaving = None
        self._arrived = behaviour
        return None

    def _is_leaving(self, arm: str) -> bool:
        """Whether ``arm`` over a spot is on its way off it: idle (it withdraws), or running
        the first task it started after it last held the spot (its carry back)."""
        task = self.task(arm)
        if task is None:
            return True
        if self._leaving is None or self._leaving[0] != arm:
            return False
        if self._leaving[1] is None:
            self._leaving = (arm, task)
        return self._leaving[1] == task

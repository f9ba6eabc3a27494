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
  when no other arm holds the spot and no other arm idles over it (an arm running a segment
  towards anywhere else is leaving: it is out of the way before the entering hand gets there,
  a segment being at least a second long);
* two entries asked for in the same control period: the first gets the spot, the second waits;
  an arm already holding never waits; an idle arm leaves on its own
  (:mod:`sas.execution.withdrawal`), and a waiting segment holds nothing, so two arms never
  wait for each other.

Waiting happens at the segment's start, with the segment's clock stopped, so the learned motion
itself is unchanged; only the moment it starts moves.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from sas.primitives.base import FloatArray
from sas.world.behaviour import Behaviour
from sas.world.protocol import BehaviourStatus


@dataclass(frozen=True)
class SharedAreaSettings:
    """``body_margin_m``: how close (m) to a spot's disc a link counts as over it (a link's
    radius); ``near_margin_m``: how close to it a segment's target must be for the segment to
    enter (a bottle whose rim is 5 cm from the pizza's: nearer ones are worked with the
    forearm over the pizza; 0.10 m made pours wait for bottles that were no danger, +2.3 % of
    the dual-arm time against +1.2 %, with no contact either way over dual seeds 0-39)."""

    body_margin_m: float = 0.04
    near_margin_m: float = 0.08


@dataclass(frozen=True)
class Spot:
    """A shared object's space: its position now (``position_m()``, (3,) m) and radius (m)."""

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


class SharedArea:
    """The ``spots`` of the shared area contended by the bodies of ``arms`` (module
    docstring); ``link_points(arm)`` gives the points (n, 3) m of an arm's links now,
    ``running(arm)`` whether a behaviour runs on it."""

    def __init__(
        self,
        spots: Sequence[Spot],
        arms: Sequence[str],
        link_points: Callable[[str], FloatArray],
        running: Callable[[str], bool],
        settings: SharedAreaSettings | None = None,
    ) -> None:
        self.spots = tuple(spots)
        self.arms = tuple(arms)
        self.link_points = link_points
        self.settings = settings or SharedAreaSettings()
        self.running = running
        self._holder: Behaviour | None = None

    def holder(self) -> str | None:
        """The arm running a segment that holds the spots now, if any."""
        held = self._holder
        if held is None or held.status is not BehaviourStatus.RUNNING:
            return None
        return held.spec.arm

    def occupied_by(self, arm: str) -> bool:
        """Whether a link of ``arm`` is over a spot now."""
        points = self.link_points(arm)
        return any(s.within(points, self.settings.body_margin_m) for s in self.spots)

    def enters(self, target_m: FloatArray) -> bool:
        """Whether a segment with its target at ``target_m`` (3,) enters a spot."""
        return any(s.within(target_m, self.settings.near_margin_m) for s in self.spots)

    def blocker(self, behaviour: Behaviour, target_m: FloatArray) -> str | None:
        """The arm that keeps ``behaviour`` (target at ``target_m`` (3,)) from starting its
        motion now, or ``None``: it may start (and holds the spots if it enters)."""
        if not self.spots or not self.enters(target_m):
            return None
        arm = behaviour.spec.arm
        holder = self.holder()
        if holder is not None and holder != arm:
            return holder
        for other in self.arms:
            if other != arm and not self.running(other) and self.occupied_by(other):
                return other
        self._holder = behaviour
        return None

"""The world as the teaching phase sees it: where the objects are and which facts hold.

During a demonstration nothing is simulated: the objects stand where the scene puts them, a
grasped object moves with the hand that grasped it (keeping the offset it had at the grasp) and
stays where it was released. The symbolic facts the task's releasers and postconditions read are
derived from the teacher's actions, with the names the execution worlds use:

* ``A.hand.free`` - arm ``A`` holds nothing;
* ``A.O.taken`` - arm ``A`` holds ``O`` (from its grasp to its release);
* ``O.used`` - the teaching world's stand-in for a pour, which it cannot see: ``O`` was held
  through a near-object action at another object (the bottle was worked at the pizza).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from sas.arrays import FloatArray
from sas.errors import InputError


class TeachingWorld:
    """Objects, holdings and facts of one teaching session (robot base frame, metres)."""

    def __init__(self, objects_m: Mapping[str, Sequence[float]], arms: Sequence[str]) -> None:
        self.objects = tuple(objects_m)
        self.arms = tuple(arms)
        self._positions = {name: np.array(p, dtype=float) for name, p in objects_m.items()}
        self._held: dict[str, tuple[str, FloatArray]] = {}
        self._used: set[str] = set()
        self._hands: dict[str, FloatArray] = {}
        self._rows: list[tuple[float, float, float]] = [
            (float(p[0]), float(p[1]), float(p[2])) for p in self._positions.values()
        ]
        self.time_s = 0.0

    def position(self, name: str) -> FloatArray:
        """Where object ``name`` is now, shape (3,)."""
        if name not in self._positions:
            raise InputError(f"no object {name!r} (objects: {', '.join(self.objects)})")
        return self._positions[name]

    def object_rows(self) -> list[tuple[float, float, float]]:
        """All object positions in :attr:`objects` order, as plain tuples (for the arm manager)."""
        return self._rows

    def held_by(self, arm: str) -> str | None:
        """The object ``arm`` holds, if any."""
        held = self._held.get(arm)
        return None if held is None else held[0]

    def move_hand(self, arm: str, time_s: float, hand_m: Sequence[float]) -> None:
        """The hand of ``arm`` is at ``hand_m`` (3,) at ``time_s``: carried objects follow."""
        self.time_s = time_s
        hand = np.asarray(hand_m, dtype=float)
        self._hands[arm] = hand
        held = self._held.get(arm)
        if held is not None:
            name, offset = held
            position = hand + offset
            self._positions[name] = position
            self._rows[self.objects.index(name)] = (
                float(position[0]),
                float(position[1]),
                float(position[2]),
            )

    def grasp(self, arm: str, name: str) -> None:
        """``arm`` closes its hand on ``name``: it is taken and moves with the hand."""
        hand = self._hands.get(arm)
        offset = np.zeros(3) if hand is None else self.position(name) - hand
        self._held[arm] = (name, offset)

    def release(self, arm: str) -> None:
        """``arm`` opens its hand: what it held stays where it is."""
        self._held.pop(arm, None)

    def mark_used(self, name: str) -> None:
        """``name`` has been used (poured): see the module docstring."""
        self._used.add(name)

    def facts(self) -> frozenset[str]:
        """Ground atoms that hold now, e.g. ``left.hand.free``, ``left.tomato.taken``."""
        facts = {f"{name}.used" for name in self._used}
        for arm in self.arms:
            held = self.held_by(arm)
            facts.add(f"{arm}.hand.free" if held is None else f"{arm}.{held}.taken")
        return frozenset(facts)

    def positions(self) -> dict[str, FloatArray]:
        """Hands (by arm) and objects (by name), shape (3,) each."""
        positions = {name: p.copy() for name, p in self._positions.items()}
        positions.update({arm: hand.copy() for arm, hand in self._hands.items()})
        return positions

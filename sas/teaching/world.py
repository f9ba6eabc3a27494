"""The world as the teaching phase sees it: where the objects are and which facts hold.

During a demonstration nothing is simulated: the objects stand where the scene puts them, a
grasped object moves with the hand that grasped it (keeping the offset it had at the grasp, and
turning as the hand turns from its pose at the grasp) and stays where it was released if the
hand set it down (its bottom within :data:`SETTLE_M` of the surface under it), else comes down
onto that surface: the table, a support's top, a container's floor
(:mod:`sas.predicates.support`), so that ``O.on.T`` and ``O.in.C`` hold after a release. The
symbolic facts the task's releasers and postconditions read come from the scene's fact bindings
(:mod:`sas.predicates`), evaluated on this state, the demonstrated hand and the objects it
moves, with the names the execution worlds use. The pizza scene's:

* ``A.hand.free`` - arm ``A`` holds nothing;
* ``A.O.taken`` - arm ``A`` holds ``O`` (from its grasp to its release);
* ``O.used`` - ``O`` was poured onto the pizza: held tilted with its mouth over it for a second.

The facts are read at the demonstration's events (:meth:`TeachingWorld.observe`): a grasp, a
release, the close of a segment. A listener hears an event before the facts it changes.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from sas.arrays import FloatArray
from sas.errors import InputError
from sas.predicates.binding import FactBindings
from sas.predicates.monitor import FactMonitor
from sas.predicates.state import Geometry, Region
from sas.predicates.support import rest_position_m
from sas.scene import Scene, pizza_scene

#: A released object whose bottom is at most this far (m) above the surface under it stays
#: where the hand set it down; one higher comes down onto it.
SETTLE_M = 0.01


def pizza_facts() -> FactBindings:
    """The shipped pizza scene's fact bindings (the default of a teaching world)."""
    return pizza_scene().facts


class TeachingWorld:
    """Objects, holdings and facts of one teaching session (robot base frame, metres); a
    :class:`~sas.predicates.state.PhysicalState`. Released objects come to rest on what is
    under them if the table's height ``table_height_m`` is known (else they stay)."""

    def __init__(
        self,
        objects_m: Mapping[str, Sequence[float]],
        arms: Sequence[str],
        facts: FactBindings | None = None,
        geometries: Mapping[str, Geometry] | None = None,
        regions: Mapping[str, Region] | None = None,
        table_height_m: float | None = None,
    ) -> None:
        self.objects = tuple(objects_m)
        self.table_height_m = table_height_m
        self.arms = tuple(arms)
        self.regions: Mapping[str, Region] = dict(regions or {})
        self._geometries = dict(geometries or {})
        self._positions = {name: np.array(p, dtype=float) for name, p in objects_m.items()}
        self._rotations = {name: np.eye(3) for name in self.objects}
        self._origins = {name: p.copy() for name, p in self._positions.items()}
        self._held: dict[str, tuple[str, FloatArray]] = {}
        self._holding: dict[str, str] = {}
        self._grasp_rotation: dict[str, FloatArray] = {}
        self._hands: dict[str, FloatArray] = {}
        self._hand_rotations: dict[str, FloatArray] = {}
        self._velocities: dict[str, FloatArray] = {}
        self._rows: list[tuple[float, float, float]] = [
            (float(p[0]), float(p[1]), float(p[2])) for p in self._positions.values()
        ]
        self.time_s = 0.0
        self.monitor = FactMonitor(
            pizza_facts() if facts is None else facts, self.arms, self.objects, self.regions
        )
        self._facts = self.monitor.facts(self)

    @classmethod
    def of_scene(
        cls, scene: Scene, objects_m: Mapping[str, Sequence[float]], arms: Sequence[str]
    ) -> TeachingWorld:
        """The teaching world of ``scene``'s task: its fact bindings, its objects' shapes and its
        areas, the objects at ``objects_m``."""
        geometries = {n: o.geometry() for n, o in scene.objects.items() if n in objects_m}
        return cls(objects_m, arms, scene.facts, geometries, scene.areas, scene.table_height_m)

    # ------------------------------------------------------------ the physical state

    def position(self, name: str) -> FloatArray:
        """Where object ``name`` is now, shape (3,)."""
        if name not in self._positions:
            raise InputError(f"no object {name!r} (objects: {', '.join(self.objects)})")
        return self._positions[name]

    def rotation(self, name: str) -> FloatArray:
        """Object ``name``'s orientation: upright until a hand turns it."""
        return self._rotations[name]

    def velocity(self, name: str) -> FloatArray:
        """A carried object moves with its hand; a put-down one is still."""
        return self._velocities.get(name, np.zeros(3))

    def geometry(self, name: str) -> Geometry:
        return self._geometries.get(name, Geometry.point())

    def origin(self, name: str) -> FloatArray:
        return self._origins[name]

    def held_by(self, arm: str) -> str | None:
        """The object ``arm`` holds, if any."""
        return self._holding.get(arm)

    def touching(self, first: str, second: str) -> bool:
        """Nothing tells contacts while teaching: ``on`` relies on its gap."""
        return False

    # ------------------------------------------------------------ the demonstration

    def object_rows(self) -> list[tuple[float, float, float]]:
        """All object positions in :attr:`objects` order, as plain tuples (for the arm manager)."""
        return self._rows

    def move_hand(
        self,
        arm: str,
        time_s: float,
        hand_m: Sequence[float],
        rotation: FloatArray | None = None,
    ) -> None:
        """The hand of ``arm`` is at ``hand_m`` (3,), turned by ``rotation`` (3, 3) if known, at
        ``time_s``: carried objects follow, and the timed facts advance."""
        elapsed_s = max(0.0, time_s - self.time_s)
        self.time_s = time_s
        hand = np.asarray(hand_m, dtype=float)
        before = self._hands.get(arm)
        self._hands[arm] = hand
        if rotation is not None:
            self._hand_rotations[arm] = np.asarray(rotation, dtype=float)
        held = self._held.get(arm)
        if held is not None:
            name, offset = held
            position = hand + offset
            if before is not None and elapsed_s > 0.0:
                self._velocities[name] = (position - self._positions[name]) / elapsed_s
            self._positions[name] = position
            self._rows[self.objects.index(name)] = (
                float(position[0]),
                float(position[1]),
                float(position[2]),
            )
            if rotation is not None and arm in self._grasp_rotation:
                self._rotations[name] = self._hand_rotations[arm] @ self._grasp_rotation[arm]
        self.monitor.update(self, elapsed_s)

    def grasp(self, arm: str, name: str) -> None:
        """``arm`` closes its hand on ``name``: it is taken and moves with the hand."""
        hand = self._hands.get(arm)
        offset = np.zeros(3) if hand is None else self.position(name) - hand
        self._held[arm] = (name, offset)
        self._holding[arm] = name
        self._origins[name] = self.position(name).copy()
        hand_rotation = self._hand_rotations.get(arm)
        if hand_rotation is not None:
            self._grasp_rotation[arm] = hand_rotation.T @ self._rotations[name]
        self.observe()

    def release(self, arm: str) -> None:
        """``arm`` opens its hand: what it held stays where it is, or comes to rest on what is
        under it (module docstring)."""
        held = self._held.pop(arm, None)
        self._holding.pop(arm, None)
        self._grasp_rotation.pop(arm, None)
        if held is not None and held[0] in self._holding.values():
            self.observe()  # the other hand still holds it (a handover's giver let go)
            return
        if held is not None:
            self._velocities.pop(held[0], None)
            self._settle(held[0])
        self.observe()

    def _settle(self, name: str) -> None:
        if self.table_height_m is None or name not in self._geometries:
            return
        others = {
            other: (self._positions[other], self._rotations[other], self.geometry(other))
            for other in self.objects
            if other != name and other not in self._holding.values()
        }
        rested = rest_position_m(
            self._positions[name],
            self._rotations[name],
            self.geometry(name),
            others,
            self.table_height_m,
            SETTLE_M,
        )
        if rested is not self._positions[name]:
            self._positions[name] = rested
            self._rows[self.objects.index(name)] = (
                float(rested[0]),
                float(rested[1]),
                float(rested[2]),
            )

    def observe(self) -> None:
        """Read the facts from the state now (at an event: see the module docstring)."""
        self._facts = self.monitor.facts(self)

    def facts(self) -> frozenset[str]:
        """Ground atoms that held at the last event, e.g. ``left.hand.free``,
        ``left.tomato.taken``."""
        return self._facts

    def positions(self) -> dict[str, FloatArray]:
        """Hands (by arm) and objects (by name), shape (3,) each."""
        positions = {name: p.copy() for name, p in self._positions.items()}
        positions.update({arm: hand.copy() for arm, hand in self._hands.items()})
        return positions

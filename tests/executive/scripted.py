"""A world driven by the test, tick by tick: it records starts, and the test ends behaviours."""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import numpy as np

from sas.predicates.binding import HandFacts, default_bindings
from sas.world.protocol import BehaviourSpec, BehaviourStatus, WorldChanges


class ScriptedWorld:
    """Facts and positions the test sets; behaviours run until the test finishes them."""

    def __init__(
        self,
        arms: tuple[str, ...],
        facts: Iterable[str] = (),
        positions: Mapping[str, tuple[float, float, float]] | None = None,
    ) -> None:
        self._arms = arms
        self._facts = set(facts)
        self._positions = {k: np.array(v, dtype=float) for k, v in (positions or {}).items()}
        for arm in arms:
            self._positions.setdefault(arm, np.zeros(3))
        self._added = set(self._facts)
        self._removed: set[str] = set()
        self._moved = set(self._positions)
        self._status = dict.fromkeys(arms, BehaviourStatus.IDLE)
        self._reason = dict.fromkeys(arms, "")
        self.started: list[BehaviourSpec] = []
        self.stopped: list[str] = []
        self.current: dict[str, BehaviourSpec] = {}
        self.time = 0.0

    @property
    def arms(self) -> tuple[str, ...]:
        return self._arms

    @property
    def hand_facts(self) -> HandFacts:
        """A scene's default: ``A.O.taken`` is holding, ``A.hand.free`` a free hand."""
        return default_bindings().hand_facts

    def time_s(self) -> float:
        return self.time

    def facts(self) -> frozenset[str]:
        return frozenset(self._facts)

    def positions(self) -> Mapping[str, np.ndarray]:
        return dict(self._positions)

    def changes(self) -> WorldChanges:
        changes = WorldChanges(
            frozenset(self._added),
            frozenset(self._removed),
            {n: self._positions[n].copy() for n in sorted(self._moved)},
        )
        self._added, self._removed, self._moved = set(), set(), set()
        return changes

    def start(self, behaviour: BehaviourSpec) -> None:
        assert self._status[behaviour.arm] is not BehaviourStatus.RUNNING, "arm already busy"
        self.started.append(behaviour)
        self.current[behaviour.arm] = behaviour
        self._status[behaviour.arm] = BehaviourStatus.RUNNING

    def stop(self, arm: str) -> None:
        self.stopped.append(arm)
        self._status[arm] = BehaviourStatus.IDLE

    def status(self, arm: str) -> BehaviourStatus:
        return self._status[arm]

    def failure_reason(self, arm: str) -> str:
        return self._reason[arm]

    def advance(self, dt_s: float | None) -> None:
        self.time += 1.0 if dt_s is None else dt_s

    # ----------------------------------------------------------------- test controls

    def set(self, add: Iterable[str] = (), remove: Iterable[str] = ()) -> None:
        for fact in add:
            if fact not in self._facts:
                self._facts.add(fact)
                self._added.add(fact)
        for fact in remove:
            if fact in self._facts:
                self._facts.discard(fact)
                self._removed.add(fact)

    def move(self, name: str, position: tuple[float, float, float]) -> None:
        self._positions[name] = np.array(position, dtype=float)
        self._moved.add(name)

    def finish(
        self,
        arm: str,
        add: Iterable[str] = (),
        remove: Iterable[str] = (),
        fail: str | None = None,
    ) -> None:
        self.set(add, remove)
        if fail is None:
            self._status[arm] = BehaviourStatus.SUCCESS
        else:
            self._status[arm] = BehaviourStatus.FAILURE
            self._reason[arm] = fail

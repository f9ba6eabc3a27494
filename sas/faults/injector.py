"""A world with faults: a decorator around any :class:`~sas.world.protocol.World`.

``FaultInjector(world, faults)`` is itself a World, so the executive runs on it unchanged, and
the same faults apply to the symbolic and the MuJoCo world. It fires each timed fault when world
time reaches it (``advance(None)`` stops at a fault's time instead of jumping past it) and:

* handles arms and behaviours itself, through the protocol: a behaviour it fails is stopped on
  the inner world and reported FAILURE with the reason until the arm starts again; a start it
  refuses (arm disabled, object removed or unreachable) fails at once;
* makes physical changes through the world's :class:`~sas.faults.actuator.FaultActuator`;
* hides removed objects from ``positions()`` and ``changes()``;
* offers ``retarget(arm)``: when a fault moves the target of a running reach, the executive has
  one cycle to re-target it online (:mod:`sas.faults.recovery`); a reach that is not re-aimed by
  the next step goes to an empty spot and fails, as a grasp of nothing would.

Every fault that fired is logged in :attr:`FaultInjector.fired` with its world time and effect.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from sas.errors import InputError
from sas.faults.actuator import FaultActuator, actuator_for
from sas.faults.spec import (
    ArmDisabled,
    Fault,
    ObjectDropped,
    ObjectMoved,
    ObjectRemoved,
    Unreachable,
    fault_str,
)
from sas.predicates.binding import HandFacts
from sas.world.protocol import BehaviourSpec, BehaviourStatus, World, WorldChanges


@dataclass(frozen=True)
class FiredFault:
    """A fault that happened: when (world time, s) and what it did."""

    fault: Fault
    time_s: float
    effect: str


class FaultInjector:
    """``world`` with ``faults`` (see the module docstring); a World itself."""

    def __init__(
        self, world: World, faults: Sequence[Fault], actuator: FaultActuator | None = None
    ) -> None:
        self.inner = world
        self.actuator = actuator if actuator is not None else actuator_for(world)
        self.faults = tuple(faults)
        self._check_names()
        self._pending: list[Fault] = sorted(
            (f for f in self.faults if not isinstance(f, Unreachable)), key=lambda f: f.at_s
        )
        self._unreachable = {f.obj for f in self.faults if isinstance(f, Unreachable)}
        self._removed: dict[str, str] = {}
        self._disabled: dict[str, str] = {}
        self._failed: dict[str, str] = {}
        self._running: dict[str, BehaviourSpec] = {}
        self._stale: dict[str, str] = {}
        self._stale_seen: set[str] = set()
        #: Arms whose failure the executive has not read yet: time must not jump past it.
        self._unread: set[str] = set()
        self.fired: list[FiredFault] = [
            FiredFault(f, 0.0, f"no arm reaches {f.obj}")
            for f in self.faults
            if isinstance(f, Unreachable)
        ]
        self._fire_due()

    # -------------------------------------------------------------------- World protocol

    @property
    def arms(self) -> tuple[str, ...]:
        return self.inner.arms

    @property
    def hand_facts(self) -> HandFacts:
        return self.inner.hand_facts

    def time_s(self) -> float:
        return self.inner.time_s()

    def facts(self) -> frozenset[str]:
        return self.inner.facts()

    def positions(self) -> Mapping[str, np.ndarray]:
        return {n: p for n, p in self.inner.positions().items() if n not in self._removed}

    def changes(self) -> WorldChanges:
        changes = self.inner.changes()
        self._stale_seen.update(self._stale)
        if not self._removed:
            return changes
        shown = {n: p for n, p in changes.positions_m.items() if n not in self._removed}
        return WorldChanges(changes.facts_added, changes.facts_removed, shown)

    def start(self, behaviour: BehaviourSpec) -> None:
        arm = behaviour.arm
        self._failed.pop(arm, None)
        self._stale.pop(arm, None)
        self._running[arm] = behaviour
        reason = self._refusal(behaviour)
        if reason:
            self._failed[arm] = reason
            self._unread.add(arm)
            return
        self.inner.start(behaviour)

    def stop(self, arm: str) -> None:
        self._unread.discard(arm)
        self._failed.pop(arm, None)
        self._stale.pop(arm, None)
        self._running.pop(arm, None)
        self.inner.stop(arm)

    def status(self, arm: str) -> BehaviourStatus:
        self._unread.discard(arm)
        if arm in self._failed:
            return BehaviourStatus.FAILURE
        return self.inner.status(arm)

    def failure_reason(self, arm: str) -> str:
        return self._failed.get(arm) or self.inner.failure_reason(arm)

    def advance(self, dt_s: float | None) -> None:
        for arm in [a for a in self._stale if a in self._stale_seen]:
            self._fail_arm(arm, self._stale[arm] + ", and the reach was not re-targeted")
        if dt_s is None:
            self._advance_to_event()
        else:
            if dt_s < 0:
                raise ValueError(f"dt_s must not be negative, not {dt_s}")
            end_s = self.time_s() + dt_s
            for time_s in self._fault_times(end_s):
                self._step_to(time_s)
                self._fire_due()
            self._step_to(end_s)
        self._fire_due()

    # --------------------------------------------------------------- extra operations

    def next_event_s(self) -> float | None:
        """The earlier of the inner world's next event and the next pending fault."""
        times = self._fault_times()[:1]
        inner_next = getattr(self.inner, "next_event_s", None)
        inner_time = inner_next() if callable(inner_next) else None
        if inner_time is not None:
            times.append(float(inner_time))
        return min(times) if times else None

    def retarget(self, arm: str) -> None:
        """Re-aim the reach running on ``arm`` at where its target is now."""
        self._stale.pop(arm, None)
        self._stale_seen.discard(arm)
        inner_retarget = getattr(self.inner, "retarget", None)
        if callable(inner_retarget):
            inner_retarget(arm)

    def is_removed(self, name: str) -> bool:
        """Whether object ``name`` has left the scene."""
        return name in self._removed

    # -------------------------------------------------------------------------- inside

    def _check_names(self) -> None:
        objects = set(self.inner.positions()) - set(self.inner.arms)
        for fault in self.faults:
            if isinstance(fault, ArmDisabled):
                if fault.arm not in self.inner.arms:
                    arms = ", ".join(self.inner.arms)
                    raise InputError(f"{fault_str(fault)}: no arm {fault.arm} (arms: {arms})")
            elif fault.obj not in objects:
                names = ", ".join(sorted(objects))
                raise InputError(f"{fault_str(fault)}: no object {fault.obj} (objects: {names})")

    def _advance_to_event(self) -> None:
        inner_next = getattr(self.inner, "next_event_s", None)
        inner_time = inner_next() if callable(inner_next) else None
        if self._unread:  # one cycle for the executive to read the failures, then on
            self._unread.clear()
            return
        fault_times = self._fault_times()
        if fault_times and inner_time is not None and fault_times[0] < inner_time:
            self._step_to(fault_times[0])
        else:
            self.inner.advance(None)

    def _fault_times(self, before_s: float = float("inf")) -> list[float]:
        """Times of pending faults after now and before ``before_s``, in order (a drop that
        is due but waits for a hand to hold its object does not count)."""
        now = self.time_s()
        return sorted({f.at_s for f in self._pending if now < f.at_s < before_s})

    def _step_to(self, time_s: float) -> None:
        now = self.inner.time_s()
        if time_s > now:
            self.inner.advance(time_s - now)

    def _fire_due(self) -> None:
        now = self.time_s()
        kept: list[Fault] = []
        for fault in self._pending:
            if fault.at_s > now or not self._fire(fault, now):
                kept.append(fault)
        self._pending = kept

    def _fire(self, fault: Fault, now: float) -> bool:
        """Make ``fault`` happen; False if it must wait (a drop while no hand holds it)."""
        if isinstance(fault, ObjectMoved):
            effect = self._move(fault, now)
        elif isinstance(fault, ObjectDropped):
            holder = self._holder(fault.obj)
            if holder is None:
                return False
            self.actuator.drop_object(holder, fault.obj)
            effect = f"{fault.obj} slipped from the {holder} hand at {now:.2f} s"
            self._fail_users(fault.obj, effect)
        elif isinstance(fault, ArmDisabled):
            effect = f"{fault.arm} arm disabled at {now:.2f} s"
            self._disabled[fault.arm] = effect
            if self.inner.status(fault.arm) is BehaviourStatus.RUNNING:
                self._fail_arm(fault.arm, effect)
        elif isinstance(fault, ObjectRemoved):
            effect = self._remove(fault, now)
        else:
            return True
        self.fired.append(FiredFault(fault, now, effect))
        return True

    def _move(self, fault: ObjectMoved, now: float) -> str:
        if self._holder(fault.obj) is not None or fault.obj in self._removed:
            return f"{fault.obj} not moved: it is in a hand or gone"
        self.actuator.move_object(fault.obj, np.array(fault.to_m))
        effect = f"{fault.obj} moved at {now:.2f} s"
        for arm, spec in self._running.items():
            if spec.target == fault.obj and self.inner.status(arm) is BehaviourStatus.RUNNING:
                self._stale[arm] = f"{effect} while the {arm} arm reached for it"
                self._stale_seen.discard(arm)
        return effect

    def _remove(self, fault: ObjectRemoved, now: float) -> str:
        effect = f"{fault.obj} was removed from the scene at {now:.2f} s"
        holder = self._holder(fault.obj)
        if holder is not None:
            self.actuator.drop_object(holder, fault.obj)
        self.actuator.remove_object(fault.obj)
        self._removed[fault.obj] = effect
        self._fail_users(fault.obj, effect)
        return effect

    def _fail_users(self, obj: str, reason: str) -> None:
        for arm, spec in list(self._running.items()):
            uses = obj in spec.objects or spec.target == obj
            if uses and self.inner.status(arm) is BehaviourStatus.RUNNING:
                self._fail_arm(arm, reason)

    def _fail_arm(self, arm: str, reason: str) -> None:
        self.inner.stop(arm)
        self._failed[arm] = reason
        self._unread.add(arm)
        self._stale.pop(arm, None)
        self._stale_seen.discard(arm)

    def _refusal(self, spec: BehaviourSpec) -> str:
        if spec.arm in self._disabled:
            return self._disabled[spec.arm]
        for name in (*spec.objects, spec.target):
            if name is not None and name in self._removed:
                return self._removed[name]
        target = spec.target
        if target in self._unreachable and self._holder(target) != spec.arm:
            return f"{spec.arm} cannot reach {target}: out of the workspace (IK fails)"
        return ""

    def _holder(self, obj: str | None) -> str | None:
        if obj is None:
            return None
        facts = self.inner.facts()
        for arm in self.inner.arms:
            if self.inner.hand_facts.holding_fact(arm, obj) in facts:
                return arm
        return None

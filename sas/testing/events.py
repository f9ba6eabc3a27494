"""World events to inject into a symbolic world while an executive runs it."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sas.world.symbolic import SymbolicWorld


@dataclass(frozen=True)
class MoveObject:
    """At ``time_s``, someone moves object ``name`` to ``position_m`` (unless a hand holds it)."""

    time_s: float
    name: str
    position_m: tuple[float, float, float]


@dataclass(frozen=True)
class DisableArm:
    """At ``time_s``, arm ``arm`` breaks down: its behaviour fails, and every later one."""

    time_s: float
    arm: str


@dataclass(frozen=True)
class FailBehaviour:
    """At ``time_s``, the behaviour running on ``arm`` (if any) fails, mid-task (a slip, a
    lost grip); the arm works on."""

    time_s: float
    arm: str


WorldEvent = MoveObject | DisableArm | FailBehaviour


def apply_event(world: SymbolicWorld, event: WorldEvent) -> None:
    """Make ``event`` happen in ``world`` now."""
    if isinstance(event, MoveObject):
        world.move_object(event.name, np.array(event.position_m))
    elif isinstance(event, DisableArm):
        world.disable_arm(event.arm, f"{event.arm} arm disabled at {event.time_s:.2f} s")
    else:
        world.fail_behaviour(event.arm, f"{event.arm} slipped at {event.time_s:.2f} s")

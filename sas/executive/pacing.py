"""A run held to a chosen multiple of real time, for watching it (``sas run --pace``).

A simulated run goes as fast as the machine allows (the pizza at about 25x real time), which
is what experiments and tests want and what a person watching the live page cannot follow.
:class:`Pacer` sleeps after a cycle whose world time ran ahead of ``factor`` times the wall
time since the first cycle. It only waits, so the run and its trace are the same as unpaced.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field


@dataclass
class Pacer:
    """Keeps ``world_time_s`` at most ``factor`` times real time; call it after every cycle."""

    factor: float
    world_time_s: Callable[[], float]
    clock: Callable[[], float] = time.monotonic
    sleep: Callable[[float], None] = time.sleep
    _start: tuple[float, float] | None = field(default=None, init=False, repr=False)

    def __post_init__(self) -> None:
        if not (self.factor > 0 and math.isfinite(self.factor)):
            raise ValueError(f"a pace must be a positive number, not {self.factor!r}")

    def __call__(self) -> None:
        now, world_s = self.clock(), self.world_time_s()
        if self._start is None:
            self._start = (now, world_s)
            return
        wall_0, world_0 = self._start
        ahead_s = (world_s - world_0) / self.factor - (now - wall_0)
        if ahead_s > 0:
            self.sleep(ahead_s)

"""Executive-side recovery that the executive cycle itself does not do: online re-targeting.

The other recoveries live in the executive: a behaviour that fails (arm disabled, target
unreachable, object removed) climbs to its alternatives group, whose other arm's instance then
competes (the group's instance commitment is released); a task whose context is lost (a bottle
slipped from the hand after its take) restarts, at most ``max_restarts`` times
(:mod:`sas.wm.alive`); with ``keep_going`` the rest of the root task goes on.

:class:`Retargeter` watches each cycle's moved positions: when the target of a running reach
moved (and no hand carries it), it asks the world to re-aim the reach at where the target is now,
as a dynamical system whose attractor follows the object (paper Sec. II-A: stable DSs "can
quickly react" to changes in the scene). Worlds that can re-aim offer ``retarget(arm)``
(:class:`Retargetable`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Protocol, runtime_checkable

import numpy as np

from sas.executive.executive import Executive
from sas.executive.report import CycleReport

#: A target must move by more than this (metres) before a reach is re-aimed: a bottle nudged by
#: a finger is no new target.
RETARGET_TOLERANCE_M = 0.01


@runtime_checkable
class Retargetable(Protocol):
    """A world that can re-aim the behaviour running on an arm at its target's new position."""

    def retarget(self, arm: str) -> None: ...


class Retargeter:
    """Re-aims running reaches whose target moved; :meth:`after` runs after every cycle."""

    def __init__(self, executive: Executive) -> None:
        self.executive = executive
        world = executive.world
        self._world = world if isinstance(world, Retargetable) else None
        self.retargets: list[tuple[float, str, str]] = []
        #: Node id of a running reach -> where its target was when it was last aimed at (m).
        self._aimed_at: dict[int, np.ndarray] = {}

    def after(self, report: CycleReport) -> None:
        """Look at the cycle's moved positions and re-aim what must be re-aimed."""
        if self._world is None:
            return
        running = self.executive.running()
        for node_id in [n for n in self._aimed_at if n not in running.values()]:
            del self._aimed_at[node_id]
        if report.started:
            positions = self.executive.world.positions()
            for started in report.started:
                if started.target is not None and started.target in positions:
                    self._aimed_at[started.node_id] = np.asarray(
                        positions[started.target], dtype=float
                    )
        if not report.inputs.positions_m or not self._aimed_at:
            return
        moved = _moved(report)
        facts = self.executive.facts()
        for arm, node_id in running.items():
            spec = self.executive.wm[node_id].spec
            target = spec.target if spec is not None else None
            if target is None or target not in moved or node_id not in self._aimed_at:
                continue
            if self.executive.world.hand_facts.holding_fact(arm, target) in facts:
                continue  # carried by its own hand: it moves with the reach
            position = moved[target]
            if np.linalg.norm(position - self._aimed_at[node_id]) > RETARGET_TOLERANCE_M:
                self._world.retarget(arm)
                self._aimed_at[node_id] = position
                self.retargets.append((report.time_s, arm, target))


def _moved(report: CycleReport) -> Mapping[str, np.ndarray]:
    """The cycle's moved positions by name, whichever shape the report keeps them in."""
    positions = report.inputs.positions_m
    pairs = positions.items() if isinstance(positions, Mapping) else positions
    return {name: np.asarray(p, dtype=float) for name, p in pairs}

"""The life cycle of a behaviour running on one arm, made explicit as in py_trees.

A world turns each :class:`~sas.world.protocol.BehaviourSpec` it is asked to start into a
:class:`Behaviour`: :meth:`Behaviour.initialise` once when it starts, :meth:`Behaviour.update`
every step until it returns SUCCESS or FAILURE, and :meth:`Behaviour.terminate` once when it ends
or is stopped. The symbolic world's timed actions and the MuJoCo world's controllers are both
behaviours, so a world's own loop reads the same for both.
"""

from __future__ import annotations

import abc

from sas.world.protocol import BehaviourSpec, BehaviourStatus


class Behaviour(abc.ABC):
    """One concrete behaviour executing on an arm."""

    def __init__(self, spec: BehaviourSpec) -> None:
        self.spec = spec
        self.status = BehaviourStatus.IDLE
        self.failure_reason = ""

    @abc.abstractmethod
    def initialise(self, time_s: float) -> None:
        """Prepare to run, at world time ``time_s``."""

    @abc.abstractmethod
    def update(self, time_s: float) -> BehaviourStatus:
        """Progress to world time ``time_s`` and return RUNNING, SUCCESS or FAILURE."""

    @abc.abstractmethod
    def terminate(self, status: BehaviourStatus) -> None:
        """Clean up after ending with ``status`` (IDLE when stopped from outside)."""

    def tick(self, time_s: float) -> BehaviourStatus:
        """Initialise on the first tick, update, and terminate once the behaviour has ended."""
        if self.status is BehaviourStatus.IDLE:
            self.initialise(time_s)
            self.status = BehaviourStatus.RUNNING
        if self.status is BehaviourStatus.RUNNING:
            self.status = self.update(time_s)
            if self.status is not BehaviourStatus.RUNNING:
                self.terminate(self.status)
        return self.status

    def fail(self, reason: str) -> None:
        """End now with FAILURE for ``reason`` (e.g. the arm was disabled)."""
        if self.status in (BehaviourStatus.IDLE, BehaviourStatus.RUNNING):
            self.status = BehaviourStatus.FAILURE
            self.failure_reason = reason
            self.terminate(BehaviourStatus.FAILURE)

    def stop(self) -> None:
        """Stop from outside: terminate with IDLE if still running."""
        if self.status is BehaviourStatus.RUNNING:
            self.terminate(BehaviourStatus.IDLE)
        self.status = BehaviourStatus.IDLE

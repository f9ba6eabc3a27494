"""The symbolic discrete-event world, also reachable as ``sas.sim.symbolic`` (see sas.world)."""

from sas.world.symbolic import SymbolicWorld, TimedAction, from_request

__all__ = ["SymbolicWorld", "TimedAction", "from_request"]

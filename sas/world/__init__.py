"""Worlds the executive runs on: the :class:`World` protocol, scenes as data, the symbolic world."""

from sas.world.protocol import BehaviourSpec, BehaviourStatus, World, WorldChanges

__all__ = ["BehaviourSpec", "BehaviourStatus", "World", "WorldChanges"]

"""Worlds the executive runs on: the :class:`World` protocol, the symbolic world, worlds by name."""

from sas.world.protocol import BehaviourSpec, BehaviourStatus, World, WorldChanges

__all__ = ["BehaviourSpec", "BehaviourStatus", "World", "WorldChanges"]

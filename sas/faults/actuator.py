"""The physical side of a fault: what a world must let the injector do to its objects.

The :class:`~sas.faults.injector.FaultInjector` handles arms and behaviours itself, through the
:class:`~sas.world.protocol.World` protocol (stop a behaviour, report it failed, refuse a start),
so those faults need nothing from the world. Moving, dropping and removing an object are
physical, and each world does them its own way: a :class:`FaultActuator` per world kind, found by
:func:`actuator_for` from the world's class through :data:`ACTUATORS` (imported on demand, so the
symbolic world never loads MuJoCo).
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable
from typing import Protocol, cast

import numpy as np

from sas.errors import InputError
from sas.world.protocol import World
from sas.world.symbolic import SymbolicWorld


class FaultActuator(Protocol):
    """Physical changes a fault makes to a world's objects."""

    def move_object(self, name: str, position_m: np.ndarray) -> None:
        """Put object ``name`` at ``position_m`` (metres, shape (3,)); no effect if held."""
        ...

    def drop_object(self, arm: str, name: str) -> None:
        """Let object ``name`` fall from the hand of ``arm`` onto the table below it."""
        ...

    def remove_object(self, name: str) -> None:
        """Take object ``name`` (in no hand) out of the scene."""
        ...


class SymbolicActuator:
    """Faults on a :class:`~sas.world.symbolic.SymbolicWorld`, through its outside events.

    A drop makes the holding fact false (the scene's ``held`` binding, ``A.O.taken`` in the
    pizza scene: the world sets the object on the table under the hand) and gives the arm back
    the facts it had at the start (``A.hand.free`` in the pizza scene). A
    removed object needs nothing here: the injector hides it and refuses behaviours that use it.
    """

    def __init__(self, world: SymbolicWorld) -> None:
        self.world = world

    def move_object(self, name: str, position_m: np.ndarray) -> None:
        self.world.move_object(name, position_m)

    def drop_object(self, arm: str, name: str) -> None:
        holding = self.world.hand_facts.holding_fact(arm, name)
        if holding is not None:
            self.world.set_fact(holding, False)
        for fact in self.world.scene.arms[arm].facts:
            self.world.set_fact(fact.replace("{A}", arm), True)

    def remove_object(self, name: str) -> None:
        """Nothing to do: the symbolic world has no physics that the object could disturb."""


#: World class ("module.Class") -> "module:function" building its actuator from the world.
ACTUATORS: dict[str, str] = {
    "sas.world.symbolic.SymbolicWorld": "sas.faults.actuator:SymbolicActuator",
    "sas.sim.mujoco_world.MujocoWorld": "sas.faults.mujoco_actuator:MujocoActuator",
}


def actuator_for(world: World) -> FaultActuator:
    """The actuator of ``world``'s kind (its class or a base class in :data:`ACTUATORS`)."""
    for cls in type(world).__mro__:
        entry = ACTUATORS.get(f"{cls.__module__}.{cls.__qualname__}")
        if entry is not None:
            module_name, function_name = entry.split(":")
            # an attribute name made afresh would stay in CPython's type attribute cache
            # (keyed by the name's address) after the run: the soak's slow memory growth
            factory = cast(
                Callable[[World], FaultActuator],
                getattr(importlib.import_module(module_name), sys.intern(function_name)),
            )
            return factory(world)
    kinds = ", ".join(ACTUATORS)
    raise InputError(f"cannot inject faults into a {type(world).__name__} (worlds: {kinds})")

"""Worlds by name, for ``sas run --world NAME``: a table of factories imported on demand.

Each entry maps a world name to ``"module:function"``; the function takes a
:class:`WorldRequest` and returns a :class:`~sas.world.protocol.World`. Modules are imported
only when their world is asked for, so ``sas run --world symbolic`` never loads MuJoCo. To add
a world, add one line to :data:`WORLD_FACTORIES`.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import cast

from sas.errors import InputError
from sas.ltm import LTM
from sas.scene import Scene
from sas.world.protocol import World

#: World name -> "module:function" building it from a WorldRequest.
WORLD_FACTORIES: dict[str, str] = {
    "symbolic": "sas.world.symbolic:from_request",
    "mujoco": "sas.sim.factory:from_request",
}


@dataclass(frozen=True)
class WorldRequest:
    """What a world is built from: the LTM to run, the scene, the seed of the trial and, if
    given, the arms the run may use (None: all) and the one table area every bottle stands in
    (None: the world's own layout; the paper's single-arm trials, in worlds that draw their
    objects)."""

    ltm: LTM
    scene: Scene
    seed: int
    arms: tuple[str, ...] | None = None
    bottle_area: str | None = None


def world_names() -> tuple[str, ...]:
    """Names accepted by :func:`make_world`."""
    return tuple(WORLD_FACTORIES)


def make_world(name: str, request: WorldRequest) -> World:
    """Build the world called ``name``; :class:`InputError` naming the choices if unknown."""
    if name not in WORLD_FACTORIES:
        raise InputError(f"unknown world {name!r} (worlds: {', '.join(WORLD_FACTORIES)})")
    module_name, function_name = WORLD_FACTORIES[name].split(":")
    factory = cast(
        Callable[[WorldRequest], World],
        getattr(importlib.import_module(module_name), function_name),
    )
    return factory(request)

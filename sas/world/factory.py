"""Worlds by name, for ``sas run --world NAME``: factories registered by name, imported on demand.

A world's factory is a callable that takes a :class:`WorldRequest` and returns a
:class:`~sas.world.protocol.World`: a function, or a class's ``from_request``. The shipped
ones are :data:`WORLD_FACTORIES` (also declared as entry points of the group ``sas.worlds`` in
``pyproject.toml``); a user adds one without editing the library by declaring an entry point of
that group in a package of their own (:mod:`sas.plugins`, docs/architecture.md). Modules are
imported only when their world is asked for, so ``sas run --world symbolic`` never loads MuJoCo.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from sas.errors import InputError
from sas.ltm import LTM
from sas.plugins import WORLD_GROUP, load, registered
from sas.scene import Scene
from sas.world.protocol import World

#: The shipped worlds: name -> "module:function" building it from a WorldRequest.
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
    """Names accepted by :func:`make_world`: the shipped worlds, then those registered."""
    return tuple(registered(WORLD_GROUP, WORLD_FACTORIES))


def make_world(name: str, request: WorldRequest) -> World:
    """Build the world called ``name``; :class:`InputError` naming the choices if unknown, or
    if what is registered under that name is not a factory of worlds."""
    return world_factory(name).build(request)


@dataclass(frozen=True)
class WorldFactory:
    """The factory of one world name, found and imported: :meth:`build` makes its worlds.
    Finding it reads every installed distribution's entry points (~20 ms), so a process that
    builds many worlds of one name (an experiment's trial worker) may keep it."""

    name: str
    target: str
    factory: Callable[[WorldRequest], object]

    def build(self, request: WorldRequest) -> World:
        """A world of ``request``; :class:`InputError` if the factory returned something else."""
        world = self.factory(request)
        if not isinstance(world, World):
            raise InputError(
                f"world {self.name!r}: {self.target} returned a {type(world).__name__}, "
                "which is not a World (sas.world.protocol)"
            )
        return world


def world_factory(name: str) -> WorldFactory:
    """The factory of the world called ``name`` (see :func:`make_world` for the errors)."""
    worlds = registered(WORLD_GROUP, WORLD_FACTORIES)
    if name not in worlds:
        raise InputError(f"unknown world {name!r} (worlds: {', '.join(worlds)})")
    factory = load(WORLD_GROUP, worlds[name])
    if not callable(factory):
        raise InputError(f"world {name!r}: {worlds[name].target} is not callable")
    return WorldFactory(name, worlds[name].target, factory)

"""The MuJoCo physics as the predicate library's :class:`~sas.predicates.state.PhysicalState`.

Poses and velocities are read from the bodies' frames (``xpos``, ``xmat``; the linear velocity
of the body's frame origin, in the world frame), contacts from MuJoCo's active contacts, what
each arm holds from the grasp welds (:class:`~sas.sim.kitchen.KitchenSim` keeps them) and an
object's origin is where it stood when it was last grasped (at the start, if it never was).
Nothing here depends on the pizza: any scene whose objects are bodies gives its names, bodies
and geometries.
"""

from __future__ import annotations

from collections.abc import Mapping

import mujoco
import numpy as np

from sas.arrays import FloatArray
from sas.predicates.state import Geometry, Region


class BodyState:
    """The physical state of the named bodies of ``model`` and ``data`` (live: it reads the
    physics when asked, and ``holding`` and ``origins`` are the owner's own dictionaries)."""

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        bodies: Mapping[str, int],
        geometries: Mapping[str, Geometry],
        arms: tuple[str, ...],
        holding: Mapping[str, str],
        origins: Mapping[str, FloatArray],
        regions: Mapping[str, Region],
    ) -> None:
        self.model = model
        self.data = data
        self._bodies = dict(bodies)
        self._geometries = dict(geometries)
        self._arms = arms
        self._holding = holding
        self._origins = origins
        self._regions = regions
        self._objects = tuple(bodies)
        self._velocity = np.zeros(6)
        # views of the data's arrays (they stay put): the attributes build a view on every read;
        # the frames' rotations as (nbody, 3, 3), so that one is a single index, not a reshape
        self._xpos = data.xpos
        self._xmat = data.xmat.reshape(-1, 3, 3)

    @property
    def arms(self) -> tuple[str, ...]:
        return self._arms

    @property
    def objects(self) -> tuple[str, ...]:
        return self._objects

    @property
    def regions(self) -> Mapping[str, Region]:
        return self._regions

    def position(self, name: str) -> FloatArray:
        return self._xpos[self._bodies[name]]

    def rotation(self, name: str) -> FloatArray:
        return self._xmat[self._bodies[name]]

    def velocity(self, name: str) -> FloatArray:
        mujoco.mj_objectVelocity(
            self.model, self.data, mujoco.mjtObj.mjOBJ_BODY, self._bodies[name], self._velocity, 0
        )
        return self._velocity[3:].copy()

    def geometry(self, name: str) -> Geometry:
        found = self._geometries.get(name)
        return Geometry.point() if found is None else found

    def origin(self, name: str) -> FloatArray:
        found = self._origins.get(name)
        return self.position(name) if found is None else found

    def held_by(self, arm: str) -> str | None:
        return self._holding.get(arm)

    def touching(self, first: str, second: str) -> bool:
        bodies = {self._bodies[first], self._bodies[second]}
        geom_body = self.model.geom_bodyid
        for k in range(self.data.ncon):
            contact = self.data.contact[k]
            pair = {int(geom_body[contact.geom1]), int(geom_body[contact.geom2])}
            if pair == bodies:
                return True
        return False

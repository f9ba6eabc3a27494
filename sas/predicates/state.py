"""The small state the predicates read, and the geometry of an object.

:class:`PhysicalState` is what a world must offer for its facts to come from the predicate
library: the arms and objects, each object's pose, velocity, geometry and origin (where it was
last taken from), which object each arm holds, whether two objects touch, and the named regions
(areas) of the table. The MuJoCo kitchen implements it on its physics and the teaching world on
the demonstrated hand; :class:`Snapshot` is a plain one, for tests and for users' own worlds.

Frames: the robot base frame (metres), z up. A rotation is the (3, 3) matrix whose columns are
the object's axes in that frame; an object's own z axis is its "up" (a bottle's axis, a
container's opening).
"""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from sas.arrays import FloatArray


class ShapeKind(enum.Enum):
    """The shapes the predicates know: solids, an open container (walls and a floor, open at
    the top) and a flat plate or tray."""

    BOX = "box"
    CYLINDER = "cylinder"
    SPHERE = "sphere"
    CONTAINER = "container"
    PLATE = "plate"


#: Shapes whose cross-section across their own z axis is a disc.
ROUND = (ShapeKind.CYLINDER, ShapeKind.SPHERE, ShapeKind.PLATE)


@dataclass(frozen=True)
class Geometry:
    """An object's shape: half extents along its own axes (m; a round shape's x and y half
    extents are its radius) and, for a container, the thickness of its walls and floor."""

    kind: ShapeKind
    half_m: tuple[float, float, float]
    wall_m: float = 0.0

    @classmethod
    def cylinder(cls, radius_m: float, height_m: float) -> Geometry:
        return cls(ShapeKind.CYLINDER, (radius_m, radius_m, height_m / 2))

    @classmethod
    def plate(cls, radius_m: float, thickness_m: float) -> Geometry:
        return cls(ShapeKind.PLATE, (radius_m, radius_m, thickness_m / 2))

    @classmethod
    def box(cls, size_m: tuple[float, float, float]) -> Geometry:
        return cls(ShapeKind.BOX, (size_m[0] / 2, size_m[1] / 2, size_m[2] / 2))

    @classmethod
    def sphere(cls, radius_m: float) -> Geometry:
        return cls(ShapeKind.SPHERE, (radius_m, radius_m, radius_m))

    @classmethod
    def container(cls, size_m: tuple[float, float, float], wall_m: float) -> Geometry:
        return cls(ShapeKind.CONTAINER, (size_m[0] / 2, size_m[1] / 2, size_m[2] / 2), wall_m)

    @classmethod
    def point(cls) -> Geometry:
        """No extent: what a world that knows only where an object is can say of it."""
        return cls(ShapeKind.SPHERE, (0.0, 0.0, 0.0))

    def vertical_half_m(self, rotation: FloatArray) -> float:
        """Half the object's extent along the world's z axis, turned by ``rotation``."""
        hx, hy, hz = self.half_m
        if self.kind is ShapeKind.SPHERE:
            return hx
        if self.kind in ROUND:
            cos_tilt = min(1.0, abs(float(rotation[2, 2])))
            return cos_tilt * hz + math.sqrt(1.0 - cos_tilt * cos_tilt) * hx
        return float(abs(rotation[2, 0]) * hx + abs(rotation[2, 1]) * hy + abs(rotation[2, 2]) * hz)

    def covers(self, local_xy: FloatArray) -> bool:
        """Whether a point given in the object's own frame (x, y) lies over its footprint."""
        x, y = abs(float(local_xy[0])), abs(float(local_xy[1]))
        if self.kind in ROUND:
            return math.hypot(x, y) <= self.half_m[0]
        return x <= self.half_m[0] and y <= self.half_m[1]


class Region(Protocol):
    """A named part of the table (an area of the scene)."""

    def contains(self, position_m: np.ndarray) -> bool:
        """Whether a position (3,) lies over the region."""
        ...


class PhysicalState(Protocol):
    """What the predicates read (see the module docstring)."""

    @property
    def arms(self) -> tuple[str, ...]: ...

    @property
    def objects(self) -> tuple[str, ...]: ...

    @property
    def regions(self) -> Mapping[str, Region]: ...

    def position(self, name: str) -> FloatArray:
        """Centre of object ``name``, (3,) m."""
        ...

    def rotation(self, name: str) -> FloatArray:
        """Orientation of object ``name``, (3, 3)."""
        ...

    def velocity(self, name: str) -> FloatArray:
        """Linear velocity of object ``name``, (3,) m/s."""
        ...

    def geometry(self, name: str) -> Geometry: ...

    def origin(self, name: str) -> FloatArray:
        """Where object ``name`` stood when it was last taken (its start if never), (3,) m."""
        ...

    def held_by(self, arm: str) -> str | None:
        """The object ``arm`` holds, ``None`` if its hand is free."""
        ...

    def touching(self, first: str, second: str) -> bool:
        """Whether the two objects are in contact (``False`` where nothing can tell)."""
        ...


def _zeros() -> dict[str, FloatArray]:
    return {}


@dataclass
class Snapshot:
    """A :class:`PhysicalState` held as plain data. Missing rotations are upright, missing
    velocities zero, missing geometry a point, a missing origin the current position."""

    positions: dict[str, FloatArray]
    arms: tuple[str, ...] = ()
    rotations: dict[str, FloatArray] = field(default_factory=_zeros)
    velocities: dict[str, FloatArray] = field(default_factory=_zeros)
    geometries: dict[str, Geometry] = field(default_factory=dict)
    origins: dict[str, FloatArray] = field(default_factory=_zeros)
    holding: dict[str, str] = field(default_factory=dict)
    contacts: frozenset[frozenset[str]] = frozenset()
    regions: Mapping[str, Region] = field(default_factory=dict)

    @property
    def objects(self) -> tuple[str, ...]:
        return tuple(self.positions)

    def position(self, name: str) -> FloatArray:
        return self.positions[name]

    def rotation(self, name: str) -> FloatArray:
        return self.rotations.get(name, np.eye(3))

    def velocity(self, name: str) -> FloatArray:
        return self.velocities.get(name, np.zeros(3))

    def geometry(self, name: str) -> Geometry:
        return self.geometries.get(name, Geometry.point())

    def origin(self, name: str) -> FloatArray:
        return self.origins.get(name, self.positions[name])

    def held_by(self, arm: str) -> str | None:
        return self.holding.get(arm)

    def touching(self, first: str, second: str) -> bool:
        return frozenset((first, second)) in self.contacts

"""The synthetic teacher's hand path, built move by move: the pen the motion templates draw with.

The path is planned in the robot scene as a chain of minimum-jerk moves (bell-shaped speed,
``10s^3 - 15s^4 + 6s^5``) between via points, each arched upwards just enough that the hand
(and a carried object's bottom) passes every proximity sphere it is not meant to enter, with
pauses, and orientations slerped along the same phase. Durations and small offsets vary per
seed (:meth:`HandPath.duration`, :meth:`HandPath.jitter`). The objects' shapes
(:class:`~sas.predicates.state.Geometry`) say how far a carried one reaches below the hand and
where a released one comes to rest.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from sas.arrays import FloatArray
from sas.errors import SasError
from sas.predicates.state import Geometry
from sas.predicates.support import rest_position_m
from sas.primitives.rotations import rotation_about_axis, slerp_matrices
from sas.teaching.events import Command, CommandKind
from sas.teaching.scene import TeachingScene

FRAME_RATE_HZ = 100.0
Z_AXIS = np.array([0.0, 0.0, 1.0])
#: The highest arch (m) a move may take to clear the spheres in its way.
MAX_ARCH_M = 0.42
#: A released object whose bottom is at most this far above the surface under it stays there.
SETTLE_M = 0.01


@dataclass
class Pose:
    position: FloatArray
    rotation: FloatArray


@dataclass
class HandPath:
    """One arm's hand path at 100 Hz, the commands along it and where each object is."""

    arm: str
    scene: TeachingScene
    rng: np.random.Generator
    clearance_m: float
    pose: Pose
    geometries: Mapping[str, Geometry] = field(default_factory=dict)
    table_height_m: float | None = None
    positions: list[FloatArray] = field(default_factory=list)
    rotations: list[FloatArray] = field(default_factory=list)
    commands: list[Command] = field(default_factory=list)
    held: str | None = None
    held_offset: FloatArray = field(default_factory=lambda: np.zeros(3))
    object_tracks: dict[str, list[FloatArray]] = field(default_factory=dict)
    placed: dict[str, FloatArray] = field(default_factory=dict)
    #: What the hand held at each sample (the two-hand teacher merges the object tracks by it).
    held_log: list[str | None] = field(default_factory=list)

    @property
    def sign(self) -> float:
        return 1.0 if self.arm == "left" else -1.0

    @property
    def now_s(self) -> float:
        return len(self.positions) / FRAME_RATE_HZ

    def where(self, name: str) -> FloatArray:
        """Where object ``name`` stands now (its scene position until it was moved)."""
        return self.placed.get(name, self.scene.position(name))

    def geometry(self, name: str) -> Geometry:
        """The shape of ``name`` (a point if the scene gives none)."""
        return self.geometries.get(name, Geometry.point())

    def half_height_m(self, name: str) -> float:
        """How far object ``name``, upright, reaches below (and above) its centre."""
        return self.geometry(name).vertical_half_m(np.eye(3))

    def top_m(self, name: str) -> float:
        """The height of the top of object ``name`` standing upright where it is now."""
        return float(self.where(name)[2]) + self.half_height_m(name)

    def _append(self, positions: FloatArray, rotations: FloatArray) -> None:
        for position, rotation in zip(positions, rotations, strict=True):
            self.positions.append(position)
            self.rotations.append(rotation)
            self.held_log.append(self.held)
            for name in self.scene.objects:
                track = self.object_tracks.setdefault(name, [])
                if name == self.held:
                    track.append(position + self.held_offset)
                else:
                    track.append(self.where(name))
        self.pose = Pose(positions[-1].copy(), rotations[-1].copy())

    def trace(self, positions: FloatArray, rotations: FloatArray) -> None:
        """Follow ``positions`` (n, 3) and ``rotations`` (n, 3, 3) sample by sample (a hand
        that keeps its grip on an object the other hand moves)."""
        self._append(positions, rotations)

    def hold(self, duration_s: float, drift_m: float = 0.002) -> None:
        """Stay, drifting slowly by up to ``drift_m`` (a still hand is never quite still)."""
        count = max(1, round(duration_s * FRAME_RATE_HZ))
        phase = np.linspace(0.0, 1.0, count)[:, None]
        drift = self.rng.normal(scale=drift_m / 2, size=3) * np.sin(np.pi * phase)
        self._append(self.pose.position + drift, np.repeat(self.pose.rotation[None], count, 0))

    def move(
        self,
        goal: FloatArray,
        rotation: FloatArray,
        duration_s: float,
        keep_out: set[str],
        arch: bool = True,
    ) -> None:
        """Minimum-jerk move to ``goal``, arched up to clear every sphere not in ``keep_out``
        (``arch`` False: straight, or a :class:`SasError` if a sphere is in the way)."""
        count = max(2, round(duration_s * FRAME_RATE_HZ))
        tau = np.arange(1, count + 1) / count
        phase = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
        start = self.pose.position
        arch_shape = 16.0 * phase**2 * (1.0 - phase) ** 2
        obstacles = [
            self.where(name)
            for name in self.scene.objects
            if name not in keep_out and name != self.held
        ]
        # A carried object hangs below the hand: keep its bottom, too, off the other objects.
        carried = (
            [self.held_offset - np.array([0.0, 0.0, self.half_height_m(self.held)])]
            if self.held is not None
            else []
        )
        for arch_m in np.arange(0.0, MAX_ARCH_M if arch else 0.01, 0.02):
            path = start + np.outer(phase, goal - start) + np.outer(arch_shape * arch_m, Z_AXIS)
            points = [path, *(path + offset for offset in carried)]
            if all(
                np.min(np.linalg.norm(p - centre, axis=1)) > self.clearance_m
                for centre in obstacles
                for p in points
            ):
                break
        else:
            raise SasError(
                f"the synthetic teacher cannot move the {self.arm} hand to {np.round(goal, 3)} "
                f"without entering another object's proximity sphere: spread the objects out "
                f"(the scene's [teaching.{self.arm}] places say where they stand while this arm "
                f"demonstrates)"
            )
        self._append(path, slerp_matrices(self.pose.rotation, rotation, phase))

    def command(self, kind: CommandKind, obj: str | None = None) -> None:
        arm = self.arm if kind.is_hand or kind is CommandKind.POINT else None
        self.commands.append(Command(round(self.now_s, 6), kind, arm, obj))

    def close_on(self, obj: str) -> None:
        """Close the hand: ``obj`` is held, at its offset from the hand now."""
        self.command(CommandKind.CLOSE)
        self.held = obj
        self.held_offset = self.where(obj) - self.pose.position

    def open_hand(self) -> str:
        """Open the hand: the held object stays, or comes to rest on what is under it."""
        if self.held is None:
            raise SasError(f"the {self.arm} hand opens with nothing in it")
        obj = self.held
        self.command(CommandKind.OPEN)
        released = self.pose.position + self.held_offset
        if self.table_height_m is not None and obj in self.geometries:
            others = {
                name: (self.where(name), np.eye(3), self.geometry(name))
                for name in self.scene.objects
                if name != obj
            }
            released = rest_position_m(
                released, np.eye(3), self.geometry(obj), others, self.table_height_m, SETTLE_M
            )
        self.placed[obj] = released
        self.held = None
        return obj

    def duration(self, nominal_s: float) -> float:
        return nominal_s * float(self.rng.uniform(0.85, 1.2))

    def jitter(self, scale_m: float) -> FloatArray:
        return self.rng.uniform(-scale_m, scale_m, size=3)

    def jitter_in_hand(
        self, rotation: FloatArray, along_m: float, closing_m: float, height_m: float
    ) -> FloatArray:
        """A random offset (3,) in the hand frame ``rotation``: up to ``along_m`` along the
        approach axis (x), ``closing_m`` along the fingers' closing direction (y) and
        ``height_m`` along z, expressed in the robot base frame."""
        scales = np.array([along_m, closing_m, height_m])
        return rotation @ self.rng.uniform(-scales, scales)

    def heading(self, target: FloatArray, spread_rad: float = 0.08) -> FloatArray:
        shoulder_y = self.sign * 0.11
        yaw = math.atan2(float(target[1]) - shoulder_y, float(target[0]))
        return rotation_about_axis(Z_AXIS, yaw + float(self.rng.uniform(-spread_rad, spread_rad)))

    def beneath(self, name: str) -> set[str]:
        """``name`` and the objects it stands on (their footprints under its centre), down to
        the table: a hand working at ``name`` is meant to be near them all."""
        found = {name}
        point = self.where(name)
        for other in self.scene.objects:
            if other == name or other == self.held:
                continue
            below = self.where(other)
            if float(below[2]) < float(point[2]) and self.geometry(other).covers(
                (point - below)[:2]
            ):
                found.add(other)
        return found

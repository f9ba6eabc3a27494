"""The synthetic teacher's plan: the robot-hand path it aims at, and its commands.

Like the paper's teacher, who watches the simulated robot while demonstrating, the synthetic
teacher aims the *robot's* hand: the path is planned in the robot scene as a chain of
minimum-jerk moves (bell-shaped speed, ``10s^3 - 15s^4 + 6s^5``) between via points, each arched
upwards just enough that the hand (and a carried bottle's bottom) passes every proximity sphere
it is not meant to enter, with pauses, a hand that lingers at the bottle before and after closing
or opening, and orientations slerped along the same phase. Via points, durations, tilts and grasp
headings vary per seed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from sas.arrays import FloatArray
from sas.errors import InputError, SasError
from sas.primitives.rotations import rotation_about_axis, slerp_matrices
from sas.teaching.events import Command, CommandKind
from sas.teaching.scene import TeachingScene
from sas.teaching.script import Verb, parse_script

FRAME_RATE_HZ = 100.0
#: How far a carried bottle reaches below the hand holding it at its centre (m).
CARRIED_HALF_HEIGHT_M = 0.09
_Z = np.array([0.0, 0.0, 1.0])
#: The pre-grasp point: this far back along the hand's approach axis and this high above the
#: bottle's centre (m).
PRE_GRASP_BACK_OFF_M = 0.02
PRE_GRASP_HEIGHT_M = 0.15
#: How far the teacher's pre-grasp and grasp points stray along the fingers' closing direction
#: (m): a millimetre or two, so the descent passes the bottle's axis within that.
GRASP_CLOSING_JITTER_M = 0.0015


@dataclass(frozen=True, eq=False)
class PlannedMotion:
    """The robot-hand path the teacher aimed at, before the suit's noise (robot base frame).

    ``hand_m`` (n, 3) and ``hand_rotations`` (n, 3, 3) per arm; ``object_positions_m`` (n, 3)
    per object (a held bottle moves with the hand); ``commands`` with their exact times.
    """

    times_s: FloatArray
    hand_m: Mapping[str, FloatArray]
    hand_rotations: Mapping[str, FloatArray]
    object_positions_m: Mapping[str, FloatArray]
    commands: tuple[Command, ...]


@dataclass
class _Pose:
    position: FloatArray
    rotation: FloatArray


@dataclass
class _Planner:
    """Builds one arm's hand path move by move at 100 Hz, keeping clear of unmeant spheres."""

    arm: str
    scene: TeachingScene
    rng: np.random.Generator
    clearance_m: float
    pose: _Pose
    positions: list[FloatArray] = field(default_factory=list)
    rotations: list[FloatArray] = field(default_factory=list)
    commands: list[Command] = field(default_factory=list)
    held: str | None = None
    held_offset: FloatArray = field(default_factory=lambda: np.zeros(3))
    object_tracks: dict[str, list[FloatArray]] = field(default_factory=dict)
    placed: dict[str, FloatArray] = field(default_factory=dict)

    @property
    def sign(self) -> float:
        return 1.0 if self.arm == "left" else -1.0

    @property
    def now_s(self) -> float:
        return len(self.positions) / FRAME_RATE_HZ

    def where(self, name: str) -> FloatArray:
        return self.placed.get(name, self.scene.position(name))

    def _append(self, positions: FloatArray, rotations: FloatArray) -> None:
        for position, rotation in zip(positions, rotations, strict=True):
            self.positions.append(position)
            self.rotations.append(rotation)
            for name in self.scene.objects:
                track = self.object_tracks.setdefault(name, [])
                if name == self.held:
                    track.append(position + self.held_offset)
                else:
                    track.append(self.where(name))
        self.pose = _Pose(positions[-1].copy(), rotations[-1].copy())

    def hold(self, duration_s: float, drift_m: float = 0.002) -> None:
        """Stay, drifting slowly by up to ``drift_m`` (a still hand is never quite still)."""
        count = max(1, round(duration_s * FRAME_RATE_HZ))
        phase = np.linspace(0.0, 1.0, count)[:, None]
        drift = self.rng.normal(scale=drift_m / 2, size=3) * np.sin(np.pi * phase)
        self._append(self.pose.position + drift, np.repeat(self.pose.rotation[None], count, 0))

    def move(
        self, goal: FloatArray, rotation: FloatArray, duration_s: float, keep_out: set[str]
    ) -> None:
        """Minimum-jerk move to ``goal``, arched up to clear every sphere not in ``keep_out``."""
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
        # A carried bottle hangs below the hand: keep its bottom, too, off the other objects.
        carried = (
            [self.held_offset - np.array([0.0, 0.0, CARRIED_HALF_HEIGHT_M])]
            if self.held is not None
            else []
        )
        for arch_m in np.arange(0.0, 0.42, 0.02):
            path = start + np.outer(phase, goal - start) + np.outer(arch_shape * arch_m, _Z)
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
                f"without entering another object's proximity sphere: spread the objects out"
            )
        self._append(path, slerp_matrices(self.pose.rotation, rotation, phase))

    def command(self, kind: CommandKind, obj: str | None = None) -> None:
        arm = self.arm if kind.is_hand or kind is CommandKind.POINT else None
        self.commands.append(Command(round(self.now_s, 6), kind, arm, obj))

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
        return rotation_about_axis(_Z, yaw + float(self.rng.uniform(-spread_rad, spread_rad)))

    # --------------------------------------------------------------------------- the verbs

    def take(self, obj: str) -> None:
        centre = self.where(obj)
        grasp_rotation = self.heading(centre)
        self.command(CommandKind.CUE, obj)
        self.hold(self.duration(0.5))
        # A person lines the open hand up with the bottle before going in: the pre-grasp point
        # lies back along the hand's approach axis, and both it and the grasp point stray only
        # millimetres across it (the open fingers clear a bottle by 12 mm a side), while the
        # distance and height vary by a centimetre.
        back_off = grasp_rotation @ np.array([-PRE_GRASP_BACK_OFF_M, 0.0, PRE_GRASP_HEIGHT_M])
        above = (
            centre
            + back_off
            + self.jitter_in_hand(grasp_rotation, 0.01, GRASP_CLOSING_JITTER_M, 0.01)
        )
        self.move(above, grasp_rotation, self.duration(1.2), keep_out={obj})
        at = centre + self.jitter_in_hand(grasp_rotation, 0.004, GRASP_CLOSING_JITTER_M, 0.004)
        self.move(at, grasp_rotation, self.duration(0.75), keep_out={obj})
        self.hold(self.duration(0.35))
        self.command(CommandKind.CLOSE)
        self.held = obj
        self.held_offset = centre - self.pose.position
        self.hold(self.duration(0.3))

    def pour(self, target: str) -> None:
        if self.held is None:
            raise InputError(f"script: 'pour on {target}' with an empty {self.arm} hand")
        centre = self.where(target)
        self.move(self.pose.position + np.array([0.0, 0.0, 0.16]), self.pose.rotation,
                  self.duration(0.7), keep_out=set())  # fmt: skip
        upright = self.heading(centre)
        above = centre + np.array([-0.02, self.sign * 0.07, 0.22]) + self.jitter(0.01)
        self.move(above, upright, self.duration(1.2), keep_out={target})
        tilt = np.radians(112.0 + float(self.rng.uniform(-4, 4)))
        tilted = rotation_about_axis(np.array([1.0, 0.0, 0.0]), self.sign * tilt)
        pour_at = centre + np.array([0.0, self.sign * 0.04, 0.075]) + self.jitter(0.006)
        self.move(pour_at, tilted, self.duration(1.0), keep_out={target})
        self.hold(self.duration(1.5), drift_m=0.006)
        self.move(above, upright, self.duration(0.9), keep_out={target})

    def put_back(self) -> None:
        if self.held is None:
            raise InputError(f"script: 'put it back' with an empty {self.arm} hand")
        obj = self.held
        place = self.scene.position(obj) + self.jitter(0.005) * np.array([1.0, 1.0, 0.0])
        rotation = self.heading(place)
        self.move(
            place + np.array([-0.02, 0.0, 0.15]), rotation, self.duration(1.2), keep_out={obj}
        )
        self.move(place - self.held_offset, rotation, self.duration(0.7), keep_out={obj})
        self.hold(self.duration(0.3))
        self.command(CommandKind.OPEN)
        self.placed[obj] = self.pose.position + self.held_offset
        self.held = None
        self.hold(self.duration(0.3))
        self.move(self.pose.position + np.array([-0.03, 0.0, 0.15]), rotation,
                  self.duration(0.7), keep_out={obj})  # fmt: skip
        home = np.array(self.scene.home_m[self.arm])
        self.move(home + self.jitter(0.01), np.eye(3), self.duration(1.0),
                  keep_out=set())  # fmt: skip
        self.hold(self.duration(0.7))

    def point_at(self, obj: str) -> None:
        self.scene.position(obj)
        self.command(CommandKind.POINT, obj)
        self.hold(self.duration(0.4))


def plan_session(
    arm: str, script: str, scene: TeachingScene, seed: int, clearance_m: float = 0.13
) -> PlannedMotion:
    """The teacher's plan for a one-arm session: the hand path of ``arm`` and the commands.

    The other arm rests at its home. ``clearance_m`` is how far the hand keeps from the centre
    of every sphere it is not meant to enter (the proximity radius plus a margin).
    """
    if arm not in scene.home_m:
        raise InputError(f"unknown arm {arm!r} (arms: {', '.join(scene.home_m)})")
    rng = np.random.default_rng([seed, 1])
    start = _Pose(np.array(scene.home_m[arm], dtype=float), np.eye(3))
    planner = _Planner(arm=arm, scene=scene, rng=rng, clearance_m=clearance_m, pose=start)
    for step in parse_script(script):
        if step.verb is Verb.TAKE:
            assert step.object is not None
            if planner.held is not None:
                raise InputError(f"script: 'take {step.object}' while holding {planner.held}")
            planner.take(step.object)
        elif step.verb is Verb.POUR:
            assert step.object is not None
            planner.pour(step.object)
        elif step.verb is Verb.PUT_BACK:
            planner.put_back()
        else:
            assert step.object is not None
            planner.point_at(step.object)
    planner.hold(0.5)
    count = len(planner.positions)
    hand = {arm: np.array(planner.positions)}
    rotations = {arm: np.array(planner.rotations)}
    for other, home in scene.home_m.items():
        if other != arm:
            hand[other] = np.tile(np.array(home, dtype=float), (count, 1))
            rotations[other] = np.tile(np.eye(3), (count, 1, 1))
    return PlannedMotion(
        times_s=np.arange(count) / FRAME_RATE_HZ,
        hand_m=hand,
        hand_rotations=rotations,
        object_positions_m={name: np.array(track) for name, track in planner.object_tracks.items()},
        commands=tuple(planner.commands),
    )

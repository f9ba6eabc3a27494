"""The shipped synthetic human teacher: demonstrations without a motion capture suit.

From a scene (object positions in the robot base frame) and a script per arm such as
``"take tomato, pour on pizza, put it back"``, the teacher produces what a person in an Xsens suit
would: 11 body parts at 100 Hz written as an MVNX file, plus the commands (events file), so that
teaching from it goes through the real reader, Eq. (1) and the arm managers.

How it moves. Like the paper's teacher, who watches the simulated robot while demonstrating, it
aims the *robot's* hand: the hand path is planned in the robot scene as a chain of
minimum-jerk moves (bell-shaped speed, ``10s^3 - 15s^4 + 6s^5``) between via points, each arched
upwards just enough to pass every proximity sphere it is not meant to enter, with pauses, a hand
that lingers at the bottle before and after closing or opening, and orientations slerped along
the same phase. The human arm that produces each hand pose is found by inverting Eq. (1): the
robot wrist target fixes the sum ``l_a u_a + l_fa u_f`` of the two unit vectors, the elbow swivel
(elbow low and slightly out, varying per seed and over time) fixes them, and the *human's* own
link lengths then place the human elbow and wrist. The body is a human's, drawn per seed
(stature 1.55-1.95 m, segment lengths from stature with individual variation, never the robot's),
standing anywhere in the Xsens world with any heading, leaning towards what it reaches and
swaying a little. Physiological tremor (8-12 Hz, sub-millimetre) and sensor noise are added to
the suit's elbows and wrists, so the retargeted hand is noisy as from a real suit.

Scripts (comma-separated, case-insensitive): ``take O`` (a verbal cue naming O, reach, close the
hand on O), ``pour on T`` (carry the held bottle to T, tilt it there, untilt and leave),
``put it back`` (carry the held bottle back to where it was taken, open, withdraw, return home),
``point at O`` (a pointing gesture at O, as a command).
"""

from __future__ import annotations

import enum
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sas.errors import InputError, SasError
from sas.teaching.events import Command, CommandKind, write_events
from sas.teaching.mvnx import SegmentTrack, write_mvnx
from sas.teaching.quaternions import (
    FloatArray,
    axis_angle_matrix,
    rotation_between,
    slerp_matrices,
    wxyz_from_matrix,
)
from sas.teaching.retarget import RobotGeometry
from sas.teaching.scene import TeachingScene, write_scene

FRAME_RATE_HZ = 100.0
#: How far a carried bottle reaches below the hand holding it at its centre (m).
CARRIED_HALF_HEIGHT_M = 0.09
_Z = np.array([0.0, 0.0, 1.0])


# ------------------------------------------------------------------------------------- scene


#: Bottle centres of a one-arm pizza session on the left side (x, y), 2 x 2 on the table.
_LEFT_BOTTLES_XY = {
    "tomato": (0.34, 0.43),
    "oil": (0.54, 0.43),
    "cheese": (0.34, 0.21),
    "basil": (0.54, 0.21),
}
_BOTTLE_CENTRE_Z_M = 0.84
_PIZZA_M = (0.45, 0.0, 0.755)
_HOME_M = {"left": (0.25, 0.30, 0.95), "right": (0.25, -0.30, 0.95)}


def pizza_teaching_scene(arm: str, seed: int = 0) -> TeachingScene:
    """The pizza on the central area and the four bottles on the teaching arm's side.

    The bottles stand 2 x 2 (about 0.2 m apart, so their proximity spheres do not overlap) in
    the left area for a left-arm session, mirrored for the right arm, each moved by up to
    1.5 cm per seed, as a person sets a table.
    """
    if arm not in _HOME_M:
        raise InputError(f"unknown arm {arm!r} (arms: left, right)")
    rng = np.random.default_rng(seed)
    sign = 1.0 if arm == "left" else -1.0
    objects = {"pizza": _PIZZA_M}
    for name, (x, y) in _LEFT_BOTTLES_XY.items():
        dx, dy = rng.uniform(-0.015, 0.015, size=2)
        objects[name] = (x + dx, sign * (y + dy), _BOTTLE_CENTRE_Z_M)
    return TeachingScene(objects=objects, home_m=dict(_HOME_M))


def pizza_script() -> str:
    """The whole pizza task for one arm, toppings in an order the pizza task allows."""
    return ", ".join(
        f"take {name}, pour on pizza, put it back" for name in ("tomato", "oil", "cheese", "basil")
    )


# ------------------------------------------------------------------------------------ script


class Verb(enum.Enum):
    """What one step of a script does."""

    TAKE = "take"
    POUR = "pour"
    PUT_BACK = "put back"
    POINT = "point"


@dataclass(frozen=True)
class ScriptStep:
    """One step: a verb and the object it concerns (None for ``put it back``)."""

    verb: Verb
    object: str | None


_STEP_FORMS = (
    (re.compile(r"take (?:the )?(\w+)"), Verb.TAKE),
    (re.compile(r"pour(?: it)? (?:on|over|onto) (?:the )?(\w+)"), Verb.POUR),
    (re.compile(r"put (?:it|the \w+|\w+) back"), Verb.PUT_BACK),
    (re.compile(r"point at (?:the )?(\w+)"), Verb.POINT),
)


def parse_script(text: str) -> tuple[ScriptStep, ...]:
    """Steps of a script such as ``"take tomato, pour on pizza, put it back"``."""
    steps = []
    for clause in re.split(r",|\bthen\b", text.lower()):
        words = " ".join(clause.split())
        if not words:
            continue
        for pattern, verb in _STEP_FORMS:
            match = pattern.fullmatch(words)
            if match:
                steps.append(ScriptStep(verb, match.group(1) if match.groups() else None))
                break
        else:
            raise InputError(
                f"script step {words!r} not understood (steps: 'take O', 'pour on T', "
                f"'put it back', 'point at O')"
            )
    if not steps:
        raise InputError("the script is empty")
    return tuple(steps)


# -------------------------------------------------------------------------------- human body


@dataclass(frozen=True)
class HumanBody:
    """A teacher's body, metres: heights above the floor and segment lengths."""

    stature_m: float
    pelvis_height_m: float
    sternum_above_pelvis_m: float
    head_above_sternum_m: float
    shoulder_above_sternum_m: float
    shoulder_half_width_m: float
    upper_arm_m: float
    forearm_m: float
    hand_m: float

    @classmethod
    def draw(cls, rng: np.random.Generator) -> HumanBody:
        """A body from anthropometric ratios of stature (Drillis-Contini) with +-4 % per part."""
        stature = float(rng.uniform(1.55, 1.95))

        def part(ratio: float) -> float:
            return ratio * stature * float(rng.uniform(0.96, 1.04))

        return cls(
            stature_m=stature,
            pelvis_height_m=part(0.530),
            sternum_above_pelvis_m=part(0.200),
            head_above_sternum_m=part(0.180),
            shoulder_above_sternum_m=part(0.090),
            shoulder_half_width_m=part(0.120),
            upper_arm_m=part(0.186),
            forearm_m=part(0.146),
            hand_m=part(0.108),
        )


# ----------------------------------------------------------------------------------- planning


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

    def heading(self, target: FloatArray, spread_rad: float = 0.08) -> FloatArray:
        shoulder_y = self.sign * 0.11
        yaw = math.atan2(float(target[1]) - shoulder_y, float(target[0]))
        return axis_angle_matrix(_Z, yaw + float(self.rng.uniform(-spread_rad, spread_rad)))

    # --------------------------------------------------------------------------- the verbs

    def take(self, obj: str) -> None:
        centre = self.where(obj)
        grasp_rotation = self.heading(centre)
        self.command(CommandKind.CUE, obj)
        self.hold(self.duration(0.5))
        above = centre + np.array([-0.02, 0.0, 0.15]) + self.jitter(0.01)
        self.move(above, grasp_rotation, self.duration(1.2), keep_out={obj})
        self.move(centre + self.jitter(0.004), grasp_rotation, self.duration(0.75), keep_out={obj})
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
        tilted = axis_angle_matrix(np.array([1.0, 0.0, 0.0]), self.sign * tilt)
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


# ------------------------------------------------------------------------- the human in a suit


@dataclass(frozen=True, eq=False)
class SyntheticSession:
    """What the synthetic teacher produced: the files, the plan behind them, the body used."""

    arm: str
    seed: int
    scene: TeachingScene
    body: HumanBody
    plan: PlannedMotion
    mvnx_path: Path
    events_path: Path
    scene_path: Path


def _human_arm(
    wrist_in_torso: FloatArray,
    shoulder_robot: FloatArray,
    lengths: tuple[float, float],
    sign: float,
    swivel_rad: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """Unit upper-arm and forearm directions (n, 3) (torso frame) that Eq. (1) maps to the wrist.

    Solves ``l_a u_a + l_fa u_f = d`` for the robot's lengths: the elbow on the circle of
    solutions, turned from "straight down and slightly out" by ``swivel_rad``.
    """
    l_a, l_fa = lengths
    reach = wrist_in_torso - shoulder_robot
    distance = np.linalg.norm(reach, axis=1)
    if np.any(distance > 0.985 * (l_a + l_fa)) or np.any(distance < abs(l_a - l_fa) + 1e-3):
        worst = int(np.argmax(distance))
        raise SasError(
            f"the synthetic teacher's hand target {np.round(wrist_in_torso[worst], 3)} is out of "
            f"the robot arm's reach ({distance[worst]:.3f} m from the shoulder)"
        )
    axis = reach / distance[:, None]
    along = (l_a**2 - l_fa**2 + distance**2) / (2 * distance)
    radius = np.sqrt(np.maximum(l_a**2 - along**2, 0.0))
    preferred = np.array([0.0, 0.35 * sign, -1.0])
    down = preferred - (axis @ preferred)[:, None] * axis
    down /= np.linalg.norm(down, axis=1, keepdims=True)
    side = np.cross(axis, down)
    direction = np.cos(swivel_rad)[:, None] * down + np.sin(swivel_rad)[:, None] * side
    elbow = along[:, None] * axis + radius[:, None] * direction
    upper = elbow / l_a
    fore = (reach - elbow) / l_fa
    return upper, fore


def _smooth_noise(
    rng: np.random.Generator, count: int, scale: float, period_s: float
) -> FloatArray:
    """Slow random wander, shape (count,), of amplitude about ``scale``."""
    knots = max(2, int(count / (period_s * FRAME_RATE_HZ)) + 2)
    values = rng.normal(scale=scale, size=knots)
    return np.interp(np.linspace(0, knots - 1, count), np.arange(knots), values)


def _tremor(rng: np.random.Generator, times_s: FloatArray, amplitude_m: float) -> FloatArray:
    """Physiological tremor (8-12 Hz) plus sensor noise, shape (n, 3), metres."""
    tremor = np.zeros((times_s.shape[0], 3))
    for _ in range(3):
        frequency = rng.uniform(8.0, 12.0)
        phase = rng.uniform(0, 2 * np.pi, size=3)
        direction = rng.normal(size=3)
        tremor += (
            amplitude_m / 3 * np.sin(2 * np.pi * frequency * times_s[:, None] + phase) * direction
        )
    return tremor + rng.normal(scale=0.2e-3, size=tremor.shape)


def human_tracks(
    plan: PlannedMotion, geometry: RobotGeometry, body: HumanBody, rng: np.random.Generator
) -> list[SegmentTrack]:
    """The suit's segments of a human body performing ``plan`` (Xsens world frame)."""
    times = plan.times_s
    count = times.shape[0]
    heading = float(rng.uniform(-np.pi, np.pi))
    origin = np.append(rng.uniform(-2.0, 2.0, size=2), 0.0)
    facing = axis_angle_matrix(_Z, heading)
    forward_reach = np.max([p[:, 0] for p in plan.hand_m.values()], axis=0)
    lean = 0.35 * np.clip(forward_reach - 0.25, 0.0, None) + _smooth_noise(rng, count, 0.02, 2.0)
    sway_yaw = _smooth_noise(rng, count, 0.04, 3.0)
    sway_roll = _smooth_noise(rng, count, 0.015, 3.0)
    hip_pitch = axis_angle_matrix(np.array([0.0, 1.0, 0.0]), lean)
    sternum_rotation = (
        facing
        @ axis_angle_matrix(_Z, sway_yaw)
        @ hip_pitch
        @ axis_angle_matrix(np.array([1.0, 0.0, 0.0]), sway_roll)
    )
    pelvis = np.tile(origin + np.array([0.0, 0.0, body.pelvis_height_m]), (count, 1))
    pelvis_rotation = np.tile(facing, (count, 1, 1))
    sternum = pelvis + np.einsum(
        "nij,j->ni", facing @ hip_pitch, [0.0, 0.0, body.sternum_above_pelvis_m]
    )
    head = sternum + np.einsum(
        "nij,j->ni", sternum_rotation, [0.02, 0.0, body.head_above_sternum_m]
    )
    tracks = [
        SegmentTrack("Pelvis", pelvis, wxyz_from_matrix(pelvis_rotation)),
        SegmentTrack("T8", sternum, wxyz_from_matrix(sternum_rotation)),
        SegmentTrack("Head", head, wxyz_from_matrix(sternum_rotation)),
    ]
    for side in ("left", "right"):
        robot_arm = geometry.arm(side)
        sign = 1.0 if side == "left" else -1.0
        label = side.capitalize()
        hand_rotation_torso = plan.hand_rotations[side]
        wrist_target = plan.hand_m[side] + np.einsum(
            "nij,j->ni", hand_rotation_torso, np.array(robot_arm.wrist_in_hand_m)
        )
        swivel = 0.15 * sign + _smooth_noise(rng, count, 0.12, 2.5)
        upper, fore = _human_arm(
            wrist_target,
            geometry.shoulder_in_base(side),
            (robot_arm.upper_arm_m, robot_arm.forearm_m),
            sign,
            swivel,
        )
        shoulder = sternum + np.einsum(
            "nij,j->ni",
            sternum_rotation,
            [0.0, sign * body.shoulder_half_width_m, body.shoulder_above_sternum_m],
        )
        elbow = shoulder + body.upper_arm_m * np.einsum("nij,nj->ni", sternum_rotation, upper)
        wrist = elbow + body.forearm_m * np.einsum("nij,nj->ni", sternum_rotation, fore)
        amplitude = float(rng.uniform(0.3e-3, 0.8e-3))
        elbow = elbow + _tremor(rng, times, amplitude)
        wrist = wrist + _tremor(rng, times, amplitude)
        hand_axes = np.array(robot_arm.hand_axes_in_xsens_hand)
        hand_world = sternum_rotation @ hand_rotation_torso @ hand_axes.T
        along_t_pose = np.array([0.0, sign, 0.0])
        tracks += [
            SegmentTrack(
                f"{label}UpperArm",
                shoulder,
                wxyz_from_matrix(rotation_between(along_t_pose, elbow - shoulder)),
            ),
            SegmentTrack(
                f"{label}ForeArm",
                elbow,
                wxyz_from_matrix(rotation_between(along_t_pose, wrist - elbow)),
            ),
            SegmentTrack(
                f"{label}Hand",
                wrist,
                wxyz_from_matrix(hand_world),
                {f"p{label}TopOfHand": np.array([0.0, sign * body.hand_m, 0.0])},
            ),
        ]
    return tracks


def teach_synthetic(
    arm: str,
    out_dir: str | Path,
    seed: int = 0,
    script: str | None = None,
    scene: TeachingScene | None = None,
    geometry: RobotGeometry | None = None,
) -> SyntheticSession:
    """Demonstrate ``script`` (default: the whole pizza) with ``arm``; write MVNX and events.

    Files: ``<out_dir>/synthetic_<arm>_<seed>.mvnx``, ``.events.jsonl`` and ``.scene.json``.
    """
    scene = scene or pizza_teaching_scene(arm, seed)
    geometry = geometry or RobotGeometry.paper_rodyman()
    plan = plan_session(arm, script or pizza_script(), scene, seed)
    rng = np.random.default_rng([seed, 2])
    body = HumanBody.draw(rng)
    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    mvnx_path = folder / f"synthetic_{arm}_{seed}.mvnx"
    events_path = folder / f"synthetic_{arm}_{seed}.events.jsonl"
    write_mvnx(mvnx_path, FRAME_RATE_HZ, human_tracks(plan, geometry, body, rng))
    write_events(events_path, plan.commands)
    scene_path = folder / f"synthetic_{arm}_{seed}.scene.json"
    write_scene(scene_path, scene)
    return SyntheticSession(arm, seed, scene, body, plan, mvnx_path, events_path, scene_path)

"""Arm managers: online segmentation of one arm's retargeted hand motion (paper Sec. III-B).

Streaming, O(1) per sample (O(K) for K objects), no look-ahead: :meth:`ArmManager.step` takes
one sample of the robot hand (from Eq. (1)), the objects' current positions and the commands
at that sample, and returns what it closed at that sample. The paper's rule:

* a new segment starts when the hand **enters or leaves an object's proximity sphere**
  (radius ``r`` = 0.1 m, configurable) and **at each human command**;
* a sphere moves with its object (positions come with every sample), and while this arm holds
  an object (from its ``close`` until its ``open``) that object's sphere is ignored for the arm,
  or every carrying motion would be near-object;
* a segment with no sample inside any sphere is a **FOA** (far-object action), otherwise a
  **NOA** (near-object action);
* ``close``/``open`` commands also become **grasp/release actions** of the object the hand is
  in (for ``close``: the nearest object whose sphere holds the hand; for ``open``: the held one).

Segments are half-open sample ranges ``[start, stop)``: a boundary sample begins the new
segment. Each records its arm, kind, target object, samples, start and goal pose, and its goal
in the target object's frame (the object's position with the world axes: bottles stand upright
and their orientation is not tracked).

**Targets.** A NOA's target is the object whose sphere it is in (the first one). A FOA's target is,
in order: the object whose sphere it enters at its end (a reach or a carry), the object of the
hand command that ends it (carrying a bottle back to release it), the object whose sphere it
left at its start (a withdrawal), the object the hand holds; else none.

**Jitter (beyond the paper).** A hand hovering at a sphere's surface would cut a burst of tiny
segments. Inside/outside therefore has hysteresis: the hand enters when its distance drops below
``r`` and a leave is confirmed only when the distance exceeds ``r + hysteresis_m`` (1 cm by
default, ten times the suit's tremor). A confirmed leave is dated at the sample where the hand
last crossed ``r`` on its way out, as the paper's rule dates it: the samples since the crossing,
already buffered, begin the next segment. Entries and commands are dated at their own sample.
The manager never looks ahead; it only emits an exit up to a band's width late.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from sas.arrays import FloatArray
from sas.errors import InputError
from sas.language.ast import PrimitiveKind
from sas.teaching.events import Command, CommandKind


@dataclass(frozen=True)
class SegmentationConfig:
    """Proximity radius ``radius_m`` (the paper's r) and the leaving hysteresis (metres)."""

    radius_m: float = 0.10
    hysteresis_m: float = 0.01

    def __post_init__(self) -> None:
        if not (self.radius_m > 0 and self.hysteresis_m >= 0):
            raise InputError(
                f"proximity radius must be > 0 and hysteresis >= 0, got {self.radius_m}, "
                f"{self.hysteresis_m}"
            )


class Boundary(enum.Enum):
    """Why a segment started or ended."""

    START = "start of the demonstration"
    END = "end of the demonstration"
    ENTER = "entered a proximity sphere"
    LEAVE = "left a proximity sphere"
    COMMAND = "teacher's command"


@dataclass(frozen=True, eq=False)
class Segment:
    """One learned-to-be primitive: samples ``[start, stop)`` of one arm.

    ``times_s`` (n,), ``positions_m`` (n, 3) and ``rotations`` (n, 3, 3) are the hand (robot
    base frame); ``target_position_m`` (3,) is the target object's position at the last sample,
    and ``goal_in_target_m`` (3,) the goal (last position) relative to it.
    """

    arm: str
    index: int
    kind: PrimitiveKind
    target: str | None
    start: int
    stop: int
    times_s: FloatArray
    positions_m: FloatArray
    rotations: FloatArray
    started_by: Boundary
    ended_by: Boundary
    target_position_m: FloatArray | None

    @property
    def start_position_m(self) -> FloatArray:
        return self.positions_m[0]

    @property
    def goal_position_m(self) -> FloatArray:
        return self.positions_m[-1]

    @property
    def start_rotation(self) -> FloatArray:
        return self.rotations[0]

    @property
    def goal_rotation(self) -> FloatArray:
        return self.rotations[-1]

    @property
    def goal_in_target_m(self) -> FloatArray | None:
        if self.target_position_m is None:
            return None
        return self.positions_m[-1] - self.target_position_m

    @property
    def duration_s(self) -> float:
        return float(self.times_s[-1] - self.times_s[0])


@dataclass(frozen=True)
class HandAction:
    """A grasp (``close``) or release (``open``) of ``object`` by ``arm`` at ``sample``."""

    arm: str
    index: int
    kind: PrimitiveKind
    object: str | None
    sample: int
    time_s: float


Emitted = Segment | HandAction


class ArmManager:
    """The online segmenter of one arm (see the module docstring)."""

    def __init__(
        self, arm: str, objects: Sequence[str], config: SegmentationConfig | None = None
    ) -> None:
        self.arm = arm
        self.objects = tuple(objects)
        self.config = config or SegmentationConfig()
        self._enter = self.config.radius_m
        self._leave = self.config.radius_m + self.config.hysteresis_m
        self._inside = [False] * len(self.objects)
        # Per object: the sample at which the hand, inside its sphere, last crossed r outwards
        # (None while it is within r).
        self._crossed: list[int | None] = [None] * len(self.objects)
        self._held: int | None = None
        self._sample = 0
        self._count = 0
        self._start = 0
        self._times: list[float] = []
        self._positions: list[Sequence[float]] = []
        self._rotations: list[FloatArray] = []
        self._near_at: list[int | None] = []
        self._started_by = Boundary.START
        self._left_at_start: int | None = None
        self._objects_at: list[Sequence[Sequence[float]]] = []

    @property
    def held(self) -> str | None:
        """The object this arm holds now, if any."""
        return None if self._held is None else self.objects[self._held]

    def _reset_segment(self, cause: Boundary, left: int | None, at: int) -> None:
        """Begin a segment at sample ``at``; the buffered samples from ``at`` on stay in it."""
        keep = at - self._start
        self._start = at
        self._times = self._times[keep:]
        self._positions = self._positions[keep:]
        self._rotations = self._rotations[keep:]
        self._near_at = self._near_at[keep:]
        self._objects_at = self._objects_at[keep:]
        self._started_by = cause
        self._left_at_start = left

    def step(
        self,
        time_s: float,
        hand_m: Sequence[float],
        hand_rotation: FloatArray,
        objects_m: Sequence[Sequence[float]],
        commands: Sequence[Command] = (),
    ) -> list[Emitted]:
        """Feed one sample; returns the segments and hand action closed at it (in that order).

        ``hand_m`` (3,) and ``objects_m`` (K, 3), one row per object in ``objects`` order, are
        in the robot base frame; ``commands`` are this arm's commands at this sample. A leave
        confirmed at this sample closes its segment at the sample of the crossing, earlier.
        """
        emitted: list[Emitted] = []
        boundary: Boundary | None = None
        action: tuple[PrimitiveKind, int | None] | None = None
        x, y, z = hand_m[0], hand_m[1], hand_m[2]
        entered: int | None = None
        left: int | None = None
        left_at = self._sample
        for command in commands:
            boundary = Boundary.COMMAND
            if command.kind is CommandKind.CLOSE:
                grasped = self._nearest_inside(x, y, z, objects_m)
                action = (PrimitiveKind.GRASP, grasped)
                if grasped is not None:
                    self._held = grasped
                    self._inside[grasped] = False
                    self._crossed[grasped] = None
            elif command.kind is CommandKind.OPEN:
                action = (PrimitiveKind.RELEASE, self._held)
                self._held = None
        inside = self._inside
        crossed = self._crossed
        for k, (ox, oy, oz) in enumerate(objects_m):
            if k == self._held:
                continue
            distance = math.sqrt((x - ox) ** 2 + (y - oy) ** 2 + (z - oz) ** 2)
            if inside[k]:
                if distance > self._leave:
                    inside[k] = False
                    mark = crossed[k]
                    at = mark if mark is not None else self._sample
                    crossed[k] = None
                    if left is None or at < left_at:
                        left, left_at = k, at
                elif distance >= self._enter:
                    if crossed[k] is None:
                        crossed[k] = self._sample
                else:
                    crossed[k] = None
            elif distance < self._enter:
                inside[k] = True
                entered = k if entered is None else entered
                boundary = boundary or Boundary.ENTER
        left_now = left if left_at == self._sample else None
        if left is not None:
            if left_now is not None:
                boundary = boundary or Boundary.LEAVE
            elif left_at > self._start:
                emitted.append(self._close(Boundary.LEAVE, None, None, left_at))
                self._reset_segment(Boundary.LEAVE, left, left_at)
            elif self._left_at_start is None:
                self._left_at_start = left  # crossed before this segment's command began it
        if boundary is not None:
            if self._positions:
                commanded = None if action is None else action[1]
                emitted.append(self._close(boundary, entered, commanded, self._sample))
            self._reset_segment(boundary, left_now, self._sample)
        if action is not None:
            emitted.append(self._action(action[0], action[1], time_s))
        self._near_at.append(
            next((k for k, flag in enumerate(inside) if flag and crossed[k] is None), None)
        )
        self._times.append(time_s)
        self._positions.append(hand_m)
        self._rotations.append(hand_rotation)
        self._objects_at.append(objects_m)
        self._sample += 1
        return emitted

    def finish(self) -> list[Emitted]:
        """Close the last segment at the end of the demonstration."""
        if not self._positions:
            return []
        segment = self._close(Boundary.END, None, None, self._sample)
        self._reset_segment(Boundary.END, None, self._sample)
        return [segment]

    def _nearest_inside(
        self, x: float, y: float, z: float, objects_m: Sequence[Sequence[float]]
    ) -> int | None:
        best: int | None = None
        best_distance = math.inf
        for k, (ox, oy, oz) in enumerate(objects_m):
            distance = math.sqrt((x - ox) ** 2 + (y - oy) ** 2 + (z - oz) ** 2)
            if k != self._held and distance < self._leave and distance < best_distance:
                best, best_distance = k, distance
        return best

    def _action(self, kind: PrimitiveKind, obj: int | None, time_s: float) -> HandAction:
        action = HandAction(
            self.arm,
            self._count,
            kind,
            None if obj is None else self.objects[obj],
            self._sample,
            time_s,
        )
        self._count += 1
        return action

    def _close(
        self, cause: Boundary, entered: int | None, commanded: int | None, stop: int
    ) -> Segment:
        """The segment of the buffered samples before sample ``stop``."""
        count = stop - self._start
        near = next((k for k in self._near_at[:count] if k is not None), None)
        target: int | None
        if near is not None:
            kind, target = PrimitiveKind.NOA, near
        else:
            kind = PrimitiveKind.FOA
            target = entered
            if target is None:
                target = commanded
            if target is None:
                target = self._left_at_start
            if target is None:
                target = self._held
        target_position = None
        if target is not None and count > 0:
            target_position = np.array(self._objects_at[count - 1][target], dtype=float)
        segment = Segment(
            arm=self.arm,
            index=self._count,
            kind=kind,
            target=None if target is None else self.objects[target],
            start=self._start,
            stop=stop,
            times_s=np.array(self._times[:count]),
            positions_m=np.array(self._positions[:count], dtype=float),
            rotations=np.array(self._rotations[:count], dtype=float),
            started_by=self._started_by,
            ended_by=cause,
            target_position_m=target_position,
        )
        self._count += 1
        return segment

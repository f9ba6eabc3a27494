"""One teaching session: a demonstration streamed sample by sample through its arm managers.

The suit's frames are retargeted (Eq. (1)), then fed in time order, as they would arrive live,
together with the teacher's commands (each at the sample nearest its time stamp) to the arm's
:class:`~sas.teaching.arm_manager.ArmManager`. The :class:`~sas.teaching.world.TeachingWorld`
moves carried objects with the hand and keeps the facts; an optional :class:`SessionListener`
(the attentional binding) hears every segment, hand action and cue the moment it happens, with
the world as it is at that moment: a segment before the hand action that ends it, and both
before the facts that action changes.

A demonstration with both hands (:func:`run_two_hand_session`) streams one recording through
both arms' managers at once: at every sample both hands move, then each manager (in the order
of the arms) steps and what it closed is dispatched, so the teaching world holds what both hands
do (an object one hand hands to the other moves with whichever holds it).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from sas.arrays import FloatArray
from sas.errors import InputError
from sas.language.ast import PrimitiveKind
from sas.scene import Scene
from sas.teaching.arm_manager import ArmManager, Emitted, HandAction, Segment, SegmentationConfig
from sas.teaching.events import Command, CommandKind
from sas.teaching.mvnx import MotionCapture
from sas.teaching.retarget import HandTrajectory, RobotGeometry, retarget_arm
from sas.teaching.world import TeachingWorld


class SessionListener(Protocol):
    """What hears a session as it runs (the attentional binding)."""

    def on_sample(self, sample: int, world: TeachingWorld) -> None:
        """Every sample, after the hand moved and before the arm manager saw it."""

    def on_segment(self, segment: Segment, world: TeachingWorld) -> None:
        """A segment has just been closed by the arm manager."""

    def on_action(self, action: HandAction, world: TeachingWorld) -> None:
        """A grasp or release, before the world applies it."""

    def on_cue(self, command: Command, world: TeachingWorld) -> None:
        """A verbal cue or a pointing gesture."""


@dataclass(frozen=True, eq=False)
class SessionResult:
    """What one session produced: the retargeted hand and everything its arm manager emitted."""

    arm: str
    hand: HandTrajectory
    emitted: tuple[Emitted, ...]
    final_facts: frozenset[str]

    @property
    def segments(self) -> tuple[Segment, ...]:
        return tuple(e for e in self.emitted if isinstance(e, Segment))

    @property
    def actions(self) -> tuple[HandAction, ...]:
        return tuple(e for e in self.emitted if isinstance(e, HandAction))

    @property
    def duration_s(self) -> float:
        return float(self.hand.times_s[-1] - self.hand.times_s[0])


def command_samples(
    commands: Sequence[Command], times_s: np.ndarray, arm: str, frame_rate_hz: float
) -> dict[int, list[Command]]:
    """This arm's commands by the sample nearest their time (cues without an arm included)."""
    by_sample: dict[int, list[Command]] = {}
    last = float(times_s[-1]) + 1.0 / frame_rate_hz
    for command in commands:
        if not command.concerns(arm):
            continue
        if command.time_s > last:
            raise InputError(
                f"the {command.kind.value} command at {command.time_s} s comes after the "
                f"demonstration ends ({times_s[-1]:.3f} s)"
            )
        sample = int(np.searchsorted(times_s, command.time_s - 0.5 / frame_rate_hz))
        by_sample.setdefault(min(sample, len(times_s) - 1), []).append(command)
    return by_sample


def grip_samples(by_sample: Mapping[int, Sequence[Command]]) -> dict[int, list[bool]]:
    """The hand's ``close`` (True) and ``open`` (False) commands of ``by_sample``, in order, for
    a robot that follows the demonstration (:func:`sas.sim.follow.follow_in_mujoco`)."""
    grips: dict[int, list[bool]] = {}
    for sample, commands in by_sample.items():
        for command in commands:
            if command.kind in (CommandKind.CLOSE, CommandKind.OPEN):
                grips.setdefault(sample, []).append(command.kind is CommandKind.CLOSE)
    return grips


@dataclass(frozen=True, eq=False)
class TwoHandResult:
    """A two-hand session: each arm's :class:`SessionResult`, and every object's position at
    every sample (``objects_m[name]`` (n, 3), robot base frame)."""

    results: Mapping[str, SessionResult]
    objects_m: Mapping[str, FloatArray]


def run_two_hand_session(
    arms: Sequence[str],
    capture: MotionCapture,
    commands: Sequence[Command],
    objects_m: Mapping[str, Sequence[float]],
    geometry: RobotGeometry | None = None,
    config: SegmentationConfig | None = None,
    listener: SessionListener | None = None,
    task_scene: Scene | None = None,
) -> TwoHandResult:
    """Stream one recording through the arm managers of all ``arms`` at once (module
    docstring); the arguments are :func:`run_session`'s."""
    robot = geometry or RobotGeometry.paper_rodyman()
    hands = {arm: retarget_arm(capture, robot, arm) for arm in arms}
    if task_scene is None:
        world = TeachingWorld(objects_m, arms=tuple(arms))
    else:
        world = TeachingWorld.of_scene(task_scene, objects_m, tuple(arms))
    managers = {arm: ArmManager(arm, world.objects, config) for arm in arms}
    times = hands[arms[0]].times_s.tolist()
    by_sample = {
        arm: command_samples(
            [c for c in commands if c.arm == arm], hands[arm].times_s, arm, capture.frame_rate_hz
        )
        for arm in arms
    }
    cues = command_samples(
        [c for c in commands if c.arm is None],
        hands[arms[0]].times_s,
        arms[0],
        capture.frame_rate_hz,
    )
    positions = {arm: hands[arm].positions_m.tolist() for arm in arms}
    emitted: dict[str, list[Emitted]] = {arm: [] for arm in arms}
    tracks = np.zeros((len(times), len(world.objects), 3))
    for sample in range(len(times)):
        for arm in arms:
            world.move_hand(
                arm, times[sample], positions[arm][sample], hands[arm].rotations[sample]
            )
        tracks[sample] = world.object_rows()
        if listener is not None:
            listener.on_sample(sample, world)
        these_cues = cues.get(sample, [])
        for arm in arms:
            these = [*by_sample[arm].get(sample, ()), *these_cues]
            for item in managers[arm].step(
                times[sample],
                positions[arm][sample],
                hands[arm].rotations[sample],
                world.object_rows(),
                these,
            ):
                emitted[arm].append(item)
                _dispatch(item, world, listener)
        if listener is not None:
            for command in these_cues:
                listener.on_cue(command, world)
    for arm in arms:
        for item in managers[arm].finish():
            emitted[arm].append(item)
            _dispatch(item, world, listener)
    results = {
        arm: SessionResult(arm, hands[arm], tuple(emitted[arm]), world.facts()) for arm in arms
    }
    return TwoHandResult(
        results, {name: tracks[:, k].copy() for k, name in enumerate(world.objects)}
    )


def run_session(
    arm: str,
    capture: MotionCapture,
    commands: Sequence[Command],
    objects_m: Mapping[str, Sequence[float]],
    geometry: RobotGeometry | None = None,
    config: SegmentationConfig | None = None,
    listener: SessionListener | None = None,
    progress: Callable[[int, int], None] | None = None,
    task_scene: Scene | None = None,
) -> SessionResult:
    """Stream the demonstration of ``arm`` through its arm manager (see the module docstring).

    ``objects_m`` gives each object's position at the start (robot base frame). ``progress``
    is called as ``progress(done, total)`` every second of demonstration. ``task_scene``: the
    task's scene, whose fact bindings, shapes and areas make the teaching world's facts
    (default: the pizza scene's bindings, :func:`sas.teaching.world.pizza_facts`).
    """
    hand = retarget_arm(capture, geometry or RobotGeometry.paper_rodyman(), arm)
    if task_scene is None:
        world = TeachingWorld(objects_m, arms=(arm,))
    else:
        world = TeachingWorld.of_scene(task_scene, objects_m, (arm,))
    manager = ArmManager(arm, world.objects, config)
    by_sample = command_samples(commands, hand.times_s, arm, capture.frame_rate_hz)
    positions = hand.positions_m.tolist()
    times = hand.times_s.tolist()
    emitted: list[Emitted] = []
    total = len(times)
    report_every = max(1, round(capture.frame_rate_hz))
    for sample in range(total):
        world.move_hand(arm, times[sample], positions[sample], hand.rotations[sample])
        if listener is not None:
            listener.on_sample(sample, world)
        these = by_sample.get(sample, ())
        for item in manager.step(
            times[sample], positions[sample], hand.rotations[sample], world.object_rows(), these
        ):
            emitted.append(item)
            _dispatch(item, world, listener)
        if listener is not None:
            for command in these:
                if command.kind in (CommandKind.CUE, CommandKind.POINT):
                    listener.on_cue(command, world)
        if progress is not None and (sample % report_every == 0 or sample == total - 1):
            progress(sample + 1, total)
    for item in manager.finish():
        emitted.append(item)
        _dispatch(item, world, listener)
    return SessionResult(arm, hand, tuple(emitted), world.facts())


def _dispatch(item: Emitted, world: TeachingWorld, listener: SessionListener | None) -> None:
    if isinstance(item, Segment):
        if listener is not None:
            listener.on_segment(item, world)
        world.observe()
        return
    if listener is not None:
        listener.on_action(item, world)
    if item.kind is PrimitiveKind.GRASP and item.object is not None:
        world.grasp(item.arm, item.object)
    elif item.kind is PrimitiveKind.RELEASE:
        world.release(item.arm)

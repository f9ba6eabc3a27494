"""The synthetic teacher's plan: the robot-hand path it aims at, and its commands.

Like the paper's teacher, who watches the simulated robot while demonstrating, the synthetic
teacher aims the *robot's* hand: each step of its script is a motion template
(:mod:`sas.scene.templates`) drawn on the hand path (:mod:`sas.teaching.hand_path`) by
:mod:`sas.teaching.motions`, with the objects' shapes from the task's scene. The other arm
rests at its home.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from sas.arrays import FloatArray
from sas.errors import InputError
from sas.scene import MotionTemplate, Scene, TemplateKind, pizza_scene
from sas.teaching import motions
from sas.teaching.events import Command
from sas.teaching.hand_path import FRAME_RATE_HZ, HandPath, Pose
from sas.teaching.motions import PRE_GRASP_HEIGHT_M
from sas.teaching.scene import TeachingScene
from sas.teaching.script import ScriptStep, Verb, parse_script

__all__ = [
    "FRAME_RATE_HZ",
    "PRE_GRASP_HEIGHT_M",
    "PlannedMotion",
    "perform",
    "plan_session",
    "template_of",
    "templates_of",
]

_KIND_OF = {
    Verb.TAKE: TemplateKind.GRASP,
    Verb.POUR: TemplateKind.POUR_OVER,
    Verb.PUT_BACK: TemplateKind.PUT_BACK,
    Verb.PLACE_ON: TemplateKind.PLACE_ON,
    Verb.PLACE_INTO: TemplateKind.PLACE_INTO,
    Verb.RELEASE: TemplateKind.RELEASE,
    Verb.SLIDE: TemplateKind.SLIDE,
}


@dataclass(frozen=True, eq=False)
class PlannedMotion:
    """The robot-hand path the teacher aimed at, before the suit's noise (robot base frame).

    ``hand_m`` (n, 3) and ``hand_rotations`` (n, 3, 3) per arm; ``object_positions_m`` (n, 3)
    per object (a held object moves with the hand); ``commands`` with their exact times.
    """

    times_s: FloatArray
    hand_m: Mapping[str, FloatArray]
    hand_rotations: Mapping[str, FloatArray]
    object_positions_m: Mapping[str, FloatArray]
    commands: tuple[Command, ...]


def templates_of(scene: Scene) -> dict[str, MotionTemplate]:
    """The verbs of ``scene`` that declare a motion template, with it."""
    return {
        verb: effect.template
        for verb, effect in scene.actions.items()
        if effect.template is not None
    }


def plan_session(
    arm: str,
    script: str | Sequence[ScriptStep],
    scene: TeachingScene,
    seed: int,
    clearance_m: float = 0.13,
    task_scene: Scene | None = None,
) -> PlannedMotion:
    """The teacher's plan for a one-arm session: the hand path of ``arm`` and the commands.

    ``script`` is a script's text (:mod:`sas.teaching.script`) or its steps; ``task_scene``
    gives the objects' shapes, the table and the verbs' templates (default: the pizza's).
    ``clearance_m`` is how far the hand keeps from the centre of every sphere it is not meant
    to enter (the proximity radius plus a margin).
    """
    if arm not in scene.home_m:
        raise InputError(f"unknown arm {arm!r} (arms: {', '.join(scene.home_m)})")
    model = task_scene or pizza_scene()
    verbs = templates_of(model)
    steps = parse_script(script, verbs) if isinstance(script, str) else tuple(script)
    rng = np.random.default_rng([seed, 1])
    start = Pose(np.array(scene.home_m[arm], dtype=float), np.eye(3))
    path = HandPath(
        arm=arm,
        scene=scene,
        rng=rng,
        clearance_m=clearance_m,
        pose=start,
        geometries={n: o.geometry() for n, o in model.objects.items() if o.shape is not None},
        table_height_m=model.table_height_m,
    )
    for step in steps:
        perform(path, step, template_of(step, verbs))
    path.hold(0.5)
    count = len(path.positions)
    hand = {arm: np.array(path.positions)}
    rotations = {arm: np.array(path.rotations)}
    for other, home in scene.home_m.items():
        if other != arm:
            hand[other] = np.tile(np.array(home, dtype=float), (count, 1))
            rotations[other] = np.tile(np.eye(3), (count, 1, 1))
    return PlannedMotion(
        times_s=np.arange(count) / FRAME_RATE_HZ,
        hand_m=hand,
        hand_rotations=rotations,
        object_positions_m={name: np.array(track) for name, track in path.object_tracks.items()},
        commands=tuple(path.commands),
    )


def template_of(step: ScriptStep, verbs: Mapping[str, MotionTemplate]) -> MotionTemplate | None:
    """The template a step performs: its own, else the scene's first of its kind, else the
    kind's defaults (None for pointing)."""
    if step.template is not None:
        return step.template
    kind = _KIND_OF.get(step.verb)
    if kind is None:
        return None
    return next((t for t in verbs.values() if t.kind is kind), MotionTemplate(kind))


def perform(path: HandPath, step: ScriptStep, template: MotionTemplate | None) -> None:
    verb = step.verb
    if verb is Verb.POINT:
        assert step.object is not None
        motions.point_at(path, step.object)
        return
    assert template is not None
    kind = template.kind
    if kind.two_arm:
        raise InputError(
            f"script: '{step.text()}' needs both hands: the two-hand teacher demonstrates it "
            f"(sas.teaching.pair_plan)"
        )
    if kind.grasps:
        assert step.object is not None
        if path.held is not None:
            raise InputError(f"script: '{step.text()}' while holding {path.held}")
        path.scene.position(step.object)
    if kind.needs_held:
        if path.held is None:
            raise InputError(f"script: '{step.text()}' with an empty {path.arm} hand")
        if step.object is not None and step.object != path.held:
            raise InputError(f"script: '{step.text()}' while holding {path.held}")
    target = step.target or template.target or None
    if kind.needs_target:
        if target is None:
            raise InputError(f"script: '{step.text()}' names no object to go to")
        path.scene.position(target)
    if kind is TemplateKind.GRASP:
        assert step.object is not None
        motions.reach_and_grasp(path, step.object)
    elif kind is TemplateKind.POUR_OVER:
        assert target is not None
        motions.pour_over(path, target, template)
    elif kind is TemplateKind.PUT_BACK:
        motions.put_back(path)
    elif kind is TemplateKind.PLACE_ON:
        assert target is not None
        motions.place_on(path, target, template)
    elif kind is TemplateKind.PLACE_INTO:
        assert target is not None
        motions.place_into(path, target, template)
    elif kind is TemplateKind.RELEASE:
        motions.release(path)
    else:
        assert step.object is not None and target is not None
        motions.slide(path, step.object, target, template)

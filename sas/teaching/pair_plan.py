"""The synthetic teacher's plan for a demonstration with both hands: one clock, two hand paths.

A task with two-arm leaves (a handover, a two-handed lift and carry) is demonstrated in ONE
session in which both hands work, as a person in the suit would do it: the steps of a two-hand
script (:class:`~sas.teaching.derive.HandStep`, derived from the task by
:func:`~sas.teaching.derive.derive_two_hand_script`) are performed one after another; a one-arm
step by its arm's hand (the motion templates of :mod:`sas.teaching.motions`, as in a one-arm
session) while the other hand waits where it is, a two-arm step by both hands
(:mod:`sas.teaching.pair_motions`). The two paths share where the objects stand, so an object
one hand put down (or handed over) is where the other hand finds it. The result is one
:class:`~sas.teaching.plan.PlannedMotion` with both hands' paths and both hands' commands,
which the human body performs into one MVNX file (:mod:`sas.teaching.human`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from sas.errors import InputError
from sas.scene import Scene, TemplateKind
from sas.teaching import pair_motions
from sas.teaching.derive import HandStep
from sas.teaching.hand_path import FRAME_RATE_HZ, HandPath, Pose
from sas.teaching.plan import PlannedMotion, perform, template_of, templates_of
from sas.teaching.scene import TeachingScene


def plan_two_hands(
    steps: Sequence[HandStep],
    scene: TeachingScene,
    seed: int,
    task_scene: Scene,
    clearance_m: float = 0.13,
) -> PlannedMotion:
    """Both hands' paths and commands for ``steps`` (module docstring), in ``task_scene``'s
    shapes and templates, objects where ``scene`` puts them; ``seed`` varies the motion."""
    verbs = templates_of(task_scene)
    rng = np.random.default_rng([seed, 1])
    placed: dict[str, np.ndarray] = {}
    geometries = {n: o.geometry() for n, o in task_scene.objects.items() if o.shape is not None}
    paths = {
        arm: HandPath(
            arm=arm,
            scene=scene,
            rng=rng,
            clearance_m=clearance_m,
            pose=Pose(np.array(home, dtype=float), np.eye(3)),
            geometries=geometries,
            table_height_m=task_scene.table_height_m,
            placed=placed,
        )
        for arm, home in scene.home_m.items()
    }
    for hand_step in steps:
        unknown = [arm for arm in hand_step.arms if arm not in paths]
        if unknown:
            raise InputError(f"two-hand script: no arm {unknown[0]!r} (arms: {', '.join(paths)})")
        template = template_of(hand_step.step, verbs)
        if template is None or not template.kind.two_arm:
            if len(hand_step.arms) != 1:
                raise InputError(f"two-hand script: '{hand_step.step.text()}' is a one-arm step")
            perform(paths[hand_step.arms[0]], hand_step.step, template)
        else:
            _perform_two_arm(paths, hand_step, template.kind)
        pair_motions.sync(*paths.values())
    for path in paths.values():
        path.hold(0.5)
    count = len(next(iter(paths.values())).positions)
    return PlannedMotion(
        times_s=np.arange(count) / FRAME_RATE_HZ,
        hand_m={arm: np.array(path.positions) for arm, path in paths.items()},
        hand_rotations={arm: np.array(path.rotations) for arm, path in paths.items()},
        object_positions_m=_object_tracks(list(paths.values()), scene),
        commands=tuple(
            sorted((c for p in paths.values() for c in p.commands), key=lambda c: c.time_s)
        ),
    )


def _perform_two_arm(paths: dict[str, HandPath], hand_step: HandStep, kind: TemplateKind) -> None:
    if len(hand_step.arms) != 2:
        raise InputError(f"two-hand script: '{hand_step.step.text()}' needs two arms")
    leader, follower = (paths[arm] for arm in hand_step.arms)
    step = hand_step.step
    if kind is TemplateKind.HANDOVER:
        if step.object is None or hand_step.meet_m is None:
            raise InputError("two-hand script: a handover needs its object and a meeting point")
        pair_motions.handover(leader, follower, step.object, np.array(hand_step.meet_m))
    elif kind is TemplateKind.LIFT:
        if step.object is None:
            raise InputError("two-hand script: a lift needs its object")
        pair_motions.lift(leader, follower, step.object)
    else:
        if step.target is None or step.template is None:
            raise InputError("two-hand script: a carry needs the object to carry it onto")
        pair_motions.carry(leader, follower, step.target, step.template)


def _object_tracks(paths: list[HandPath], scene: TeachingScene) -> dict[str, np.ndarray]:
    """Each object's position at every sample: the track of a hand that holds it then, else
    where the paths agree it stands."""
    tracks: dict[str, np.ndarray] = {}
    for name in scene.objects:
        merged = np.array(paths[0].object_tracks[name])
        for path in paths:
            holding = np.array([held == name for held in path.held_log])
            merged[holding] = np.array(path.object_tracks[name])[holding]
        tracks[name] = merged
    return tracks

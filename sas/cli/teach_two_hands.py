"""``sas teach`` for a task with two-arm leaves: one demonstration with both hands.

``sas teach --synthetic --ltm ltm/handover.schema`` (the synthetic teacher with both hands in
one session) or ``sas teach --ltm T.schema --arm both --demo F.mvnx --events F.events.jsonl
--scene F.scene.json`` (a recording of both hands), taught by
:func:`sas.teaching.teach.teach_two_hand_demonstration` (docs/teaching.md, *Teaching with both
hands*); the options that do not apply to it are refused.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path
from typing import Any

from sas.errors import InputError


def two_hand_teacher(args: argparse.Namespace, base: Any, scripts_given: bool) -> Any:
    """The two-hand teaching of a task with two-arm leaves (one demonstration with both hands:
    ``--synthetic`` with both arms, or ``--arm both --demo F.mvnx``): the function that
    teaches it, else None."""
    from sas.ltm.learned import abstract_view

    if not abstract_view(base).has_two_arm_tasks:
        return None
    if args.synthetic and args.arms == "both" and not args.arm:
        if scripts_given or args.follow:
            raise InputError(
                "a task with two-arm leaves is demonstrated with both hands from a script "
                "derived from the task: drop --script and --follow"
            )
        return synthetic_two_hands
    if not args.synthetic and args.arm == "both":
        return recorded_two_hands
    return None


def synthetic_two_hands(
    args: argparse.Namespace, base: Any, task: Any, segmentation: Any, task_scene: Any, console: Any
) -> Any:
    from sas.teaching.scene import read_scene
    from sas.teaching.teach import synthetic_two_hand_demonstration, teach_two_hand_demonstration

    if task_scene is None:
        raise InputError("a two-hand demonstration needs the task's scene file beside it")
    given = read_scene(args.scene) if args.scene else None
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(args.keep_demos) if args.keep_demos else Path(scratch)
        demonstration = synthetic_two_hand_demonstration(
            base, task, folder, args.seed, task_scene, given
        )
        console.print(f"both hands demonstrate in one session ({demonstration.source})")
        return teach_two_hand_demonstration(base, task, demonstration, task_scene, segmentation)


def recorded_two_hands(
    args: argparse.Namespace, base: Any, task: Any, segmentation: Any, task_scene: Any, console: Any
) -> Any:
    from sas.teaching.scene import read_scene, teaching_scene
    from sas.teaching.teach import recorded_demonstration, teach_two_hand_demonstration

    if not (args.demo and args.events):
        raise InputError("give --demo and --events with --arm both")
    if task_scene is None:
        raise InputError("a two-hand demonstration needs the task's scene file beside it")
    scene = read_scene(args.scene) if args.scene else teaching_scene(base.arms[0], 0, task_scene)
    demonstration = recorded_demonstration("both", args.demo, args.events, scene)
    return teach_two_hand_demonstration(base, task, demonstration, task_scene, segmentation)


def two_hand_summary(outcome: Any, console: Any, verbose: bool) -> None:
    from sas.language.printer import term_str

    for episode in outcome.episodes:
        console.print(
            f"{'+'.join(episode.arms)}: {episode.episode.value} of {episode.object}"
            + (f" onto {episode.target}" if episode.target else "")
            + f", {len(episode.motion.phases)} phases"
        )
    for teaching in outcome.teachings:
        for subtask in teaching.subtasks:
            console.print(f"{term_str(subtask.term)}: {len(subtask.items)} items")
    if outcome.unbound:
        console.print(f"[yellow]{len(outcome.unbound)} item(s) not bound to any subtask[/]")
    if verbose:
        for decision in outcome.decisions:
            console.print(decision.reason, markup=False)


def refuse_one_arm(base: Any, task: Any) -> None:
    """:class:`InputError` for one arm's recording of a task with two-arm leaves: the task does
    not unfold in a one-arm WM, so nothing would be bound."""
    from sas.language.printer import term_str
    from sas.ltm.learned import abstract_view

    if abstract_view(base).has_two_arm_tasks:
        raise InputError(
            f"{term_str(task)} has two-arm leaves, so one arm's demonstration cannot be bound "
            f"to it (the task does not unfold for one arm): teach it from a recording of both "
            f"hands with --arm both"
        )

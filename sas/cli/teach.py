"""``sas teach``: learn a task from a demonstration (or from the shipped synthetic teacher).

    sas teach --task pizza --arm left --demo demo.mvnx --events demo.events.jsonl \\
              [--scene demo.scene.json] [--ltm ltm/pizza.schema] --out learned.schema
    sas teach --synthetic [--seed N] [--arms both|left|right] [--out learned.schema]
              [--ltm my.schema --task T --script "take tomato, pour on pizza, put it back"]
              [--script-left STEPS] [--script-right STEPS] [--scene my.scene.json]

A session streams the demonstration through retargeting (Eq. 1), the arm manager's online
segmentation, the learning of each segment and the attentional binding of segments to the task's
subtasks, with a progress bar, then writes the learned LTM (``.schema`` + ``.primitives.npz``)
and prints a summary per subtask. ``--synthetic`` teaches each arm in its own session (both by
default) and merges them into one learned LTM; ``--script`` (or ``--script-left``,
``--script-right``) says what it demonstrates (:mod:`sas.teaching.script`; default: the task
scene's script for the arm, else one derived from the task, :mod:`sas.teaching.derive`) and
``--scene`` where the objects are (default: where the task's scene file puts them,
:func:`sas.scene.teaching_positions`), so that a task of one's own can be taught.
``--ltm`` may be a learned LTM: teaching then extends it (another arm, another topping) and keeps
what it had.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path
from typing import Any

from sas.cli.numbers import SEED, number_in
from sas.cli.teach_two_hands import refuse_one_arm, two_hand_summary, two_hand_teacher
from sas.errors import InputError


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "teach",
        help="learn a task from a demonstration (MVNX + events) or the synthetic teacher",
        description="Segment, learn and bind a demonstration (one arm's, or both hands' for a "
        "task with two-arm leaves) to a task's subtasks and write the learned LTM.",
    )
    parser.add_argument(
        "--task", help="task to teach (default: the LTM's top-level task, e.g. pizza)"
    )
    parser.add_argument(
        "--arm",
        help="the arm the demonstration teaches (with --demo); both: one recording with both "
        "hands, for a task with two-arm leaves (a handover, a two-handed carry)",
    )
    parser.add_argument("--demo", metavar="FILE.mvnx", help="Xsens MVNX recording")
    parser.add_argument("--events", metavar="FILE", help="the teacher's commands (JSON Lines)")
    parser.add_argument(
        "--scene",
        metavar="FILE.json",
        help="object positions during the demonstration (with --synthetic: where the teacher "
        "finds the objects of its script; default: the task's .scene.toml, its teaching "
        "layout of the arm, else its drawn layout: the pizza's bottles on the arm's side)",
    )
    parser.add_argument(
        "--ltm",
        metavar="FILE.schema",
        help="task LTM, abstract or learned (default: shipped pizza)",
    )
    parser.add_argument(
        "--out",
        metavar="FILE.schema",
        help="learned LTM to write (default: learned.schema here, which must not exist yet)",
    )
    parser.add_argument(
        "--synthetic", action="store_true", help="demonstrate with the shipped synthetic teacher"
    )
    parser.add_argument("--seed", type=SEED, default=0, help="seed of the synthetic teacher")
    parser.add_argument(
        "--arms",
        default="both",
        help="arms the synthetic teacher demonstrates: both, left, right (a task with two-arm "
        "leaves: both, in one session with both hands)",
    )
    parser.add_argument(
        "--script",
        metavar="STEPS",
        help="what the synthetic teacher demonstrates with every arm, e.g. 'take tomato, pour "
        "on pizza, put it back' or 'take red, put red on base' (default: the scene's script "
        "for the arm, else one derived from the task: a symbolic run with that arm alone)",
    )
    for arm in ("left", "right"):
        parser.add_argument(
            f"--script-{arm}",
            metavar="STEPS",
            help=f"what the synthetic teacher demonstrates with the {arm} arm (overrides --script)",
        )
    parser.add_argument(
        "--keep-demos", metavar="DIR", help="keep the synthetic MVNX/events/scene files in DIR"
    )
    parser.add_argument(
        "--radius",
        type=number_in(0.0, 1.0, low_open=True),
        default=0.10,
        help="proximity sphere radius r, m (default 0.1)",
    )
    parser.add_argument(
        "--hysteresis",
        type=number_in(0.0, 0.5),
        default=0.01,
        help="leaving hysteresis, m (default 0.01)",
    )
    parser.add_argument(
        "--follow", action="store_true", help="make the MuJoCo robot follow the demonstration"
    )
    parser.add_argument(
        "--video", metavar="FILE.mp4", help="with --follow: film it (one file per arm)"
    )
    parser.add_argument("--verbose", "-v", action="store_true", help="print every binding")
    parser.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from rich.console import Console

    from sas.executive.root import check_task, default_task
    from sas.language.parser import parse_task
    from sas.resources import shipped_ltm
    from sas.scene import task_scene_of
    from sas.teaching.arm_manager import SegmentationConfig
    from sas.teaching.teach import open_base, prepare_output, write_taught

    console = Console()
    base_path = Path(args.ltm) if args.ltm else shipped_ltm("pizza.schema")
    base, parameters = open_base(base_path)
    task = parse_task(args.task) if args.task else default_task(base)
    check_task(base, task)
    out = Path(args.out or "learned.schema")
    if args.out is None and (out.exists() or out.is_symlink()):
        raise InputError(f"{out} exists: pass --out {out} to replace it, or another --out")
    prepare_output(out)
    segmentation = SegmentationConfig(args.radius, args.hysteresis)
    task_scene = task_scene_of(base_path)
    two_hands = two_hand_teacher(args, base, _scripts_given(args))
    if two_hands is not None:
        outcomes = [two_hands(args, base, task, segmentation, task_scene, console)]
    elif args.synthetic:
        if args.demo or args.events:
            raise InputError("--synthetic makes its own demonstrations: drop --demo/--events")
        if args.arm:
            raise InputError("--arm goes with --demo; the synthetic teacher takes --arms")
        outcomes = _synthetic(args, base, task, segmentation, task_scene, console)
    else:
        if _scripts_given(args):
            raise InputError("--script demonstrates with the synthetic teacher: add --synthetic")
        if not (args.demo and args.events and args.arm):
            raise InputError("give --arm, --demo and --events (or --synthetic)")
        refuse_one_arm(base, task)
        outcomes = [_recorded(args, base, task, segmentation, task_scene, console)]
    write_taught(out, base_path, base, outcomes, parameters)
    for outcome in outcomes:
        if two_hands is not None:
            two_hand_summary(outcome, console, args.verbose)
        else:
            _summary(outcome, console, args.verbose)
    if args.video and not args.follow:
        raise InputError("--video films the robot following: add --follow")
    if args.follow:
        for outcome in outcomes:
            _follow(outcome, args.video, len(outcomes) > 1, console)
    console.print(f"wrote {out} and {out.name.removesuffix('.schema')}.primitives.npz")
    return 0


def _progress(console: Any, label: str) -> tuple[Any, Any]:
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    bar = Progress(
        TextColumn(label),
        BarColumn(),
        TextColumn("{task.completed}/{task.total} samples"),
        TimeRemainingColumn(),
        console=console,
        transient=False,
    )
    return bar, bar.add_task(label, total=None)


def _teach(
    base: Any, task: Any, demonstration: Any, segmentation: Any, task_scene: Any, console: Any
) -> Any:
    from sas.teaching.teach import teach_demonstration

    bar, handle = _progress(console, f"teaching {demonstration.source}")
    with bar:
        return teach_demonstration(
            base,
            task,
            demonstration,
            segmentation,
            progress=lambda done, total: bar.update(handle, completed=done, total=total),
            task_scene=task_scene,
        )


def _recorded(
    args: argparse.Namespace, base: Any, task: Any, segmentation: Any, task_scene: Any, console: Any
) -> Any:
    from sas.teaching.scene import read_scene, teaching_scene
    from sas.teaching.teach import recorded_demonstration

    if args.arm not in base.arms:
        raise InputError(f"unknown arm {args.arm!r} (arms: {', '.join(base.arms)})")
    scene = read_scene(args.scene) if args.scene else teaching_scene(args.arm, 0, task_scene)
    demonstration = recorded_demonstration(args.arm, args.demo, args.events, scene)
    return _teach(base, task, demonstration, segmentation, task_scene, console)


def _scripts_given(args: argparse.Namespace) -> bool:
    return any(v is not None for v in (args.script, args.script_left, args.script_right))


def _script_of(args: argparse.Namespace, arm: str) -> str | None:
    """The script given for ``arm``; None: the scene's default, else derived from the task."""
    own: str | None = getattr(args, f"script_{arm}", None)
    return own if own is not None else args.script


def _synthetic(
    args: argparse.Namespace, base: Any, task: Any, segmentation: Any, task_scene: Any, console: Any
) -> list[Any]:
    from sas.teaching.derive import script_text
    from sas.teaching.scene import read_scene, teaching_scene
    from sas.teaching.teach import check_scripts, demonstration_script, synthetic_demonstration

    arms = list(base.arms) if args.arms == "both" else [args.arms]
    for arm in arms:
        if arm not in base.arms:
            raise InputError(f"unknown arm {arm!r} (arms: both, {', '.join(base.arms)})")
    for arm in ("left", "right"):
        if getattr(args, f"script_{arm}") is not None and arm not in arms:
            raise InputError(f"--script-{arm} given but the teacher demonstrates {args.arms}")
    scripts = {arm: _script_of(args, arm) for arm in arms}
    check_scripts(base, scripts, args.task, task_scene)
    given = read_scene(args.scene) if args.scene else None
    outcomes = []
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(args.keep_demos) if args.keep_demos else Path(scratch)
        for k, arm in enumerate(arms):
            seed = args.seed + k
            script = demonstration_script(base, task, arm, seed, scripts[arm], task_scene)
            if not isinstance(script, str):
                console.print(f"{arm} arm demonstrates (derived from the task): "
                              f"{script_text(script)}")  # fmt: skip
            scene = given or teaching_scene(arm, seed, task_scene)
            demonstration = synthetic_demonstration(arm, folder, seed, script, scene, task_scene)
            outcomes.append(_teach(base, task, demonstration, segmentation, task_scene, console))
    return outcomes


def _follow(outcome: Any, video: str | None, per_arm: bool, console: Any) -> None:
    from sas.sim.follow import follow_in_mujoco
    from sas.teaching.session import command_samples, grip_samples

    hand = outcome.result.hand
    arm = outcome.teaching.arm
    film = None
    if video is not None:
        path = Path(video)
        film = path.with_name(f"{path.stem}_{arm}{path.suffix}") if per_arm else path
    rate = 1.0 / max(float(hand.times_s[1] - hand.times_s[0]), 1e-6)
    commands = command_samples(outcome.commands, hand.times_s, arm, rate)
    with console.status(f"the MuJoCo robot follows the {arm} demonstration"):
        report = follow_in_mujoco(
            arm,
            hand.times_s,
            hand.positions_m,
            hand.rotations,
            grip_samples(commands),
            outcome.scene.objects,
            video=film,
        )
    grasped = ", ".join(g or "nothing" for g in report.grasped) or "nothing"
    console.print(
        f"{arm} robot hand followed within {report.median_error_m * 1000:.1f} mm (median), "
        f"{report.p95_error_m * 1000:.1f} mm (95 %); grasped {grasped}; physics facts: "
        f"{', '.join(sorted(report.facts))}" + (f"; video {film}" if film else "")
    )


def _summary(outcome: Any, console: Any, verbose: bool) -> None:
    from rich.table import Table

    from sas.language.ast import PrimitiveKind
    from sas.language.printer import term_str
    from sas.teaching.arm_manager import Segment

    result = outcome.result
    table = Table(
        title=f"{outcome.teaching.arm} arm: {result.duration_s:.1f} s demonstrated, "
        f"{len(result.segments)} segments, {len(result.actions)} hand actions"
    )
    for column in ("subtask", "segments", "FOA", "NOA", "grasps"):
        table.add_column(column, justify="left" if column == "subtask" else "right")
    for subtask in outcome.teaching.subtasks:
        segments = [i for i in subtask.items if isinstance(i, Segment)]
        foa = sum(1 for s in segments if s.kind is PrimitiveKind.FOA)
        table.add_row(
            term_str(subtask.term),
            str(len(segments)),
            str(foa),
            str(len(segments) - foa),
            str(len(subtask.items) - len(segments)),
        )
    console.print(table)
    per_parent: dict[str, list[Any]] = {}
    for subtask in outcome.teaching.subtasks:
        per_parent.setdefault(subtask.parent or "-", []).extend(subtask.items)
    for parent, items in per_parent.items():
        segments = [i for i in items if isinstance(i, Segment)]
        noa = sum(1 for s in segments if s.kind is PrimitiveKind.NOA)
        console.print(
            f"{parent}: {len(segments)} segments ({noa} NOA), "
            f"{len(items) - len(segments)} grasping actions"
        )
    others = sorted(
        {c.arm for c in outcome.commands if c.kind.is_hand and c.arm != outcome.teaching.arm}
    )
    if others:
        console.print(
            f"[yellow]hand commands for the {', '.join(others)} arm ignored: this session "
            f"teaches the {outcome.teaching.arm} arm[/]"
        )
    if outcome.unbound:
        console.print(f"[yellow]{len(outcome.unbound)} item(s) not bound to any subtask[/]")
    if verbose:
        for decision in outcome.decisions:
            console.print(decision.reason, markup=False)

"""``sas run FILE.schema --world symbolic``: run a task to completion under the executive.

Prints per-arm timelines and the decision log, and with ``--trace FILE.jsonl`` streams a JSON
Lines trace that ``sas replay`` rebuilds any cycle's working memory from. The scene defaults to
the one named like the task file (``pizza.schema`` -> ``pizza.scene.toml``) next to it, else the
shipped one of that name. Worlds are built by name through :mod:`sas.world.factory`.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from collections.abc import Callable, Mapping
from contextlib import AbstractContextManager
from pathlib import Path
from typing import TYPE_CHECKING, Any

from sas.cli.lazy import LazyChoices
from sas.cli.numbers import SEED, number_in
from sas.cli.options import add_look_ahead_option
from sas.cli.serve import ServedRun, add_server_options
from sas.errors import InputError

if TYPE_CHECKING:
    import numpy as np

    from sas.executive import Executive, RunResult
    from sas.executive.pacing import Pacer
    from sas.executive.timeline import Timeline
    from sas.scene import Scene


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "run",
        help="run a task to completion on a world",
        description="Run TASK of FILE (default: its top-level task) under the attentional "
        "executive, print per-arm timelines and the decision log.",
    )
    parser.add_argument("file", metavar="FILE", help=".schema file with the task")
    parser.add_argument(
        "--world",
        default="symbolic",
        choices=LazyChoices("sas.world.factory:world_names"),
        metavar="WORLD",  # a metavar, so that argparse reads the choices only for help
        help="world to run on: %(choices)s (default: %(default)s)",
    )
    parser.add_argument(
        "--arms", default="both", help="both, or one arm name (left, right): the arms to use"
    )
    parser.add_argument("--seed", type=SEED, default=0, help="seed of the object positions")
    parser.add_argument("--task", help="task to run, e.g. pizza or add(A,tomato)")
    parser.add_argument(
        "--fault",
        action="append",
        default=[],
        metavar="FAULT",
        help='inject a fault, e.g. "arm_disabled(left, 4)" (repeatable; docs/faults.md)',
    )
    parser.add_argument("--scene", help="scene file (default: FILE's .scene.toml)")
    parser.add_argument("--trace", metavar="FILE.jsonl", help="write a JSON Lines trace")
    parser.add_argument(
        "--max-cycles", type=int, default=1_000_000, help="give up after this many cycles"
    )
    parser.add_argument("--quiet", action="store_true", help="print only the summary")
    parser.add_argument(
        "--live", action="store_true", help="show the WM, arms and decisions live while running"
    )
    parser.add_argument(
        "--video", metavar="FILE.mp4", help="record the run (--world mujoco), 10 frames/s"
    )
    parser.add_argument(
        "--frames",
        type=float,
        metavar="FPS",
        help="keep FPS camera frames a simulated second next to the --trace, for sas serve "
        "(--world mujoco; e.g. 2; default: none, rendering costs time)",
    )
    add_look_ahead_option(parser)
    parser.add_argument(
        "--serve", action="store_true", help="watch the run in a browser (see --host, --port)"
    )
    parser.add_argument(
        "--pace",
        type=number_in(0.0, 1e6, low_open=True),
        metavar="FACTOR",
        help="run at most FACTOR times real time, to watch it (e.g. 1; default: as fast as it "
        "goes); the run and its trace are the same",
    )
    add_server_options(parser)
    parser.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from sas.executive import CycleReport, Executive, ExecutiveConfig, run_until_done
    from sas.executive.pacing import Pacer
    from sas.executive.timeline import Timeline
    from sas.faults import FaultInjector, parse_fault
    from sas.faults.supervisor import run_supervised
    from sas.ltm import load_ltm
    from sas.scene import load_scene, scene_path_for
    from sas.sim.video import video_recording
    from sas.trace import TraceWriter, trace_header
    from sas.viz.live import live_observer
    from sas.world.factory import WorldRequest, make_world

    if args.max_cycles < 1:
        raise InputError(f"--max-cycles must be positive, not {args.max_cycles}")
    if args.frames is not None and not args.frames > 0:
        raise InputError(f"--frames must be a positive number a second, not {args.frames}")
    if args.frames is not None and args.trace is None:
        raise InputError("--frames keeps camera frames next to the trace: give --trace too")
    schema_file = Path(args.file)
    ltm = load_ltm(schema_file)
    arms = _arms(args.arms, ltm.arms)
    scene_file = scene_path_for(schema_file, args.scene)
    scene = load_scene(scene_file)
    faults = [parse_fault(text) for text in args.fault]
    world = make_world(args.world, WorldRequest(ltm, scene, args.seed, arms))
    if faults:  # the rest of the task goes on past a failed part, re-targeting reaches
        world = FaultInjector(world, faults)
        run_until_done = run_supervised
    config = ExecutiveConfig(arms=arms, keep_going=bool(faults), look_ahead=args.look_ahead)
    executive = Executive(ltm, world, config, args.task)
    timeline = Timeline()
    start_positions = dict(world.positions())
    dt_s = None if args.world == "symbolic" else executive.config.period_s
    recording = video_recording(world, args.video)
    header = trace_header(
        executive, args.world, args.seed, scene, str(scene_file), (str(schema_file),)
    )
    page = ServedRun(args, executive, world, header)
    frames = _frame_recording(world, args, header)
    with (
        frames,
        page,  # entered before page.then, which feeds the page once it serves
        recording,
        live_observer(executive, args.live, page.then(timeline.add)) as shown,
    ):
        observe = shown if args.pace is None else _paced(shown, Pacer(args.pace, world.time_s))
        if args.trace is None:
            result = run_until_done(executive, dt_s, args.max_cycles, observe)
        else:
            writer = TraceWriter(args.trace, header)
            try:
                with writer:

                    def record(report: CycleReport) -> None:
                        observe(report)
                        writer.write(report)

                    result = run_until_done(executive, dt_s, args.max_cycles, record)
                    writer.close(result)
            except KeyboardInterrupt:
                if writer.kept_cycles is not None:
                    print(
                        f"sas run: the trace of the {writer.kept_cycles} complete cycles "
                        f"before the interrupt is kept in {args.trace}",
                        file=sys.stderr,
                    )
                raise
    _print(executive, scene, start_positions, timeline, result, args)
    page.finished(result.status.value, result.reason or "")
    return 0 if result.status.value == "done" else 1


def _paced(observe: Callable[[Any], None], pacer: Pacer) -> Callable[[Any], None]:
    """``observe``, then the wait that keeps the run to its pace."""

    def paced(report: Any) -> None:
        observe(report)
        pacer()

    return paced


def _frame_recording(
    world: Any, args: argparse.Namespace, header: dict[str, Any]
) -> AbstractContextManager[None]:
    """``--frames``: the camera frames kept next to the trace (imported only then)."""
    if args.frames is None:
        return contextlib.nullcontext()
    from sas.web.camera import frame_recording

    return frame_recording(world, args.trace, args.frames, header)


def _arms(choice: str, declared: tuple[str, ...]) -> tuple[str, ...] | None:
    if choice == "both":
        return None
    if choice not in declared:
        raise InputError(f"unknown arm {choice!r} (use both, {', '.join(declared)})")
    return (choice,)


def _print(
    executive: Executive,
    scene: Scene,
    positions: Mapping[str, np.ndarray],
    timeline: Timeline,
    result: RunResult,
    args: argparse.Namespace,
) -> None:
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    from sas.language.printer import term_str

    console = Console(highlight=False)
    arms = ", ".join(executive.arms)
    console.print(
        f"[bold]sas run[/bold] {args.file}  task {term_str(executive.task)}  world {args.world}"
        f"  seed {args.seed}  arms {arms}"
    )
    if not args.quiet:
        placed = Table(title="objects at the start", show_edge=False)
        for column in ("object", "x m", "y m", "area"):
            placed.add_column(column)
        for name in executive.objects:
            if name in positions:
                p = positions[name]
                placed.add_row(name, f"{p[0]:.3f}", f"{p[1]:.3f}", scene.area_of(p) or "")
        console.print(placed)
        for arm in executive.arms:
            table = Table(title=f"{arm} arm", show_edge=False)
            for column in ("start s", "end s", "behaviour", "outcome"):
                table.add_column(column)
            for entry in timeline.of_arm(arm):
                end = "" if entry.end_s is None else f"{entry.end_s:.2f}"
                table.add_row(f"{entry.start_s:.2f}", end, entry.task, entry.status)
            console.print(table)
        console.print("[bold]decisions[/bold]")
        for time_s, decision in timeline.decisions:
            console.print(f"  {time_s:8.2f}  {escape(decision.reason)}", soft_wrap=True)
    status = result.status.value
    colour = "green" if status == "done" else "red"
    busy = "  ".join(f"{arm} busy {timeline.busy_s(arm):.1f} s" for arm in executive.arms)
    console.print(
        f"[{colour}]{status}[/{colour}] in {result.time_s:.2f} s of world time, "
        f"{result.cycles} cycles  {busy}" + (f"  ({result.reason})" if result.reason else "")
    )

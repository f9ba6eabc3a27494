"""``sas wm FILE [TASK] --at CYCLE [--trace TRACE] --out wm.svg|png|dot``: picture the WM.

Draws the working memory right after cycle CYCLE: every node's state, releaser and
postcondition truth, μ, σ, λ and emphasis e, the resources it holds, and the winners and losers
of the last contention. With ``--trace`` the WM is rebuilt by replaying the trace (which must
come from FILE); without it, FILE is run in the symbolic world (``--seed``, ``--scene``) up to
CYCLE. DOT text needs nothing; SVG, PNG and PDF are drawn with matplotlib (no Graphviz).
``--out run.gif`` or ``run.html`` (with ``--trace``) animates the WM across the whole run
(:mod:`sas.viz.animation`).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from sas.cli.numbers import DPI, SEED, integer_in, number_in
from sas.errors import InputError

#: Formats ``--out`` may name: DOT text, a picture drawn with matplotlib, an animation.
WM_FORMATS = ("dot", "svg", "png", "pdf", "gif", "html")


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "wm",
        help="draw the working memory at a cycle (DOT, SVG, PNG)",
        description="Draw the working memory of TASK of FILE right after cycle CYCLE, from a "
        "trace or from a symbolic run, as DOT text or an SVG/PNG/PDF picture.",
    )
    parser.add_argument("file", metavar="FILE", help=".schema file with the task")
    parser.add_argument("task", metavar="TASK", nargs="?", help="task (default: top-level)")
    parser.add_argument("--at", type=int, metavar="CYCLE", help="cycle, 0-based (default: last)")
    parser.add_argument("--trace", metavar="TRACE", help="trace of a run of FILE to replay")
    parser.add_argument(
        "--out",
        required=True,
        metavar="FILE",
        help="file to write: .dot, .svg, .png, .pdf, or .gif/.html (animated, needs --trace)",
    )
    parser.add_argument("--seed", type=SEED, default=0, help="seed of a symbolic run (0)")
    parser.add_argument("--scene", help="scene of a symbolic run (default: FILE's)")
    parser.add_argument("--dpi", type=DPI, help="pixels per inch, 10-600 (PNG 100, GIF 60)")
    parser.add_argument(
        "--fps", type=number_in(0.0, 60.0, low_open=True), default=1.0, help="GIF frames/s (1)"
    )
    parser.add_argument(
        "--max-frames",
        type=integer_in(1, 10_000),
        default=60,
        help="most frames in an animation (60)",
    )
    parser.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from sas.io.atomic import check_writable, write_atomic
    from sas.viz.figure_io import picture_format, save_figure
    from sas.viz.wm_dot import wm_dot
    from sas.viz.wm_picture import draw_wm

    file_format = picture_format(args.out, WM_FORMATS)
    check_writable(args.out)
    if args.at is not None and args.at < 0:
        raise InputError(f"--at must not be negative, not {args.at}")
    if file_format in ("gif", "html"):
        return _animate(args)
    frame = _frame_from_trace(args) if args.trace else _frame_from_run(args)
    title = f"{Path(args.file).name}  cycle {frame.cycle}  t={frame.time_s:.2f} s"
    if frame.marks.cycle is not None:
        title += f"  (last contention: cycle {frame.marks.cycle})"
    if file_format == "dot":
        write_atomic(args.out, wm_dot(frame.snapshot, frame.marks, title))
    else:
        save_figure(draw_wm(frame.snapshot, frame.marks, title, args.dpi or 100.0), args.out)
    print(f"wrote {args.out}: {len(frame.snapshot)} nodes at cycle {frame.cycle}")
    return 0


def _animate(args: argparse.Namespace) -> int:
    from sas.viz.animation import animate_wm

    if args.trace is None:
        raise InputError(f"an animated WM ({args.out}) is drawn from a run's --trace")
    count = animate_wm(_trace_of(args), args.out, args.fps, args.max_frames, args.dpi or 60.0)
    print(f"wrote {args.out}: {count} frames")
    return 0


def _trace_of(args: argparse.Namespace) -> Any:
    """The trace of ``--trace``, checked to come from FILE (and TASK, if given)."""
    from sas.executive.root import parse_task
    from sas.ltm import load_ltm, term_str
    from sas.trace import load_trace
    from sas.trace.writer import ltm_text

    trace = load_trace(args.trace)
    if ltm_text(load_ltm(args.file)) != trace.header.get("ltm_text"):
        raise InputError(f"{args.trace} was not recorded from {args.file} (its LTM differs)")
    if args.task is not None and term_str(parse_task(args.task)) != trace.header.get("task"):
        raise InputError(f"{args.trace} ran task {trace.header.get('task')}, not {args.task}")
    return trace


def _frame_from_trace(args: argparse.Namespace) -> Any:
    from sas.viz.trace_frames import trace_frames

    trace = _trace_of(args)
    last = None
    for frame in trace_frames(trace):
        last = frame
        if frame.cycle == args.at:
            return frame
    if last is None or args.at is not None:
        what = "no cycles" if last is None else f"cycles 0..{last.cycle}, not {args.at}"
        raise InputError(f"{args.trace}: the trace has {what}")
    return last


def _frame_from_run(args: argparse.Namespace) -> Any:
    from sas.executive import Executive
    from sas.ltm import load_ltm
    from sas.scene import load_scene, scene_path_for
    from sas.viz.contention_marks import ContentionMarks
    from sas.viz.trace_frames import frame_after
    from sas.wm.alive import RunOutcome
    from sas.world.factory import WorldRequest, make_world

    schema_file = Path(args.file)
    ltm = load_ltm(schema_file)
    scene = load_scene(scene_path_for(schema_file, args.scene))
    world = make_world("symbolic", WorldRequest(ltm, scene, args.seed))
    executive = Executive(ltm, world, task=args.task)
    marks = ContentionMarks()
    while True:
        frame = frame_after(executive.cycle(), executive, marks)
        marks = frame.marks
        finished = executive.outcome is not RunOutcome.RUNNING or not executive.running()
        if frame.cycle == args.at or (args.at is None and finished):
            return frame
        if finished:
            raise InputError(f"the run ended at cycle {frame.cycle}, before cycle {args.at}")
        world.advance(None)

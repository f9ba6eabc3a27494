"""``sas demo [--out DIR] [--fast]``: the whole story on the shipped pizza task, in a few minutes.

1. **Teach** both arms with the shipped synthetic teacher (``sas teach --synthetic --seed``
   ``TEACH_SEED``, see :mod:`sas.teaching`): a demonstration per arm, retargeted,
   segmented, learned and bound to the pizza task.
2. **Execute** the learned task with both arms on the simulated robot (MuJoCo), the scene drawn
   from ``--seed``, while recording a video at 10 frames per simulated second with each arm's
   current subtask written on the frames.
3. **Compare** (unless ``--fast``): the same scene with both arms in the other executive mode
   (``--look-ahead`` films the run with sas's look-ahead and compares contention alone, the
   paper's mechanism; ``--no-look-ahead`` the other way round), and with one arm, for the
   Table I rows of both modes side by side and their dual-arm gains.

It prints each arm's timeline and the Table I rows, and writes into the output folder (named
at the end): the learned LTM, ``demo.mp4``, a picture of the working memory while the arms
contend for the pizza (``wm.png``), the Gantt chart of the dual-arm run (``gantt.png``) and
the table (``table1.png``).
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path
from typing import Any

from sas.cli.numbers import SEED
from sas.cli.options import add_look_ahead_option
from sas.errors import InputError
from sas.teaching import TEACH_SEED


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "demo",
        help="teach the pizza task and run it with both arms in MuJoCo (video, pictures)",
        description="Teach both arms with the synthetic teacher, execute the learned pizza "
        "task with both arms in MuJoCo, and write a video, a WM picture and a Gantt chart.",
    )
    parser.add_argument("--out", default="sas-demo", help="output folder (default: sas-demo)")
    parser.add_argument("--seed", type=SEED, default=0, help="seed of the scene (0)")
    parser.add_argument(
        "--teach-seed", type=int, default=TEACH_SEED, help=f"seed of the teacher ({TEACH_SEED})"
    )
    parser.add_argument(
        "--fast", action="store_true", help="skip the other mode's and the single-arm runs"
    )
    add_look_ahead_option(parser)
    parser.set_defaults(handler=run)


class _WMSnapshot:
    """Keeps the WM at the first contention for an object (else at the first cycle where both
    arms run), for the WM picture."""

    def __init__(self) -> None:
        self.snapshot: tuple[Any, ...] = ()
        self.time_s = 0.0
        self.marks: Any = None
        self._contended = False

    def __call__(self, report: Any, executive: Any) -> None:
        from sas.contention.resources import ResourceKind
        from sas.viz.contention_marks import ContentionMarks

        if self._contended:
            return
        contended = any(
            not d.won and d.resource is not None and d.resource.kind is ResourceKind.OBJECT
            for d in report.decisions
        )
        both = len(executive.running()) > 1
        if contended or (both and not self.snapshot):
            self.snapshot = executive.wm.snapshot()
            self.time_s = report.time_s
            self.marks = ContentionMarks.from_decisions(report.cycle, report.decisions)
            self._contended = contended


def run(args: argparse.Namespace) -> int:
    from rich.console import Console

    from sas.experiment.figure import write_bar_chart, write_gantt
    from sas.experiment.table import render_lines, render_modes, table_one
    from sas.experiment.trial import Condition, TrialConfig, run_trial
    from sas.scene import scene_path_for
    from sas.teaching.teach import teach_pizza

    if args.seed < 0 or args.teach_seed < 0:
        raise InputError("--seed and --teach-seed must not be negative")
    console = Console(highlight=False)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    console.rule("[bold]1. teaching both arms (synthetic teacher)")
    schema = teach_pizza(out, args.teach_seed)
    config = TrialConfig(str(schema), str(scene_path_for(schema)), look_ahead=args.look_ahead)
    mode = _mode_name(config.look_ahead)
    console.rule(f"[bold]2. executing with both arms in MuJoCo ({mode})")
    snapshot = _WMSnapshot()
    dual = run_trial(config, Condition.DUAL, args.seed, video=out / "demo.mp4", on_report=snapshot)
    results = [dual]
    _print_timeline(dual, console)
    if not args.fast:
        other = dataclasses.replace(config, look_ahead=not config.look_ahead)
        console.rule(f"[bold]3. the same scene with both arms ({_mode_name(other.look_ahead)})")
        second = run_trial(other, Condition.DUAL, args.seed)
        console.print(
            f"both arms, {_mode_name(other.look_ahead)}: {second.status} in "
            f"{second.time_s:.1f} s (lower bound {second.bound.bound_s:.1f} s)",
            markup=False,
        )
        console.rule("[bold]   and with one arm")
        single = run_trial(config, Condition.SINGLE, args.seed)
        console.print(
            f"{single.arms[0]} arm alone: {single.status} in {single.time_s:.1f} s",
            markup=False,
        )
        results.append(single)
    table = table_one(results)
    console.rule("[bold]Table I")
    if args.fast:
        lines = render_lines(table)
    else:
        tables = [(mode, table), (_mode_name(other.look_ahead), table_one([second, single]))]
        lines = render_modes(sorted(tables, key=lambda t: t[0] != _mode_name(True)))
    for line in lines:
        console.print(line, markup=False, soft_wrap=True)
    written = [schema.name, "demo.mp4"]
    if snapshot.snapshot:
        _write_wm(snapshot, out / "wm.png")
        written.append("wm.png")
    write_gantt(dual, out / "gantt.png")
    write_bar_chart(table, out / "table1.png", f"seed {args.seed}")
    written += ["gantt.png", "table1.png"]
    console.print(f"wrote {', '.join(written)} in {out.resolve()}/", markup=False)
    runs = results if args.fast else [*results, second]
    return 0 if all(r.success for r in runs) else 1


def _mode_name(look_ahead: bool) -> str:
    return "look-ahead" if look_ahead else "contention only"


def _print_timeline(result: Any, console: Any) -> None:
    """Each arm's subtasks with their start and end (learned segments merged): ``failure`` if
    a segment failed (e.g. refused: the object is in the other arm's area), else ``done``."""
    from rich.table import Table

    for arm in result.arms:
        table = Table(title=f"{arm} arm", show_edge=False)
        for column in ("start s", "end s", "subtask", "outcome"):
            table.add_column(column)
        merged: list[list[Any]] = []
        for interval in (i for i in result.intervals if i.arm == arm):
            failed = interval.status == "failure"
            if merged and merged[-1][2] == interval.subtask:
                merged[-1][1] = interval.end_s
                merged[-1][3] = "failure" if failed else merged[-1][3]
            else:
                outcome = "failure" if failed else "done"
                merged.append([interval.start_s, interval.end_s, interval.subtask, outcome])
        for start, end, subtask, status in merged:
            table.add_row(f"{start:.2f}", f"{end:.2f}", subtask, status)
        console.print(table)
    console.print(
        f"dual-arm: {result.status} in {result.time_s:.2f} s of simulated time, "
        f"{result.contact_episodes} arm-arm contacts"
        + (f" ({result.reason})" if result.reason else ""),
        markup=False,
    )


def _write_wm(snapshot: _WMSnapshot, path: Path) -> None:
    from sas.viz.figure_io import save_figure
    from sas.viz.wm_picture import draw_wm

    title = f"working memory at t = {snapshot.time_s:.2f} s"
    save_figure(draw_wm(snapshot.snapshot, snapshot.marks, title), path)

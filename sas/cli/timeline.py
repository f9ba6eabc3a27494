"""``sas timeline TRACE --out gantt.png``: draw both arms' behaviours over time from a trace.

Bars are coloured by the task they belong to, and waits for an object held by the other arm are
marked under the waiting arm's row (:mod:`sas.viz.gantt`). Reads the trace lines only: no
replay, no world, so a MuJoCo trace draws without MuJoCo.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from sas.cli.numbers import DPI, number_in


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "timeline",
        help="draw a Gantt chart of a run from its trace",
        description="Draw both arms' behaviours over time from a trace written by "
        "sas run --trace, coloured by task, with waits for contended objects marked.",
    )
    parser.add_argument("trace", metavar="TRACE", help="trace file (.jsonl)")
    parser.add_argument(
        "--out", required=True, metavar="FILE", help="picture to write: .png, .svg or .pdf"
    )
    parser.add_argument(
        "--width", type=number_in(2.0, 100.0), default=12.0, help="width in inches, 2-100 (12)"
    )
    parser.add_argument("--dpi", type=DPI, default=100.0, help="pixels per inch, 10-600 (100)")
    parser.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from sas.io.atomic import check_writable
    from sas.viz.figure_io import PICTURE_FORMATS, picture_format, save_figure
    from sas.viz.gantt import draw_gantt
    from sas.viz.run_timeline import read_timeline

    picture_format(args.out, PICTURE_FORMATS)
    check_writable(args.out)
    timeline = read_timeline(args.trace)
    figure = draw_gantt(timeline, Path(args.trace).name, args.width, args.dpi)
    save_figure(figure, args.out)
    print(
        f"wrote {args.out}: {len(timeline.bars)} behaviours on {len(timeline.arms)} arms, "
        f"{len(timeline.waits)} waits, {timeline.status} at {timeline.end_s:.2f} s"
    )
    return 0

"""Plot a run: its Gantt timeline, the WM at the first contention, the WM animated.

Runs the shipped pizza in the symbolic world with a trace (any trace works, a MuJoCo one too:
pass ``--trace``), then draws with :mod:`sas.viz`, as ``sas timeline`` and ``sas wm`` do:

- ``gantt.png``: both arms' behaviours over time, coloured by topping, waits for the pizza
  marked;
- ``wm.png``: the working memory at the first cycle where one arm waited for the other, with
  every node's state, releaser/postcondition truth, μ, λ, e and the contention's winner and
  loser;
- ``wm.html``: the WM across the run, one frame per eventful cycle, in one self-contained page.

``python examples/plot_timeline.py --out DIR [--trace FILE.jsonl]``; ``--fast`` skips the page.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

from sas.cli.main import main as sas
from sas.contention.resources import ResourceKind
from sas.resources import shipped_ltm
from sas.trace import load_trace
from sas.viz.animation import animate_wm
from sas.viz.figure_io import save_figure
from sas.viz.gantt import draw_gantt
from sas.viz.run_timeline import read_timeline
from sas.viz.trace_frames import TraceFrame, trace_frames
from sas.viz.wm_picture import draw_wm


def waits_for_an_object(frame: TraceFrame) -> bool:
    """Whether a behaviour waited for an object held by the other arm in this cycle."""
    return any(
        not d.won and d.resource is not None and d.resource.kind is ResourceKind.OBJECT
        for d in frame.decisions
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", help="folder for the pictures (default: temporary)")
    parser.add_argument("--trace", help="a trace to plot (default: a fresh symbolic pizza run)")
    parser.add_argument("--fast", action="store_true", help="no animated page")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(args.out or scratch)
        folder.mkdir(parents=True, exist_ok=True)
        trace_path = Path(args.trace) if args.trace else folder / "pizza.jsonl"
        if not args.trace:
            pizza = str(shipped_ltm("pizza.schema"))
            sas(["run", pizza, "--seed", "2", "--trace", str(trace_path), "--quiet"])

        timeline = read_timeline(trace_path)
        save_figure(draw_gantt(timeline, trace_path.name), folder / "gantt.png")
        print(f"gantt.png: {len(timeline.bars)} behaviours, {len(timeline.waits)} waits")

        trace = load_trace(trace_path)
        frame = next((f for f in trace_frames(trace) if waits_for_an_object(f)), None)
        if frame is not None:
            title = f"{trace_path.name}  cycle {frame.cycle}  t={frame.time_s:.2f} s"
            save_figure(draw_wm(frame.snapshot, frame.marks, title), folder / "wm.png")
            print(f"wm.png: cycle {frame.cycle}, {len(frame.snapshot)} nodes")
        if not args.fast:
            count = animate_wm(trace, folder / "wm.html")
            print(f"wm.html: {count} frames")
    return 0


if __name__ == "__main__":
    sys.exit(main())

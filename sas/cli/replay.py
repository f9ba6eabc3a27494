"""``sas replay FILE.jsonl --cycle K``: rebuild and print the working memory of cycle K.

Without ``--cycle``, step through the trace interactively (next, back, jump, a node's history;
commands read from stdin, see :mod:`sas.viz.replay_shell`).

The WM is rebuilt by replaying the trace's recorded inputs into a fresh executive (no world is
needed; a MuJoCo trace replays without MuJoCo), and each replayed cycle is checked against the
recorded one.
"""

from __future__ import annotations

import argparse
from typing import Any

from sas.errors import InputError


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "replay",
        help="rebuild the working memory of a cycle from a trace",
        description="Replay a JSON Lines trace written by sas run --trace and print the "
        "working memory right after cycle K; without --cycle, step through it interactively "
        "(commands from stdin: next, back, jump K, history NODE, quit; ? lists them).",
    )
    parser.add_argument("file", metavar="FILE.jsonl", help="trace file")
    parser.add_argument("--cycle", type=int, help="cycle to show, 0-based (default: interactive)")
    parser.set_defaults(handler=run)


def node_label(info: Any) -> str:
    """One line for a WM node: id, task, state, truth values and attention."""
    from sas.wm.node import NodeKind

    parts = [f"#{info.id} {info.task}", f"[{info.state.value}]"]
    if info.kind is NodeKind.GROUP:
        parts.append("alternatives")
    if info.kind is not NodeKind.ROOT:
        parts.append(f"rel={'T' if info.releaser_holds else 'F'}")
        parts.append(f"post={'T' if info.postcondition_holds else 'F'}")
        parts.append(f"μ={info.magnitude:.3g}")
    if info.emphasis is not None:
        parts.append(f"σ={info.stimulus:.3f} λ={info.period_s:.3f}s e={info.emphasis:.3f}")
    if info.held:
        parts.append("holds " + ", ".join(info.held))
    if info.failure:
        parts.append(f"failed: {info.failure}")
    return "  ".join(parts)


def run(args: argparse.Namespace) -> int:
    from rich.console import Console
    from rich.markup import escape
    from rich.tree import Tree

    from sas.trace import load_trace

    trace = load_trace(args.file)
    if args.cycle is None:
        return _interactive(trace)
    if args.cycle is not None and args.cycle < 0:
        raise InputError(f"--cycle must not be negative, not {args.cycle}")
    shown = None
    for report, executive in trace.replay():
        if args.cycle is None or report.cycle == args.cycle:
            shown = (report, executive.wm.snapshot())
            if args.cycle is not None:
                break
    if shown is None:
        what = "no cycles" if args.cycle is None else f"no cycle {args.cycle}"
        raise InputError(f"{args.file}: the trace has {what}")
    report, snapshot = shown
    console = Console(highlight=False)
    console.print(f"[bold]{args.file}[/bold] cycle {report.cycle}  t={report.time_s:.3f} s")
    branches: dict[int, Tree] = {}
    root = None
    for info in snapshot:
        label = escape(node_label(info))
        if info.parent is None:
            root = branches[info.id] = Tree(label)
        else:
            branches[info.id] = branches[info.parent].add(label)
    if root is not None:
        console.print(root)
    for decision in report.decisions:
        console.print(f"  {escape(decision.reason)}", soft_wrap=True)
    return 0


def _interactive(trace: Any) -> int:
    import sys

    from rich.console import Console

    from sas.viz.replay_cursor import TraceCursor
    from sas.viz.replay_shell import ReplayShell

    console = Console(highlight=False)
    prompt = (lambda: console.print("replay> ", end="")) if sys.stdin.isatty() else None
    ReplayShell(TraceCursor(trace), console).run(sys.stdin, prompt)
    return 0

"""Teach the pizza from the synthetic teacher: demonstrations in, a learned LTM out.

The synthetic teacher (:mod:`sas.teaching.synthetic`) plays a human in an Xsens suit: it writes
an MVNX recording and the teacher's commands (cues, open/close the hand) for one arm doing the
whole pizza. Each demonstration is streamed through retargeting (paper Eq. 1), the arm manager's
online segmentation (proximity spheres of r = 0.1 m and hand commands), the learning of each
segment (FOA: linear DS, NOA: DMP) and the attentional binding of segments to the task's
subtasks (winner-takes-all on emphasis). Two one-arm sessions merge into one learned LTM
(``learned.schema`` + its versioned ``learned.primitives.npz``), which ``sas run`` executes.

``python examples/teach_synthetic.py --out DIR`` teaches both arms; ``--fast`` only the left.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

from sas.language.ast import PrimitiveKind
from sas.language.parser import parse_task
from sas.ltm import LTM, load_ltm
from sas.ltm.learned import load_learned_ltm
from sas.resources import shipped_ltm
from sas.teaching.arm_manager import Segment
from sas.teaching.events import read_events
from sas.teaching.learned_ltm import write_learned_ltm
from sas.teaching.mvnx import read_mvnx
from sas.teaching.pipeline import SessionOutcome, teach_arm
from sas.teaching.synthetic import teach_synthetic


def teach(arm: str, base: LTM, folder: Path, seed: int) -> SessionOutcome:
    """One synthetic demonstration with ``arm``, taught to the pizza task."""
    demo = teach_synthetic(arm, folder, seed=seed)
    capture = read_mvnx(demo.mvnx_path)
    commands = read_events(demo.events_path, base.arms)
    return teach_arm(base, parse_task("pizza"), arm, capture, commands, demo.scene)


def report(outcome: SessionOutcome) -> None:
    """Per task (``add(left,tomato)``): its segments, NOAs and grasping actions."""
    per_task: dict[str, list[object]] = {}
    for subtask in outcome.teaching.subtasks:
        per_task.setdefault(subtask.parent or "-", []).extend(subtask.items)
    print(
        f"{outcome.teaching.arm} arm: {outcome.result.duration_s:.1f} s demonstrated, "
        f"{len(outcome.teaching.subtasks)} subtasks learned, {len(outcome.unbound)} items unbound"
    )
    for task, items in per_task.items():
        segments = [i for i in items if isinstance(i, Segment)]
        noa = sum(1 for s in segments if s.kind is PrimitiveKind.NOA)
        print(
            f"  {task}: {len(segments)} segments ({noa} NOA), "
            f"{len(items) - len(segments)} grasping actions"
        )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").split("\n")[0])
    parser.add_argument("--out", help="folder for learned.schema (default: temporary)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the synthetic teacher")
    parser.add_argument("--fast", action="store_true", help="teach the left arm only")
    args = parser.parse_args(argv)
    base = load_ltm(shipped_ltm("pizza.schema"))
    arms = ("left",) if args.fast else base.arms
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(args.out or scratch)
        folder.mkdir(parents=True, exist_ok=True)
        outcomes = [teach(arm, base, folder, args.seed + k) for k, arm in enumerate(arms)]
        for outcome in outcomes:
            report(outcome)
        learned = folder / "learned.schema"
        write_learned_ltm(learned, base, [o.teaching for o in outcomes])
        ltm, parameters = load_learned_ltm(learned)
        print(f"{learned}: {len(ltm.primitives)} primitives, {len(parameters)} parameter sets")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Teach the pizza task to both arms with the shipped synthetic teacher, from Python.

    python examples/teach_synthetic.py OUT_FOLDER [SEED]

Two one-arm sessions (left, then right) as in the paper's Sec. IV: each demonstration is written
as MVNX + events by the synthetic teacher, read back, retargeted, segmented online, learned and
bound to the pizza task's subtasks; both are merged into OUT_FOLDER/learned.schema (+ its
``.primitives.npz``). Prints, per ``add`` task, its segments, NOAs and grasping actions.
"""

from __future__ import annotations

import sys
from pathlib import Path

from sas.language.ast import PrimitiveKind
from sas.language.parser import parse_task
from sas.ltm import LTM
from sas.resources import shipped_ltm
from sas.teaching.arm_manager import Segment
from sas.teaching.events import read_events
from sas.teaching.learned_ltm import write_learned_ltm
from sas.teaching.mvnx import read_mvnx
from sas.teaching.pipeline import teach_arm
from sas.teaching.synthetic import teach_synthetic


def main(out_folder: str, seed: int = 0) -> Path:
    folder = Path(out_folder)
    base = LTM.load(shipped_ltm("pizza.schema"))
    teachings = []
    for k, arm in enumerate(("left", "right")):
        demo = teach_synthetic(arm, folder, seed=seed + k)
        outcome = teach_arm(
            base,
            parse_task("pizza"),
            arm,
            read_mvnx(demo.mvnx_path),
            read_events(demo.events_path),
            demo.scene,
        )
        teachings.append(outcome.teaching)
        print(
            f"{arm}: {outcome.result.duration_s:.1f} s demonstrated by a "
            f"{demo.body.stature_m:.2f} m teacher"
        )
        per_task: dict[str, list[object]] = {}
        for subtask in outcome.teaching.subtasks:
            per_task.setdefault(subtask.parent or "-", []).extend(subtask.items)
        for task, items in per_task.items():
            segments = [i for i in items if isinstance(i, Segment)]
            noa = sum(1 for s in segments if s.kind is PrimitiveKind.NOA)
            print(
                f"  {task}: {len(segments)} segments ({noa} NOA), "
                f"{len(items) - len(segments)} grasping actions"
            )
    learned = folder / "learned.schema"
    write_learned_ltm(learned, base, teachings)
    print(f"wrote {learned}")
    return learned


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) == 3 else 0)

"""A learned LTM in one call: the synthetic teacher demonstrates a task with each arm in turn.

Each demonstration goes the real way (MVNX + events files, retargeting, online segmentation,
learning, binding), so scripts, examples and tests that need a learned task get exactly what
``sas teach --synthetic`` would give them, without repeating its steps.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from sas.language.ast import Term
from sas.ltm import LTM
from sas.teaching.events import read_events
from sas.teaching.learned_ltm import write_learned_ltm
from sas.teaching.mvnx import read_mvnx
from sas.teaching.pipeline import teach_arm
from sas.teaching.synthetic import teach_synthetic


def teach_synthetic_ltm(
    base: LTM,
    task: Term,
    arms: Sequence[str],
    folder: str | Path,
    *,
    seed: int = 0,
    script: str | None = None,
) -> Path:
    """Teach ``task`` of ``base`` to ``arms`` (teacher seeds ``seed``, ``seed + 1``, ...) from
    ``script`` (default: the whole pizza); write ``folder/learned.schema`` and return its path."""
    folder = Path(folder)
    teachings = []
    for k, arm in enumerate(arms):
        demo = teach_synthetic(arm, folder, seed=seed + k, script=script)
        outcome = teach_arm(
            base,
            task,
            arm,
            read_mvnx(demo.mvnx_path),
            read_events(demo.events_path, base.arms),
            demo.scene,
        )
        teachings.append(outcome.teaching)
    schema = folder / "learned.schema"
    write_learned_ltm(schema, base, teachings)
    return schema

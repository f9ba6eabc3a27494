"""The paper's Table I in miniature: single- versus dual-arm pizzas on the same scenes.

Each trial is a pure function of (configuration, condition, seed)
(:func:`sas.experiment.trial.run_trial`): the seed places the bottles, the condition gives one
arm (alternating left and right by seed) or both. The table (:mod:`sas.experiment.table`)
reports the execution time (mean ± std) and the success rate of each condition, as the paper
does. By default this runs the shipped pizza in the symbolic world (milliseconds a trial);
``--world mujoco --ltm learned.schema`` runs a learned pizza on the robot, which is what
``sas experiment pizza`` does at scale (workers, Ray, resumable results).

``python examples/table_one.py [--trials N]``; ``--fast`` runs 4 scenes.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import argparse
import sys

from sas.experiment.table import render_lines, table_one
from sas.experiment.trial import Condition, TrialConfig, run_trial
from sas.resources import shipped_ltm


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--trials", type=int, default=10, help="scenes (seeds) to run (10)")
    parser.add_argument("--world", default="symbolic", help="symbolic or mujoco")
    parser.add_argument("--ltm", default=str(shipped_ltm("pizza.schema")), help="task file")
    parser.add_argument("--fast", action="store_true", help="4 scenes")
    args = parser.parse_args(argv)
    config = TrialConfig(
        ltm_path=args.ltm, scene_path=str(shipped_ltm("pizza.scene.toml")), world=args.world
    )
    seeds = range(4 if args.fast else args.trials)
    results = [run_trial(config, c, s) for c in (Condition.SINGLE, Condition.DUAL) for s in seeds]
    for line in render_lines(table_one(results)):
        print(line)
    failed = [r for r in results if not r.success]
    for result in failed:
        print(f"{result.condition.value} seed {result.seed}: {result.status} ({result.reason})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

"""Simulation speed: simulated seconds per wall second of a dual-arm pizza run, no rendering.

The learned pizza LTM (``--ltm``, else taught here by the shipped synthetic teacher) runs with
both arms in the MuJoCo world for a few scenes: the executive at 100 Hz, the learned primitives,
the whole-body IK and the physics at 2 ms. For each run the script prints the simulated time,
the wall and CPU time of the run (the world built beforehand) and their ratios; the target is at
least 10x real time. As a reference measured in the same run it prints the rate of the physics
alone (the same number of 2 ms MuJoCo steps of the same kitchen, nothing else), which bounds
what any controller on top could reach.

    python benchmarks/bench_sim.py [--ltm learned.schema] [--seeds 3]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")


def _teach(folder: Path) -> Path:
    from sas.cli.main import main as sas_main

    schema = folder / "learned.schema"
    with contextlib.redirect_stdout(io.StringIO()):
        status = sas_main(["teach", "--synthetic", "--out", str(schema)])
    if status != 0:
        raise SystemExit(f"teaching failed (status {status})")
    return schema


def _run(schema: Path, seed: int) -> tuple[float, float, float, int]:
    """Simulated s, wall s, CPU s and physics steps of one dual-arm run."""
    from sas.executive import Executive, ExecutiveConfig, run_until_done
    from sas.ltm import load_ltm
    from sas.world.factory import WorldRequest, make_world
    from sas.world.scene import load_scene, scene_path_for

    ltm = load_ltm(schema)
    world = make_world("mujoco", WorldRequest(ltm, load_scene(scene_path_for(schema)), seed, None))
    executive = Executive(ltm, world, ExecutiveConfig())
    wall, cpu = time.perf_counter(), time.process_time()
    result = run_until_done(executive, executive.config.period_s, 40_000)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    if result.status.value != "done":
        print(f"  seed {seed}: {result.status.value} ({result.reason})", file=sys.stderr)
    steps = round(result.time_s / world.kitchen.dt_s)  # type: ignore[attr-defined]
    return result.time_s, wall, cpu, steps


def _physics_alone(steps: int) -> tuple[float, float]:
    """Wall and CPU seconds of ``steps`` MuJoCo steps of the kitchen, nothing else."""
    from sas.sim.kitchen import KitchenSim

    kitchen = KitchenSim.build(seed=0)
    wall, cpu = time.perf_counter(), time.process_time()
    kitchen.step(steps)
    return time.perf_counter() - wall, time.process_time() - cpu


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--ltm", help="learned LTM (default: teach one synthetically)")
    parser.add_argument("--seeds", type=int, default=3, help="scenes to run (3)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        schema = Path(args.ltm) if args.ltm else _teach(Path(scratch))
        print(f"dual-arm pizza runs of {schema.name}, no rendering")
        print(f"{'seed':>4} {'sim s':>8} {'wall s':>8} {'cpu s':>8} {'x wall':>8} {'x cpu':>8}")
        totals = [0.0, 0.0, 0.0]
        steps = 0
        for seed in range(args.seeds):
            sim, wall, cpu, n = _run(schema, seed)
            totals = [totals[0] + sim, totals[1] + wall, totals[2] + cpu]
            steps += n
            print(f"{seed:>4} {sim:8.2f} {wall:8.2f} {cpu:8.2f} {sim / wall:8.1f} {sim / cpu:8.1f}")
        sim, wall, cpu = totals
        print(f"{'all':>4} {sim:8.2f} {wall:8.2f} {cpu:8.2f} {sim / wall:8.1f} {sim / cpu:8.1f}")
        physics_wall, physics_cpu = _physics_alone(steps)
        print(
            f"physics alone ({steps} steps of 2 ms): {sim / physics_wall:.1f}x wall, "
            f"{sim / physics_cpu:.1f}x cpu; the run spends {100 * physics_cpu / cpu:.0f} % of "
            f"its CPU time in the physics"
        )
        print(f"target >= 10x real time: {'met' if sim / wall >= 10.0 else 'NOT met'} (wall)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

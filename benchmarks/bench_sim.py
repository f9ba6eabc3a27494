"""Simulation speed: simulated seconds per wall second of a dual-arm run, no rendering.

A learned LTM (``--ltm``, any task, in the scene beside it; else the pizza taught here by the
shipped synthetic teacher) runs with
both arms in the MuJoCo world for a few scenes: the executive at 100 Hz, the learned primitives,
the whole-body IK and the physics at 2 ms. For each run the script prints the simulated time,
the wall and CPU time of the run (the world built beforehand) and their ratios; the target
(issue 18) is at least 20x real time at a load of about 1, so the load average is printed
before and after. As a reference measured in the same run it prints the rate of the physics
alone (the same number of 2 ms MuJoCo steps of the same scene, nothing else), which bounds
what any controller on top could reach.

``--baseline DIR`` compares with another source tree (e.g. ``git worktree add /tmp/base
<commit>``): every seed runs in both trees, one after the other, each in a fresh process, and
the script prints both trees' factors and their ratio, which a noisy machine disturbs less than
the factors themselves. The runs' simulated times must agree (the same behaviour); a seed
whose time differs is flagged.

    python benchmarks/bench_sim.py [--ltm learned.schema] [--seeds 3] [--baseline DIR]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from sas.executive import Executive

os.environ.setdefault("MUJOCO_GL", "egl")


def _teach(folder: Path) -> Path:
    from sas.cli.main import main as sas_main

    schema = folder / "learned.schema"
    with contextlib.redirect_stdout(io.StringIO()):
        status = sas_main(["teach", "--synthetic", "--out", str(schema)])
    if status != 0:
        raise SystemExit(f"teaching failed (status {status})")
    return schema


def dual_arm_run(schema: Path, seed: int) -> Executive:
    """The executive of a dual-arm MuJoCo run of learned LTM ``schema`` in the scene beside it
    (scene ``seed``), built and not started: what the speed scripts here measure."""
    from sas.executive import Executive, ExecutiveConfig
    from sas.ltm import load_ltm
    from sas.scene import load_scene, scene_path_for
    from sas.world.factory import WorldRequest, make_world

    ltm = load_ltm(schema)
    world = make_world("mujoco", WorldRequest(ltm, load_scene(scene_path_for(schema)), seed, None))
    return Executive(ltm, world, ExecutiveConfig())


def _run(schema: Path, seed: int) -> tuple[float, float, float, int]:
    """Simulated s, wall s, CPU s and physics steps of one dual-arm run."""
    from sas.executive import run_until_done

    executive = dual_arm_run(schema, seed)
    world = executive.world
    wall, cpu = time.perf_counter(), time.process_time()
    result = run_until_done(executive, executive.config.period_s, 40_000)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    if result.status.value != "done":
        print(f"  seed {seed}: {result.status.value} ({result.reason})", file=sys.stderr)
    steps = round(result.time_s / world.kitchen.dt_s)  # type: ignore[attr-defined]
    return result.time_s, wall, cpu, steps


def _physics_alone(schema: Path, steps: int) -> tuple[float, float]:
    """Wall and CPU seconds of ``steps`` MuJoCo steps of the LTM's scene, nothing else."""
    from sas.scene import load_scene, scene_path_for
    from sas.sim.kitchen import KitchenSim

    kitchen = KitchenSim.build(seed=0, scene=load_scene(scene_path_for(schema)))
    wall, cpu = time.perf_counter(), time.process_time()
    kitchen.step(steps)
    return time.perf_counter() - wall, time.process_time() - cpu


def _run_in(tree: str | None, schema: Path, seed: int) -> tuple[float, float, float, int]:
    """:func:`_run` in a fresh process, with ``tree`` first on its path (``None``: this one)."""
    environment = dict(os.environ)
    if tree is not None:
        environment["PYTHONPATH"] = os.pathsep.join(
            [tree, *filter(None, [environment.get("PYTHONPATH")])]
        )
    command = [sys.executable, __file__, "--ltm", str(schema), "--one", str(seed)]
    found = subprocess.run(command, env=environment, capture_output=True, text=True, check=True)
    sim, wall, cpu, steps = json.loads(found.stdout.strip().splitlines()[-1])
    return float(sim), float(wall), float(cpu), int(steps)


def _load() -> str:
    one, five, _ = os.getloadavg()
    return f"load average {one:.2f} (1 min), {five:.2f} (5 min) on {os.cpu_count()} cores"


def _compare(schema: Path, seeds: int, baseline: str) -> None:
    """Each seed in this tree and in ``baseline``, alternately; factors and their ratio."""
    print(f"this tree against {baseline}: x = simulated s per CPU s (per wall s)")
    print(f"{'seed':>4} {'sim s':>8} {'base x cpu':>10} {'this x cpu':>10} {'speed-up':>9}")
    totals = {"base": [0.0, 0.0, 0.0], "this": [0.0, 0.0, 0.0]}
    for seed in range(seeds):
        base = _run_in(baseline, schema, seed)
        this = _run_in(None, schema, seed)
        for name, run in (("base", base), ("this", this)):
            totals[name] = [t + v for t, v in zip(totals[name], run[:3], strict=True)]
        same = "" if base[0] == this[0] else f"  DIFFERENT simulated time (base {base[0]:.2f})"
        print(
            f"{seed:>4} {this[0]:8.2f} {base[0] / base[2]:10.1f} {this[0] / this[2]:10.1f} "
            f"{base[2] / this[2]:8.2f}x{same}"
        )
    (bsim, bwall, bcpu), (sim, wall, cpu) = totals["base"], totals["this"]
    print(
        f"{'all':>4} {sim:8.2f} {bsim / bcpu:10.1f} {sim / cpu:10.1f} {bcpu / cpu:8.2f}x "
        f"(wall: {bsim / bwall:.1f}x -> {sim / wall:.1f}x real time, {bwall / wall:.2f}x)"
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--ltm", help="learned LTM (default: teach one synthetically)")
    parser.add_argument("--seeds", type=int, default=3, help="scenes to run (3)")
    parser.add_argument("--baseline", metavar="DIR", help="source tree to compare with")
    parser.add_argument("--one", type=int, help=argparse.SUPPRESS)  # one run, as JSON
    args = parser.parse_args()
    if args.one is not None:
        print(json.dumps(_run(Path(args.ltm), args.one)))
        return 0
    with tempfile.TemporaryDirectory() as scratch:
        schema = Path(args.ltm) if args.ltm else _teach(Path(scratch))
        print(f"dual-arm runs of {schema}, no rendering; {_load()}")
        if args.baseline:
            _compare(schema.resolve(), args.seeds, args.baseline)
            print(f"after: {_load()}")
            return 0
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
        physics_wall, physics_cpu = _physics_alone(schema, steps)
        print(
            f"physics alone ({steps} steps of 2 ms): {sim / physics_wall:.1f}x wall, "
            f"{sim / physics_cpu:.1f}x cpu; the run spends {100 * physics_cpu / cpu:.0f} % of "
            f"its CPU time in the physics"
        )
        print(f"target >= 20x real time: {'met' if sim / wall >= 20.0 else 'NOT met'} (wall)")
        print(f"after: {_load()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Where a dual-arm MuJoCo run's wall time goes, by a few top-level stages, at low overhead.

cProfile (``profile_sim.py``) times every call, which inflates call-heavy Python several times
over against the physics, so its shares mislead when the question is "what must get faster".
This script instead wraps a handful of stages, each entered a few times per control period, with
a wall clock, and runs one scene (``--seed``) of a learned LTM (``--ltm``, in the scene beside
it) with both arms: the control step and, inside it, the physics (``KitchenSim.step``, MuJoCo
plus the timed facts), the whole-body controller (IK), the behaviours' ticks and the contact
count; the executive cycle and, inside it, the world's changes, contention and attention. The
stages nest, so their shares do not add up to 100 %. MuJoCo's own timers (per 2 ms step) follow.

    python benchmarks/split_sim.py --ltm learned.schema [--seed 3]
"""

from __future__ import annotations

import argparse
import os
import time
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")


def _timed(owner: type, name: str, label: str, totals: Counter[str]) -> None:
    """Replace ``owner.name`` by a wrapper adding its wall time to ``totals[label]``."""
    inner: Callable[..., Any] = getattr(owner, name)
    clock = time.perf_counter

    def wrapper(*args: Any, **kwargs: Any) -> Any:
        start = clock()
        try:
            return inner(*args, **kwargs)
        finally:
            totals[label] += clock() - start

    setattr(owner, name, wrapper)


def _stages(totals: Counter[str]) -> list[str]:
    """Wrap the stages; their labels, outer before inner."""
    from sas.executive.executive import Executive
    from sas.robot.controller import WholeBodyController
    from sas.sim.contacts import ArmContactMonitor
    from sas.sim.kitchen import KitchenSim
    from sas.sim.mujoco_world import MujocoWorld
    from sas.world.behaviour import Behaviour

    stages: list[tuple[type, str, str]] = [
        (MujocoWorld, "_control_step", "control step"),
        (KitchenSim, "step", "  physics (MuJoCo + timed facts)"),
        (WholeBodyController, "step", "  controller (IK)"),
        (Behaviour, "tick", "  behaviour ticks (and starts)"),
        (ArmContactMonitor, "update", "  contact count"),
        (Executive, "cycle", "executive cycle"),
        (MujocoWorld, "changes", "  world changes (facts, moves)"),
        (Executive, "_contend", "  contention"),
    ]
    for owner, name, label in stages:
        _timed(owner, name, label, totals)
    return [label for _, _, label in stages]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--ltm", required=True, help="learned LTM (e.g. from sas teach)")
    parser.add_argument("--seed", type=int, default=3, help="scene seed (3)")
    args = parser.parse_args()

    import mujoco
    from bench_sim import dual_arm_run

    from sas.executive import run_until_done

    totals: Counter[str] = Counter()
    labels = _stages(totals)
    schema = Path(args.ltm)
    executive = dual_arm_run(schema, args.seed)
    world = executive.world
    start = time.perf_counter()
    result = run_until_done(executive, executive.config.period_s, 40_000)
    wall = time.perf_counter() - start
    load = os.getloadavg()[0]
    print(f"{schema.name} seed {args.seed}: {result.status.value} after {result.time_s:.2f} s")
    factor = result.time_s / wall
    print(f"simulated in {wall:.3f} s wall = {factor:.1f}x real time (load {load:.2f})")
    for label in labels:
        print(f"{totals[label]:8.3f} s {100 * totals[label] / wall:5.1f} %  {label}")
    data = world.kitchen.data  # type: ignore[attr-defined]
    steps = data.timer[int(mujoco.mjtTimer.mjTIMER_STEP)].number
    print(f"MuJoCo, per 2 ms step ({steps} steps):")
    for name in ("STEP", "POS_COLLISION", "COL_NARROW", "CONSTRAINT", "VELOCITY", "POS_MAKE"):
        timer = data.timer[int(getattr(mujoco.mjtTimer, f"mjTIMER_{name}"))]
        print(f"{1e6 * timer.duration / max(steps, 1):8.2f} us  {name.lower()}")
    return 0 if result.status.value == "done" else 1


if __name__ == "__main__":
    raise SystemExit(main())

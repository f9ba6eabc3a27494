"""Where a dual-arm MuJoCo run spends its time: cProfile's top functions, by own CPU time.

A learned LTM (``--ltm``, any task, in the scene beside it) runs with both arms in the MuJoCo
world for one scene (``--seed``) under cProfile, whose clock is the process's CPU time so that
other processes on the machine do not move the shares (the profiler's own cost per call does:
call-heavy Python code shows larger than it runs). The script prints the ``--top`` functions
by own time as a Markdown table, each with its share of the profiled total and its calls, and
keeps the whole profile with ``--out`` (``python -m pstats FILE``). Run it in two trees (e.g.
``PYTHONPATH=/tmp/base``) to compare before and after.

    python benchmarks/profile_sim.py --ltm learned.schema [--seed 3] [--top 10] [--out FILE]
"""

from __future__ import annotations

import argparse
import cProfile
import os
import pstats
import sys
import time
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--ltm", required=True, help="learned LTM (e.g. from sas teach)")
    parser.add_argument("--seed", type=int, default=3, help="scene seed (3)")
    parser.add_argument("--top", type=int, default=10, help="functions to list (10)")
    parser.add_argument("--out", help="keep the whole profile in this file")
    args = parser.parse_args()

    from bench_sim import dual_arm_run

    from sas.executive import run_until_done

    schema = Path(args.ltm)
    executive = dual_arm_run(schema, args.seed)
    profile = cProfile.Profile(time.process_time)
    profile.enable()
    result = run_until_done(executive, executive.config.period_s, 40_000)
    profile.disable()
    stats = pstats.Stats(profile)
    if args.out:
        stats.dump_stats(args.out)
    total = stats.total_tt  # type: ignore[attr-defined]
    entries = stats.stats.items()  # type: ignore[attr-defined]
    print(
        f"{schema.name} seed {args.seed}: {result.status.value} after {result.time_s:.2f} s "
        f"simulated; {total:.2f} CPU s profiled"
    )
    print("| own time % | calls | function |\n|---:|---:|---|")
    for (file, line, name), (_, calls, own, _, _) in sorted(entries, key=lambda e: -e[1][2])[
        : args.top
    ]:
        where = f"{Path(file).name}:{line}({name})" if line else name
        print(f"| {100 * own / total:5.1f} | {calls} | {where} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Soak: a million executive cycles under random event streams, with bounded memory.

Back-to-back pizza runs in the symbolic world, each drawn from its own seed: object positions,
how the world advances (event to event, or a fixed step of 10 or 50 ms, which gives long runs of
quiet cycles), and a random stream of events: faults of every kind at random times (objects
moved, dropped and removed, an arm disabled, an object unreachable) and random magnitude cues.
Every run is supervised (:func:`sas.faults.supervise`, ``keep_going``) and its trace streamed to
disk through :class:`~sas.trace.TraceWriter` (one line per cycle, the same file rewritten by
each run), never held in memory.

Memory is measured with :mod:`tracemalloc`: a baseline after a warm-up (5 % of the cycles, at
least 20,000), then the traced size after every run and a full garbage collection; the figure
that matters is the largest growth over the baseline, which must stay below a small constant
(``--limit-kib``, 512 KiB by default) however many cycles run. Also printed: cycles per
second (with tracemalloc on, so slower than in production), runs by verdict (a run that hangs
or crashes fails the soak) and bytes of trace written.

Run: ``python benchmarks/soak_executive.py [--cycles 1000000] [--seed 0] [--progress RUNS]``
(``--progress``: the figures so far every RUNS runs, for a soak cut short). A short version of
the same soak is ``tests/faults/test_soak.py`` (marked slow: ``pytest -m slow``).
"""

from __future__ import annotations

import argparse
import gc
import tempfile
import time
import tracemalloc
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sas.executive import Executive, ExecutiveConfig, RunResult, RunStatus
from sas.executive.report import CycleReport
from sas.faults import (
    Fault,
    FaultInjector,
    Verdict,
    Watchdog,
    arm_disabled,
    object_dropped,
    object_moved,
    object_removed,
    supervise,
    unreachable,
)
from sas.ltm import LTM, load_ltm
from sas.resources import shipped_ltm
from sas.scene import Scene, load_scene
from sas.trace import TraceWriter, trace_header
from sas.world.symbolic import SymbolicWorld

BOTTLES = ("tomato", "oil", "cheese", "basil")
STEPS_S: tuple[float | None, ...] = (None, 0.01, 0.05)


@dataclass
class SoakFigures:
    """What a soak measured."""

    cycles: int = 0
    runs: int = 0
    seconds: float = 0.0
    verdicts: Counter[str] = field(default_factory=Counter)
    trace_bytes: int = 0
    baseline_kib: float = 0.0
    peak_growth_kib: float = 0.0
    final_growth_kib: float = 0.0
    growth_by_run: list[float] = field(default_factory=list)
    bad_runs: list[tuple[int, str]] = field(default_factory=list)

    @property
    def cycles_per_s(self) -> float:
        return self.cycles / self.seconds if self.seconds else 0.0


def random_faults(rng: np.random.Generator, scene: Scene) -> list[Fault]:
    """0 to 3 faults of random kinds, objects and times (s) within a run's first 40 s."""
    faults: list[Fault] = []
    for _ in range(int(rng.integers(0, 4))):
        kind = int(rng.integers(5))
        obj = BOTTLES[int(rng.integers(len(BOTTLES)))]
        at_s = float(rng.uniform(0.0, 40.0))
        if kind == 0:
            area = scene.areas[scene.objects[obj].areas[int(rng.integers(2))]]
            x = float(rng.uniform(area.min_m[0], area.max_m[0]))
            y = float(rng.uniform(area.min_m[1], area.max_m[1]))
            faults.append(object_moved(obj, at_s, (x, y, scene.table_height_m)))
        elif kind == 1:
            faults.append(object_dropped(obj, at_s))
        elif kind == 2:
            faults.append(arm_disabled(("left", "right")[int(rng.integers(2))], at_s))
        elif kind == 3:
            faults.append(unreachable(obj))
        else:
            faults.append(object_removed(obj, at_s))
    return faults


def one_run(
    ltm: LTM, scene: Scene, seed: int, trace_path: Path, cycles_left: int
) -> tuple[Verdict, int, int, str]:
    """One supervised pizza run of ``seed`` streamed to ``trace_path``: (verdict, cycles, trace
    bytes, reasons)."""
    rng = np.random.default_rng(seed)
    world = FaultInjector(SymbolicWorld(scene, seed), random_faults(rng, scene))
    executive = Executive(ltm, world, ExecutiveConfig(keep_going=True))
    step_s = STEPS_S[int(rng.integers(len(STEPS_S)))]
    cue_every = int(rng.integers(50, 500))
    header = trace_header(executive, "symbolic", seed, scene)
    with TraceWriter(trace_path, header) as writer:

        def record(report: CycleReport) -> None:
            writer.write(report)
            if report.cycle % cue_every == cue_every - 1:
                executive.raise_magnitude("add(A,tomato)", float(rng.uniform(1.01, 1.5)))

        watchdog = Watchdog(max_cycles=max(1, cycles_left), max_world_time_s=600.0)
        run = supervise(executive, step_s, watchdog, record)
        status = {
            Verdict.DONE: RunStatus.DONE,
            Verdict.FAILED: RunStatus.FAILED,
            Verdict.HUNG: RunStatus.CYCLE_LIMIT,
        }[run.verdict]
        writer.close(RunResult(status, run.cycles, run.time_s, "; ".join(run.reasons)))
    return run.verdict, run.cycles, trace_path.stat().st_size, "; ".join(run.reasons)


def soak(
    cycles: int,
    seed: int = 0,
    warm_up: int | None = None,
    on_run: Callable[[SoakFigures], None] | None = None,
) -> SoakFigures:
    """Run pizza runs until ``cycles`` executive cycles are done (see the module docstring);
    ``on_run`` sees the figures so far after every run."""
    ltm = load_ltm(shipped_ltm("pizza.schema"))
    scene = load_scene(shipped_ltm("pizza.scene.toml"))
    figures = SoakFigures()
    warm = warm_up if warm_up is not None else max(20_000, cycles // 20)
    baseline: int | None = None
    tracemalloc.start()
    started = time.perf_counter()
    with tempfile.TemporaryDirectory() as folder:
        trace_path = Path(folder) / "soak.jsonl"
        while figures.cycles < cycles:
            run_seed = seed * 1_000_003 + figures.runs
            verdict, run_cycles, size, reasons = one_run(
                ltm, scene, run_seed, trace_path, cycles - figures.cycles
            )
            figures.runs += 1
            figures.cycles += run_cycles
            figures.trace_bytes += size
            cut = verdict is Verdict.HUNG and figures.cycles >= cycles  # the last run is cut
            hung = verdict is Verdict.HUNG and not cut
            figures.verdicts["cut at the end" if cut else verdict.value] += 1
            if hung:
                figures.bad_runs.append((run_seed, reasons))
            gc.collect()  # garbage with cycles waits for a full collection: not a leak
            current, _ = tracemalloc.get_traced_memory()
            if baseline is None and figures.cycles >= warm:
                baseline = current
                figures.baseline_kib = current / 1024
            elif baseline is not None:
                growth = (current - baseline) / 1024
                figures.growth_by_run.append(growth)
                figures.peak_growth_kib = max(figures.peak_growth_kib, growth)
                figures.final_growth_kib = growth
            if on_run is not None:
                figures.seconds = time.perf_counter() - started
                on_run(figures)
    figures.seconds = time.perf_counter() - started
    tracemalloc.stop()
    return figures


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cycles", type=int, default=1_000_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--limit-kib", type=float, default=512.0, help="allowed memory growth")
    parser.add_argument(
        "--progress", type=int, default=0, metavar="RUNS", help="print the figures every RUNS runs"
    )
    args = parser.parse_args()

    def progress(figures: SoakFigures) -> None:
        if args.progress and figures.runs % args.progress == 0:
            print(
                f"{figures.cycles:>9,} cycles {figures.runs:>5,} runs {figures.seconds:8.0f} s  "
                f"growth after warm-up {figures.final_growth_kib:+.1f} KiB "
                f"(peak {figures.peak_growth_kib:+.1f})",
                flush=True,
            )

    figures = soak(args.cycles, args.seed, on_run=progress)
    print(f"cycles            {figures.cycles:,} in {figures.runs:,} runs")
    print(
        f"time              {figures.seconds:.1f} s ({figures.cycles_per_s:,.0f} cycles/s "
        "with tracemalloc on)"
    )
    print("runs by verdict   " + ", ".join(f"{k} {v}" for k, v in sorted(figures.verdicts.items())))
    print(f"trace streamed    {figures.trace_bytes / 2**20:,.1f} MiB to disk")
    print(f"traced memory     {figures.baseline_kib:,.0f} KiB after warm-up")
    print(
        f"growth after it   peak {figures.peak_growth_kib:+.1f} KiB, "
        f"final {figures.final_growth_kib:+.1f} KiB (limit {args.limit_kib:g} KiB)"
    )
    quarter = max(1, len(figures.growth_by_run) // 4)
    means = [
        np.mean(figures.growth_by_run[i : i + quarter])
        for i in range(0, len(figures.growth_by_run), quarter)
    ]
    print("growth by quarter " + ", ".join(f"{m:+.1f}" for m in means[:4]) + " KiB")
    for run_seed, reasons in figures.bad_runs:
        print(f"hung: run seed {run_seed}: {reasons}")
    bad = figures.verdicts["hung"] + figures.verdicts["crashed"]
    ok = bad == 0 and figures.peak_growth_kib <= args.limit_kib
    print("soak: " + ("ok" if ok else "FAILED"))
    raise SystemExit(0 if ok else 1)


if __name__ == "__main__":
    main()

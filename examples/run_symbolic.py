"""Run the pizza in the symbolic world, trace it, and assert on the WM at a chosen cycle.

The symbolic world jumps from event to event (no physics), so a run takes milliseconds: use it
to try a task's structure, and in your tests. The script runs the shipped pizza with both arms
and with one arm (the paper's dual- versus single-arm comparison, Table I, in symbolic time),
writes a JSON Lines trace, and replays it to the first cycle in which the two arms contended
for the pizza, to check what the executive decided there, as a pytest would.

``python examples/run_symbolic.py [--seeds N] [--out DIR]``; ``--fast`` runs 3 seeds.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
from pathlib import Path

from sas.contention.resources import Resource, ResourceKind
from sas.executive import Executive, ExecutiveConfig, RunStatus, run_until_done
from sas.ltm import load_ltm
from sas.resources import shipped_ltm
from sas.scene import load_scene
from sas.trace import TraceWriter, load_trace, trace_header
from sas.wm.node import NodeState
from sas.world.symbolic import SymbolicWorld

PIZZA = load_ltm(shipped_ltm("pizza.schema"))
SCENE = load_scene(shipped_ltm("pizza.scene.toml"))


def run_time_s(seed: int, arms: tuple[str, ...] | None) -> float:
    """World time of one pizza (seconds), asserting it finished."""
    world = SymbolicWorld(SCENE, seed, arms)
    result = run_until_done(Executive(PIZZA, world, ExecutiveConfig(arms=arms)))
    assert result.status is RunStatus.DONE, result
    return result.time_s


def traced_run(path: Path, seed: int) -> None:
    """Run with both arms, streaming every cycle into a trace at ``path``."""
    executive = Executive(PIZZA, SymbolicWorld(SCENE, seed))
    with TraceWriter(path, trace_header(executive, "symbolic", seed, SCENE)) as writer:
        result = run_until_done(executive, on_report=writer.write)
        writer.close(result)


def check_first_contention(path: Path) -> None:
    """Find the first cycle where a behaviour waited for the pizza, rebuild the WM of that
    cycle from the trace, and check that the rival holds the object while the loser waits."""
    trace = load_trace(path)
    for report, _ in trace.replay():
        waits = [
            d
            for d in report.decisions
            if not d.won and d.resource == Resource(ResourceKind.OBJECT, "pizza")
        ]
        if waits:
            break
    else:
        print("no behaviour waited for the pizza in this run")
        return
    loser = waits[0]
    wm = {info.id: info for info in trace.wm_at(report.cycle)}
    assert wm[loser.node_id].state is NodeState.ENABLED
    assert loser.rival_node is not None and wm[loser.rival_node].state is NodeState.RUNNING
    assert str(loser.resource) in wm[loser.rival_node].held
    print(f"cycle {report.cycle}: {loser.reason}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seeds", type=int, default=10, help="object layouts to try (10)")
    parser.add_argument("--out", help="folder for the trace (default: temporary)")
    parser.add_argument("--fast", action="store_true", help="3 seeds")
    args = parser.parse_args(argv)
    seeds = range(3 if args.fast else args.seeds)
    dual = [run_time_s(seed, None) for seed in seeds]
    single = [run_time_s(seed, ("left",)) for seed in seeds]
    for name, times in (("dual-arm", dual), ("single-arm", single)):
        spread = statistics.stdev(times) if len(times) > 1 else 0.0
        print(f"{name:10}  {statistics.mean(times):6.1f} ± {spread:4.1f} s over {len(times)} seeds")
    assert statistics.mean(dual) < statistics.mean(single), "two arms are faster than one"
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(args.out or scratch)
        folder.mkdir(parents=True, exist_ok=True)
        trace = folder / "pizza.jsonl"
        traced_run(trace, seed=2)
        check_first_contention(trace)
        print(f"trace: {trace} (try: sas replay {trace})" if args.out else "trace checked")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Executive cycle of sas against a py_trees and a BehaviorTree.CPP tick of the same shape.

Shape (issue 3): K parallel tasks of 10 leaves, one leaf running in each, all measured in one run.

* py_trees: a Parallel over K Sequences (``memory=False``) of 9 succeeding leaves and 1 running
  leaf, ticked in full (``tick_once``), 1 + K + 10 K nodes.
* BehaviorTree.CPP v4 (the C++ engine, through its ``behaviortreepy`` bindings): a Parallel over
  K ReactiveSequences of 9 AlwaysSuccess leaves and one KeepRunningUntilFailure over
  AlwaysSuccess, ticked in full (``tick_exactly_once``), 1 + 12 K nodes.
* sas: ``alive`` -> ``bench`` -> K tasks ``job(a_i)`` of 10 leaves ``leaf(a_i, j, o_i_j)``,
  1 + 1 + K + 10 K nodes. Each task has its own arm ``a_i`` (so that one leaf runs in each, as in
  py_trees) and each leaf its own target object; after the first cycle one leaf per task runs
  and the 9 others compete for the busy arm every cycle. Every node has a releaser of its own
  that reads the fact ``table.flag`` (``table.flag | !a_i.o_i_j.finished``: true either way), so
  a flip of it re-evaluates every releaser; none can be shared.

Three sas figures: a cycle in which every hand moves (every σ, λ and e recomputed and contention
re-run; the target is ≥ 10x py_trees at ~1,000 nodes), a cycle in which also a fact read by every
releaser flips (all releasers re-evaluated), and a cycle in which nothing changed (incremental
evaluation: only the arms' statuses are polled).

Then, for the largest K, the allocation of the whole WM (the executive built on the loaded LTM
and cycled until every node is allocated) against py_trees building the same tree: wall time
and memory per node (:mod:`tracemalloc`, measured apart from the timing).

Run: ``python benchmarks/bench_wm.py [--seconds S] [--tasks K...]`` (``pip install .[bench]``).
"""

from __future__ import annotations

import argparse
import gc
import time
import tracemalloc
from collections.abc import Callable, Mapping

import behaviortreepy
import numpy as np
import py_trees

from sas.executive import Executive
from sas.ltm import LTM, ltm_from_text
from sas.predicates.binding import HandFacts
from sas.world.protocol import BehaviourSpec, BehaviourStatus, WorldChanges

LEAVES = 10


def bench_ltm_text(tasks: int) -> str:
    """LTM of the sas side: K tasks of 10 leaves, each on its own arm and objects."""
    arms = [f"a{i}" for i in range(tasks)]
    objects = [f"o{i}_{j}" for i in range(tasks) for j in range(LEAVES)]
    lines = [f"arms {', '.join(arms)}.", f"objects table, {', '.join(objects)}."]
    jobs = ", ".join(f"(job({arm}), table.flag | !{arm}.finished)" for arm in arms)
    lines.append(f"schema(bench, <{jobs}>, table.finished).")
    for i, arm in enumerate(arms):
        leaves = ", ".join(
            f"(leaf({arm},{j},o{i}_{j}), table.flag | !{arm}.o{i}_{j}.finished)"
            for j in range(LEAVES)
        )
        lines.append(f"schema(job({arm}), <{leaves}>, table.finished).")
    lines.append("schema(leaf(A,N,O), <>, A.O.finished).")
    return "\n".join(lines) + "\n"


class BenchWorld:
    """A world whose hands move every cycle (``moving``) and whose behaviours never end."""

    def __init__(self, tasks: int, seed: int = 0) -> None:
        rng = np.random.default_rng(seed)
        self._arms = tuple(f"a{i}" for i in range(tasks))
        objects = [f"o{i}_{j}" for i in range(tasks) for j in range(LEAVES)]
        self._objects = {name: rng.uniform(-0.5, 0.5, 3) for name in objects}
        paths = rng.uniform(-0.5, 0.5, (16, tasks, 3))
        #: The hands' positions at each step of the path, as the world hands them over.
        self._hands = [{arm: path[i].copy() for i, arm in enumerate(self._arms)} for path in paths]
        self._step = 0
        self.moving = True
        self.flip_fact = False
        self._flag = False
        self._first = True
        self._running: set[str] = set()

    @property
    def arms(self) -> tuple[str, ...]:
        return self._arms

    @property
    def hand_facts(self) -> HandFacts:
        return HandFacts()  # nothing is ever held

    def time_s(self) -> float:
        return self._step * 0.01

    def facts(self) -> frozenset[str]:
        return frozenset({"table.flag"} if self._flag else ())

    def positions(self) -> Mapping[str, np.ndarray]:
        return {**self._objects, **self._hands[self._step % len(self._hands)]}

    def changes(self) -> WorldChanges:
        if self._first:
            self._first = False
            return WorldChanges(frozenset(), frozenset(), self.positions())
        added: frozenset[str] = frozenset()
        removed: frozenset[str] = frozenset()
        if self.flip_fact:
            self._flag = not self._flag
            added, removed = (
                (frozenset({"table.flag"}), removed)
                if self._flag
                else (added, frozenset({"table.flag"}))
            )
        if not self.moving:
            return WorldChanges(added, removed, {})
        return WorldChanges(added, removed, self._hands[self._step % len(self._hands)])

    def start(self, behaviour: BehaviourSpec) -> None:
        self._running.add(behaviour.arm)

    def stop(self, arm: str) -> None:
        self._running.discard(arm)

    def status(self, arm: str) -> BehaviourStatus:
        return BehaviourStatus.RUNNING if arm in self._running else BehaviourStatus.IDLE

    def failure_reason(self, arm: str) -> str:
        return ""

    def advance(self, dt_s: float | None) -> None:
        self._step += 1


def py_trees_tree(tasks: int) -> py_trees.behaviour.Behaviour:
    """A Parallel over K Sequences (memory=False) of 9 succeeding leaves and 1 running leaf."""
    sequences = []
    for i in range(tasks):
        leaves: list[py_trees.behaviour.Behaviour] = [
            py_trees.behaviours.Success(name=f"s{i}_{j}") for j in range(LEAVES - 1)
        ]
        leaves.append(py_trees.behaviours.Running(name=f"r{i}"))
        sequences.append(py_trees.composites.Sequence(f"task{i}", memory=False, children=leaves))
    return py_trees.composites.Parallel(
        "root", policy=py_trees.common.ParallelPolicy.SuccessOnAll(), children=sequences
    )


def bt_cpp_xml(tasks: int) -> str:
    """BT.CPP v4 XML of the same shape: a Parallel over K ReactiveSequences."""
    running = "<KeepRunningUntilFailure><AlwaysSuccess/></KeepRunningUntilFailure>"
    sequence = f"<ReactiveSequence>{'<AlwaysSuccess/>' * (LEAVES - 1)}{running}</ReactiveSequence>"
    return (
        '<root BTCPP_format="4"><BehaviorTree ID="Main">'
        f'<Parallel success_count="-1" failure_count="1">{sequence * tasks}</Parallel>'
        "</BehaviorTree></root>"
    )


def rate(step: Callable[[], None], seconds: float) -> float:
    """Calls of ``step`` per second over about ``seconds``."""
    step()
    count, start = 0, time.perf_counter()
    while True:
        for _ in range(10):
            step()
        count += 10
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            return count / elapsed


def bench_sas(tasks: int, seconds: float) -> tuple[int, float, float, float]:
    """(WM nodes, cycles/s when hands move, when also a fact flips, when nothing changes)."""
    executive = allocated_executive(tasks)
    world = executive.world
    assert isinstance(world, BenchWorld)
    running = len(executive.running())
    assert running == tasks, f"expected one running leaf per task, got {running}"
    nodes = len(executive.wm)

    def step() -> None:
        executive.cycle()
        world.advance(0.01)

    moving = rate(step, seconds)
    world.flip_fact = True
    flipping = rate(step, seconds)
    world.flip_fact = False
    world.moving = False
    executive.cycle()
    still = rate(step, seconds)
    assert len(executive.running()) == tasks
    return nodes, moving, flipping, still


def bench_py_trees(tasks: int, seconds: float) -> tuple[int, float]:
    """(tree nodes, full ticks/s)."""
    root = py_trees_tree(tasks)
    nodes = sum(1 for _ in root.iterate())
    return nodes, rate(root.tick_once, seconds)


def bench_bt_cpp(tasks: int, seconds: float) -> tuple[int, float]:
    """(tree nodes, full ticks/s) of BehaviorTree.CPP."""
    tree = behaviortreepy.BehaviorTreeFactory().create_tree_from_text(bt_cpp_xml(tasks))
    assert tree.tick_exactly_once() == behaviortreepy.NodeStatus.RUNNING
    return 1 + (LEAVES + 2) * tasks, rate(tree.tick_exactly_once, seconds)


def allocated_executive(tasks: int, ltm: LTM | None = None) -> Executive:
    """An executive whose WM holds every node of the benchmark (the lazy allocation done)."""
    world = BenchWorld(tasks)
    ltm = ltm or ltm_from_text(bench_ltm_text(tasks), "<bench>")
    executive = Executive(ltm, world)
    for _ in range(3):
        executive.cycle()
        world.advance(0.01)
    return executive


def allocation(build: Callable[[], object], repeats: int = 3) -> tuple[float, int]:
    """(best wall s of ``build``, bytes its result holds, traced apart from the timing)."""
    best = float("inf")
    for _ in range(repeats):
        gc.collect()
        start = time.perf_counter()
        built = build()
        best = min(best, time.perf_counter() - start)
        del built
    gc.collect()
    tracemalloc.start()
    before, _ = tracemalloc.get_traced_memory()
    built = build()
    gc.collect()
    after, _ = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    del built
    return best, after - before


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seconds", type=float, default=2.0, help="time per measurement")
    parser.add_argument("--tasks", type=int, nargs="*", default=[9, 91, 909], help="K values")
    args = parser.parse_args()
    print("ratios: sas / py_trees, sas / BT.CPP (both ticked in full, measured in this run)")
    print(
        f"{'K':>5} {'nodes sas/pt/bt':>17} {'py_trees/s':>10} {'BT.CPP/s':>9} "
        f"{'moving/s':>9} {'ratios':>11} {'+facts/s':>9} {'ratios':>11} "
        f"{'still/s':>9} {'ratios':>13}"
    )
    for tasks in args.tasks:
        tree_nodes, ticks = bench_py_trees(tasks, args.seconds)
        bt_nodes, bt_ticks = bench_bt_cpp(tasks, args.seconds)
        nodes, moving, flipping, still = bench_sas(tasks, args.seconds)
        cells = [
            f"{rate_:>9.0f} {rate_ / ticks:>5.1f} {rate_ / bt_ticks:>5.2f}"
            for rate_ in (moving, flipping, still)
        ]
        print(
            f"{tasks:>5} {f'{nodes}/{tree_nodes}/{bt_nodes}':>17} {ticks:>10.0f} "
            f"{bt_ticks:>9.0f} {cells[0]} {cells[1]} {cells[2]}"
        )
    tasks = max(args.tasks)
    ltm = ltm_from_text(bench_ltm_text(tasks), "<bench>")
    sas_s, sas_bytes = allocation(lambda: allocated_executive(tasks, ltm))
    tree_s, tree_bytes = allocation(lambda: py_trees_tree(tasks))
    nodes = len(allocated_executive(tasks, ltm).wm)
    tree_nodes = sum(1 for _ in py_trees_tree(tasks).iterate())
    print(f"allocation of K = {tasks}: sas {nodes} nodes, py_trees {tree_nodes} nodes")
    print(
        f"  wall      sas {sas_s * 1e3:8.1f} ms   py_trees {tree_s * 1e3:8.1f} ms   "
        f"ratio {tree_s / sas_s:.2f}x (py_trees time / sas time)"
    )
    print(
        f"  per node  sas {sas_bytes / nodes:8.0f} B    "
        f"py_trees {tree_bytes / tree_nodes:8.0f} B    "
        f"ratio {(tree_bytes / tree_nodes) / (sas_bytes / nodes):.2f}x (py_trees / sas)"
    )


if __name__ == "__main__":
    main()

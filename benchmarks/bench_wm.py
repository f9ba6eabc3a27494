"""Executive cycle of sas against a py_trees tick of the same shape, in one run.

Shape (issue 3): K parallel tasks of 10 leaves, one leaf running in each.

* py_trees: a Parallel over K Sequences (``memory=False``) of 9 succeeding leaves and 1 running
  leaf, ticked in full (``tick_once``), 1 + K + 10 K nodes.
* sas: ``alive`` -> ``bench`` -> K tasks ``job(a_i)`` of 10 leaves ``leaf(a_i, j, o_i_j)``,
  1 + 1 + K + 10 K nodes. Each task has its own arm ``a_i`` (so that one leaf runs in each, as in
  py_trees) and each leaf its own target object; after the first cycle one leaf per task runs
  and the 9 others compete for the busy arm every cycle.

Three sas figures: a cycle in which every hand moves (every σ, λ and e recomputed and contention
re-run; the target is ≥ 10x py_trees at ~1,000 nodes), a cycle in which also a fact read by every
releaser flips (all releasers re-evaluated), and a cycle in which nothing changed (incremental
evaluation: only the arms' statuses are polled).

Run: ``python benchmarks/bench_wm.py [--seconds S]``.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable, Mapping

import numpy as np
import py_trees

from sas.executive import Executive
from sas.ltm import ltm_from_text
from sas.world.protocol import BehaviourSpec, BehaviourStatus, WorldChanges

LEAVES = 10


def bench_ltm_text(tasks: int) -> str:
    """LTM of the sas side: K tasks of 10 leaves, each on its own arm and objects."""
    arms = [f"a{i}" for i in range(tasks)]
    objects = [f"o{i}_{j}" for i in range(tasks) for j in range(LEAVES)]
    lines = [f"arms {', '.join(arms)}.", f"objects table, {', '.join(objects)}."]
    jobs = ", ".join(f"(job({arm}), table.flag | !table.flag)" for arm in arms)
    lines.append(f"schema(bench, <{jobs}>, table.finished).")
    for i, arm in enumerate(arms):
        leaves = ", ".join(
            f"(leaf({arm},{j},o{i}_{j}), table.flag | !table.flag)" for j in range(LEAVES)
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
        self._paths = rng.uniform(-0.5, 0.5, (16, tasks, 3))
        self._step = 0
        self.moving = True
        self.flip_fact = False
        self._flag = False
        self._first = True
        self._running: set[str] = set()

    @property
    def arms(self) -> tuple[str, ...]:
        return self._arms

    def time_s(self) -> float:
        return self._step * 0.01

    def facts(self) -> frozenset[str]:
        return frozenset({"table.flag"} if self._flag else ())

    def positions(self) -> Mapping[str, np.ndarray]:
        hands = self._paths[self._step % len(self._paths)]
        return {**self._objects, **{arm: hands[i] for i, arm in enumerate(self._arms)}}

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
        hands = self._paths[self._step % len(self._paths)]
        return WorldChanges(added, removed, {arm: hands[i] for i, arm in enumerate(self._arms)})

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
    world = BenchWorld(tasks)
    executive = Executive(ltm_from_text(bench_ltm_text(tasks), "<bench>"), world)
    for _ in range(3):
        executive.cycle()
        world.advance(0.01)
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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seconds", type=float, default=2.0, help="time per measurement")
    parser.add_argument("--tasks", type=int, nargs="*", default=[9, 91, 909], help="K values")
    args = parser.parse_args()
    print(
        f"{'K':>5} {'sas nodes':>9} {'py_trees nodes':>14} {'py_trees tick/s':>15} "
        f"{'sas moving/s':>12} {'ratio':>6} {'sas +facts/s':>12} {'ratio':>6} "
        f"{'sas still/s':>11} {'ratio':>7}"
    )
    for tasks in args.tasks:
        tree_nodes, ticks = bench_py_trees(tasks, args.seconds)
        nodes, moving, flipping, still = bench_sas(tasks, args.seconds)
        print(
            f"{tasks:>5} {nodes:>9} {tree_nodes:>14} {ticks:>15.0f} {moving:>12.0f} "
            f"{moving / ticks:>6.1f} {flipping:>12.0f} {flipping / ticks:>6.1f} "
            f"{still:>11.0f} {still / ticks:>7.1f}"
        )


if __name__ == "__main__":
    main()

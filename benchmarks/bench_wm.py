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

Three sas figures: a cycle in which every hand moves (every σ, λ and e due; contention finds,
as in the cycle before, every candidate's arm busy: it looks again only when the candidates,
the arms' holders or the table's slots change, so here it is skipped, and since nothing else
reads σ, λ and e they are not worked out: :meth:`sas.wm.table.BehaviourTable.defer_attention`),
a cycle in
which also a fact read by every releaser flips (every releaser's truth looked up, through the
truth tables), and a cycle in which nothing changed (incremental evaluation: only the arms'
statuses are polled). Issue 18's target: each of them ≥ 10x py_trees and ≥ BT.CPP's full
tick, at ~1,000 and ~10,000 nodes.

Rates are per CPU second of this process, and the five subjects (py_trees, BT.CPP, the three
sas cycles) are measured in interleaved turns (``--turns``, each subject ``seconds / turns`` a
turn): on a machine shared with other work the load moves between turns, and a ratio is taken
within a turn, so it falls on both sides alike. Printed: medians over the turns.

Then, for the largest K, the allocation of the whole WM (the executive built on the loaded LTM
and cycled until every node is allocated) against py_trees building the same tree: wall time
and memory per node (:mod:`tracemalloc`, measured apart from the timing).

Run: ``python benchmarks/bench_wm.py [--seconds S] [--turns N] [--tasks K...]``
(``pip install .[bench]``).
"""

from __future__ import annotations

import argparse
import gc
import statistics
import time
import tracemalloc
from collections.abc import Callable, Mapping
from dataclasses import dataclass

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


@dataclass(frozen=True)
class Subject:
    """One thing measured: its step, and what puts it in its state before a turn."""

    name: str
    step: Callable[[], None]
    prepare: Callable[[], None] = lambda: None


def rate(step: Callable[[], None], seconds: float) -> float:
    """Calls of ``step`` per CPU second (this process's) over about ``seconds`` of it."""
    step()
    count, start = 0, time.process_time()
    while True:
        for _ in range(10):
            step()
        count += 10
        elapsed = time.process_time() - start
        if elapsed >= seconds:
            return count / elapsed


def interleaved(subjects: list[Subject], seconds: float, turns: int) -> list[dict[str, float]]:
    """Per turn, the rate of every subject, measured one after the other for ``seconds / turns``
    each: a change of the machine's load falls on all of them alike, not on one."""
    measured = []
    for _ in range(turns):
        rates = {}
        for subject in subjects:
            subject.prepare()
            rates[subject.name] = rate(subject.step, seconds / turns)
        measured.append(rates)
    return measured


def sas_subjects(executive: Executive) -> list[Subject]:
    """A cycle in which every hand moves, one in which also ``table.flag`` flips, one in which
    nothing changes (the world's flags set by ``prepare``)."""
    world = executive.world
    assert isinstance(world, BenchWorld)

    def step() -> None:
        executive.cycle()
        world.advance(0.01)

    def kind(moving: bool, flip_fact: bool) -> Callable[[], None]:
        def prepare() -> None:
            world.moving, world.flip_fact = moving, flip_fact

        return prepare

    return [
        Subject("moving", step, kind(True, False)),
        Subject("+facts", step, kind(True, True)),
        Subject("still", step, kind(False, False)),
    ]


def py_trees_subject(tasks: int) -> tuple[int, Subject]:
    """(tree nodes, a full tick of py_trees)."""
    root = py_trees_tree(tasks)
    return sum(1 for _ in root.iterate()), Subject("py_trees", root.tick_once)


def bt_cpp_subject(tasks: int) -> tuple[int, Subject]:
    """(tree nodes, a full tick of BehaviorTree.CPP)."""
    tree = behaviortreepy.BehaviorTreeFactory().create_tree_from_text(bt_cpp_xml(tasks))
    assert tree.tick_exactly_once() == behaviortreepy.NodeStatus.RUNNING
    return 1 + (LEAVES + 2) * tasks, Subject("BT.CPP", tree.tick_exactly_once)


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


def median_of(turns: list[dict[str, float]], name: str, peer: str | None = None) -> float:
    """The median over the turns of ``name``'s rate, or of its ratio to ``peer``'s."""
    return statistics.median(t[name] / (t[peer] if peer else 1.0) for t in turns)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seconds", type=float, default=2.0, help="CPU time per subject")
    parser.add_argument("--turns", type=int, default=5, help="interleaved turns it is cut into")
    parser.add_argument("--tasks", type=int, nargs="*", default=[9, 91, 909], help="K values")
    args = parser.parse_args()
    print(
        "rates per CPU second, medians over interleaved turns; ratios (medians of each turn's): "
        "sas / py_trees, sas / BT.CPP (both ticked in full)"
    )
    print(
        f"{'K':>5} {'nodes sas/pt/bt':>17} {'py_trees/s':>10} {'BT.CPP/s':>9} "
        f"{'moving/s':>9} {'ratios':>11} {'+facts/s':>9} {'ratios':>11} "
        f"{'still/s':>9} {'ratios':>13}"
    )
    for tasks in args.tasks:
        tree_nodes, py_trees_tick = py_trees_subject(tasks)
        bt_nodes, bt_tick = bt_cpp_subject(tasks)
        executive = allocated_executive(tasks)
        running = len(executive.running())
        assert running == tasks, f"expected one running leaf per task, got {running}"
        kinds = sas_subjects(executive)
        turns = interleaved([py_trees_tick, bt_tick, *kinds], args.seconds, args.turns)
        assert len(executive.running()) == tasks
        cells = [
            f"{median_of(turns, k.name):>9.0f} {median_of(turns, k.name, 'py_trees'):>5.1f} "
            f"{median_of(turns, k.name, 'BT.CPP'):>5.2f}"
            for k in kinds
        ]
        print(
            f"{tasks:>5} {f'{len(executive.wm)}/{tree_nodes}/{bt_nodes}':>17} "
            f"{median_of(turns, 'py_trees'):>10.0f} {median_of(turns, 'BT.CPP'):>9.0f} "
            f"{cells[0]} {cells[1]} {cells[2]}"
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

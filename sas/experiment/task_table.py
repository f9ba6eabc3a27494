"""A Table-I-like experiment of any learned task: single- against dual-arm trials.

For seeds ``S .. S+N-1`` each seed's scene (objects drawn in their areas by the task's scene)
is run twice, with both arms and with one (alternating left and right with the seed), by the
learned task in the MuJoCo world, and judged from the physics (:mod:`sas.sim.outcome`). Each
finished trial is kept in the output folder (:mod:`sas.experiment.store`: an interrupted
experiment resumes where it stopped); at the end the table is written with the results and the
figures (:mod:`sas.experiment.figure`). ``sas experiment table FILE`` runs it for any learned
task and ``sas experiment pizza`` for the paper's case (:mod:`sas.experiment.pizza`, its
scene by default the pizza's); :mod:`sas.cli.experiment_table` parses the options and shows the
progress and the table.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from sas.experiment.backends import Backend
from sas.experiment.figure import write_bar_chart, write_gantt
from sas.experiment.store import ResultStore
from sas.experiment.table import TableOne, table_one
from sas.experiment.trial import Condition, Protocol, TrialConfig, TrialResult
from sas.ltm.learned import sidecar_path
from sas.scene import scene_path_for

#: The conditions of ``--conditions``.
CONDITIONS: dict[str, tuple[Condition, ...]] = {
    "both": (Condition.DUAL, Condition.SINGLE),
    "dual": (Condition.DUAL,),
    "single": (Condition.SINGLE,),
}

Job = tuple[Condition, int]


def task_config(
    schema: Path,
    task: str | None,
    max_time_s: float,
    look_ahead: bool = True,
    protocol: Protocol = Protocol.RANDOMISED,
    fallback_scene: Path | None = None,
) -> TrialConfig:
    """The trials' shared configuration for the learned LTM ``schema``: its scene beside it
    (else the shipped one of its name, else ``fallback_scene``)."""
    scene = scene_path_for(schema, fallback=fallback_scene)
    return TrialConfig(
        str(schema.resolve()),
        str(scene.resolve()),
        task=task,
        max_time_s=max_time_s,
        look_ahead=look_ahead,
        protocol=protocol,
    )


def open_store(out: Path, config: TrialConfig, experiment: str) -> ResultStore:
    """The output folder of ``experiment`` (its name), opened (a folder of another experiment
    or configuration is refused)."""
    store = ResultStore(out, identity(config, experiment))
    store.open()
    return store


def identity(config: TrialConfig, experiment: str) -> dict[str, Any]:
    """What makes two runs' trials comparable: the experiment, the files' contents and the
    trial settings."""

    def digest(path: str) -> str:
        hasher = hashlib.sha256(Path(path).read_bytes())
        sidecar = sidecar_path(path)
        if path.endswith(".schema") and sidecar.is_file():
            hasher.update(sidecar.read_bytes())
        return hasher.hexdigest()

    return {
        "experiment": experiment,
        "ltm": config.ltm_path,
        "ltm_sha256": digest(config.ltm_path),
        "scene_sha256": digest(config.scene_path),
        "world": config.world,
        "task": config.task,
        "max_time_s": config.max_time_s,
        "single_arms": list(config.single_arms),
        "look_ahead": config.look_ahead,
        "protocol": config.protocol.value,
    }


def single_arm_refusal(config: TrialConfig) -> str | None:
    """Why no single-arm trial of ``config`` can run (its task needs two arms: the two-arm
    task it cannot do without, with its position in the LTM), or None: found before any trial
    runs, so that a two-arm task's experiment does not stop at its first single-arm trial."""
    from sas.executive.root import default_task, parse_task
    from sas.ltm import load_ltm
    from sas.ltm.arm_checks import arm_shortage

    ltm = load_ltm(config.ltm_path)
    task = default_task(ltm) if config.task is None else parse_task(config.task)
    for arm in config.single_arms:
        shortage = arm_shortage(ltm, task, (arm,))
        if shortage is not None:
            return str(shortage)
    return None


def wanted_jobs(seeds: Sequence[int], conditions: Sequence[Condition]) -> list[Job]:
    """Every (condition, seed) trial of the experiment, seed by seed."""
    return [(condition, seed) for seed in seeds for condition in conditions]


def run_jobs(
    backend: Backend,
    config: TrialConfig,
    jobs: Sequence[Job],
    store: ResultStore,
    finished: dict[Job, TrialResult],
    on_result: Callable[[TrialResult], None] | None = None,
) -> None:
    """Run ``jobs`` on ``backend``, keeping each result in ``store`` and ``finished`` as it
    comes (then ``on_result``)."""
    if not jobs:
        return

    def keep(result: TrialResult) -> None:
        store.save(result)
        finished[(result.condition, result.seed)] = result
        if on_result is not None:
            on_result(result)

    backend.run(config, longest_first(jobs), keep)


def longest_first(jobs: Sequence[Job]) -> list[Job]:
    """``jobs`` with the single-arm trials first (seed by seed within each condition): one arm
    doing the whole task takes longest (the pizza: ~40 s simulated against ~28 s), so the
    shorter dual-arm trials are what is left when one worker runs out of work before another,
    and the last trial keeps the other cores idle for less time. The results do not depend on
    the order."""
    return sorted(jobs, key=lambda job: job[0] is not Condition.SINGLE)


def write_report(
    results: Sequence[TrialResult], store: ResultStore, out: Path
) -> tuple[TableOne, list[str]]:
    """Table I of ``results``, written with the results and the figures into ``out``; returns
    the table and the names of the files written."""
    table = table_one(results)
    store.write_results(results, table.to_data())
    write_bar_chart(table, out / "table1.png", f"Table I, {len(results)} trials")
    dual = [r for r in results if r.condition is Condition.DUAL]
    shown = next((r for r in dual if r.success), dual[0] if dual else None)
    written = ["results.csv", "results.json", "table1.png"]
    if shown is not None:
        write_gantt(shown, out / "gantt_dual.png")
        written.append("gantt_dual.png")
    return table, written

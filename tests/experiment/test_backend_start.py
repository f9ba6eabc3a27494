"""Local workers started ahead of their trials (while the pizza is taught) run the same trials,
and the trials go to the workers single-arm first."""

from __future__ import annotations

import shutil
from pathlib import Path

from sas.experiment.backends import LocalBackend, started
from sas.experiment.task_table import longest_first, wanted_jobs
from sas.experiment.trial import Condition, TrialConfig, TrialResult, run_trial
from sas.resources import shipped_ltm


def _symbolic_pizza(folder: Path) -> TrialConfig:
    for name in ("pizza.schema", "pizza.scene.toml"):
        shutil.copy(shipped_ltm(name), folder / name)
    return TrialConfig(str(folder / "pizza.schema"), str(folder / "pizza.scene.toml"), "symbolic")


def test_workers_started_early_give_the_trials_run_in_process(tmp_path: Path) -> None:
    config = _symbolic_pizza(tmp_path)
    jobs = [(Condition.DUAL, 1), (Condition.SINGLE, 2)]
    found: list[TrialResult] = []
    backend = LocalBackend(workers=2)
    with started(backend, config.world, len(jobs)):
        assert backend._pool is not None
        backend.run(config, jobs, found.append)
        assert backend._pool is None  # the run shut them down
    assert sorted(found, key=lambda r: r.seed) == [run_trial(config, *job) for job in jobs]


def test_workers_started_for_nothing_are_shut_down() -> None:
    backend = LocalBackend(workers=2)
    with started(backend, "no such world", 4):  # left for a trial to report
        pool = backend._pool
        assert pool is not None
    assert backend._pool is None
    assert pool._shutdown_thread


def test_single_arm_trials_go_first_in_seed_order() -> None:
    jobs = wanted_jobs(range(3, 7), (Condition.DUAL, Condition.SINGLE))
    ordered = longest_first(jobs)
    assert len(ordered) == len(jobs) and set(ordered) == set(jobs)
    assert ordered == [(Condition.SINGLE, s) for s in range(3, 7)] + [
        (Condition.DUAL, s) for s in range(3, 7)
    ]

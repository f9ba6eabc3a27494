"""Trials are pure functions of (config, condition, seed): the same on local workers and Ray."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from sas.experiment.backends import PINNED_THREADS, LocalBackend, RayBackend, pinned_environment
from sas.experiment.trial import Condition, TrialConfig, TrialResult, run_trial
from sas.resources import shipped_ltm
from tests.experiment.learned_task import seed_with, teach_topping


@pytest.fixture(scope="module")
def config(tmp_path_factory: pytest.TempPathFactory) -> TrialConfig:
    schema = teach_topping(tmp_path_factory.mktemp("learned"), seed=3)
    return TrialConfig(
        str(schema), str(shipped_ltm("pizza.scene.toml")), task="add(left,tomato)", max_time_s=30.0
    )


def _jobs() -> list[tuple[Condition, int]]:
    seed = seed_with("tomato", "left")  # even seed: the single-arm trial uses the left arm
    assert seed % 2 == 0
    return [(Condition.SINGLE, seed), (Condition.DUAL, seed)]


def _collect(
    backend: LocalBackend | RayBackend, config: TrialConfig
) -> dict[tuple[Condition, int], TrialResult]:
    found: dict[tuple[Condition, int], TrialResult] = {}
    backend.run(config, _jobs(), lambda r: found.__setitem__((r.condition, r.seed), r))
    return found


def test_local_workers_and_ray_give_identical_results(config: TrialConfig) -> None:
    ray = pytest.importorskip("ray")
    local = _collect(LocalBackend(workers=2), config)
    assert set(local) == set(_jobs())
    assert all(r.success for r in local.values()), [r.reason for r in local.values()]
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        remote = _collect(RayBackend(), config)
    finally:
        ray.shutdown()
    assert remote == local  # every field but the wall time, bit for bit
    in_process = run_trial(config, *_jobs()[0])
    assert in_process == local[_jobs()[0]]


def test_thread_counts_are_pinned_for_workers_and_restored() -> None:
    before = {name: os.environ.get(name) for name in PINNED_THREADS}
    with pinned_environment():
        assert all(os.environ[name] == "1" for name in PINNED_THREADS)
    assert {name: os.environ.get(name) for name in PINNED_THREADS} == before


def test_a_trial_is_a_function_of_its_seed(config: TrialConfig) -> None:
    condition, seed = _jobs()[0]
    first, second = run_trial(config, condition, seed), run_trial(config, condition, seed)
    assert first == second
    other = run_trial(config, condition, seed_with("tomato", "left", start=seed + 1))
    assert other.time_s != first.time_s or other.intervals != first.intervals


def test_the_experiment_command_writes_results_and_resumes(
    config: TrialConfig, tmp_path: Path
) -> None:
    from sas.cli.main import main

    seed = _jobs()[0][1]
    arguments = [
        "experiment",
        "pizza",
        "--ltm",
        config.ltm_path,
        "--task",
        config.task or "",
        "--trials",
        "1",
        "--seed",
        str(seed),
        "--workers",
        "1",
        "--out",
        str(tmp_path),
        "--max-time",
        "30",
    ]
    assert main(arguments) == 0
    for name in ("results.csv", "results.json", "table1.png", "gantt_dual.png", "config.json"):
        assert (tmp_path / name).is_file(), name
    trials = sorted(p.name for p in (tmp_path / "trials").iterdir())
    assert trials == [f"dual-{seed}.json", f"single-{seed}.json"]
    stamp = (tmp_path / "trials" / f"dual-{seed}.json").stat().st_mtime_ns
    assert main(arguments) == 0  # resumed: nothing left to run, the trial file is untouched
    assert (tmp_path / "trials" / f"dual-{seed}.json").stat().st_mtime_ns == stamp
    assert main([*arguments[:-2], "--max-time", "20"]) == 2  # another configuration: refused

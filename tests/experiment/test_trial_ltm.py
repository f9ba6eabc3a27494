"""A process loads a trial's LTM once and uses it again while its files keep their text, and
finds its world factory once."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from sas.experiment import trial
from sas.experiment.trial import Condition, TrialConfig, run_trial, trial_ltm
from sas.resources import shipped_ltm


def _copy_pizza(folder: Path) -> Path:
    for name in ("pizza.schema", "pizza.scene.toml"):
        shutil.copy(shipped_ltm(name), folder / name)
    return folder / "pizza.schema"


def test_a_kept_ltm_gives_the_trials_a_fresh_one_gives(tmp_path: Path) -> None:
    schema = _copy_pizza(tmp_path)
    config = TrialConfig(str(schema), str(tmp_path / "pizza.scene.toml"), world="symbolic")
    kept = [run_trial(config, condition, 1) for condition in (Condition.DUAL, Condition.SINGLE)]
    assert trial_ltm(str(schema)) is trial_ltm(str(schema))
    fresh = []
    for condition in (Condition.SINGLE, Condition.DUAL):  # the other order, each LTM new
        trial._LOADED.clear()
        fresh.append(run_trial(config, condition, 1))
    assert kept == fresh[::-1]
    assert all(result.success for result in kept)


def test_an_ltm_whose_file_changed_is_loaded_again(tmp_path: Path) -> None:
    schema = _copy_pizza(tmp_path)
    first = trial_ltm(str(schema))
    schema.write_text(schema.read_text() + "\n% a comment\n", encoding="utf-8")
    second = trial_ltm(str(schema))
    assert second is not first
    assert second.sources[str(schema)].endswith("% a comment\n")
    assert trial_ltm(str(schema)) is second


def test_a_process_finds_its_world_factory_once(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Finding a world by name reads every installed distribution's entry points: a worker
    finds it for its first trial and keeps it; the trials are those make_world gives."""
    import sas.world.factory as factory

    schema = _copy_pizza(tmp_path)
    config = TrialConfig(str(schema), str(tmp_path / "pizza.scene.toml"), world="symbolic")
    lookups = []
    real = factory.registered
    monkeypatch.setattr(factory, "registered", lambda *a: lookups.append(a) or real(*a))
    monkeypatch.setattr(trial, "_FACTORIES", {})
    kept = [run_trial(config, Condition.DUAL, seed) for seed in (1, 2)]
    assert len(lookups) == 1
    assert trial.trial_world_factory("symbolic") is trial.trial_world_factory("symbolic")
    monkeypatch.setattr(trial, "trial_world_factory", factory.world_factory)
    assert [run_trial(config, Condition.DUAL, seed) for seed in (1, 2)] == kept
    assert len(lookups) == 3

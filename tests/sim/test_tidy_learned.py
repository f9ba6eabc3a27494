"""The tidy task end to end on the robot: the shipped task and scene taught as shipped by the
synthetic teacher (both arms, teacher seed 0), run in MuJoCo with one arm and, by ``sas
experiment table``, with both, judged from the physics: the blocks stacked on the base, the ball
and the can in the bin, all at rest, nothing held (docs/execution.md, *The tidy task on the
robot*)."""

from __future__ import annotations

from pathlib import Path

import pytest

from sas.experiment.task_table import task_config
from sas.experiment.trial import Condition, run_trial

from .taught import dual_table_trial, teach_shipped

SEED = 3  # a scene of the tuning seeds 0-19 (docs/execution.md)


@pytest.fixture(scope="module")
def learned(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return teach_shipped(tmp_path_factory.mktemp("tidy"), "tidy.schema")


def test_the_learned_tidy_task_succeeds_on_the_robot_with_one_arm(learned: Path) -> None:
    config = task_config(learned, None, 120.0)
    result = run_trial(config, Condition.SINGLE, SEED)
    assert result.success, result.failure_reason
    assert result.arms == ("right",) and result.contact_episodes == 0
    groups = {i.group for i in result.intervals}
    assert {"stack(right,red,base)", "store(right,can)"} <= groups


def test_sas_experiment_table_runs_it_with_both_arms(learned: Path, tmp_path: Path) -> None:
    trial = dual_table_trial(learned, SEED, tmp_path / "table")
    assert trial["status"] == "done" and trial["arms"] == ["left", "right"]
    assert {i["arm"] for i in trial["intervals"]} == {"left", "right"}

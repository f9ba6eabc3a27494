"""The shipped handover task end to end on the robot as a user runs it: taught by the synthetic
teacher with both hands in one session (teacher seed 0), then run in MuJoCo with both arms and
judged from the physics: the left arm takes the cup, hands it over to the right one above the
central area, which puts it on the mat; both hands lift the tray and carry it onto the stand
(docs/execution.md, *The handover task on the robot*)."""

from __future__ import annotations

from pathlib import Path

import pytest

from sas.cli.main import main
from sas.experiment.trial import TrialResult

from .taught import dual_table_trial, teach_shipped

SEED = 3  # a scene of the tuning seeds 0-10 (docs/execution.md)


@pytest.fixture(scope="module")
def learned(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return teach_shipped(tmp_path_factory.mktemp("handover"), "handover.schema")


def test_the_taught_task_succeeds_on_the_robot_and_the_table_reports_its_two_arm_figures(
    learned: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    result = TrialResult.from_data(dual_table_trial(learned, SEED, tmp_path / "table"))
    assert result.success and result.arms == ("left", "right")
    assert result.contact_episodes == 0
    assert [record.verb for record in result.two_arm] == ["handover", "lift", "carry"]
    assert all(record.status != "failure" for record in result.two_arm)
    handover, _, carry = result.two_arm
    assert 1.0 < handover.end_s - handover.start_s < 15.0
    assert carry.coupled_samples > 100 and carry.coupling_max_m < 0.002
    done = {i.subtask for i in result.intervals if i.status != "failure"}
    assert {"subtask(left,take,cup)", "subtask(right,put,cup,mat)"} <= done
    printed = capsys.readouterr().out
    for verb in ("handover", "lift", "carry"):
        assert f"two-arm {verb}: 1 ran" in printed
    assert "relative-pose error while coupled" in printed


def test_single_arm_trials_of_the_two_arm_task_are_refused_before_any_trial_runs(
    learned: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "table"
    arguments = ["experiment", "table", str(learned), "--trials", "1", "--workers", "1"]
    assert main([*arguments, "--out", str(out)]) == 2  # both conditions, the default
    error = capsys.readouterr().err
    assert "no single-arm trials of a task that needs two arms" in error
    assert f"{learned}:" in error and "bring(both(A,B),tray,stand) needs two arms" in error
    assert "--conditions dual" in error
    assert not out.exists()

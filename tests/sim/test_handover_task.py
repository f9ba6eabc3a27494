"""The shipped handover task end to end on the MuJoCo robot: a learned LTM (every motion fitted
from a straight-line demonstration, tests/sim/straight_ltm.py) run by the executive on the
divided table, judged from the physics: the left arm takes the cup, hands it over to the right
one over the central area, which puts it on the mat; both hands lift the tray and carry it
onto the stand."""

from __future__ import annotations

from pathlib import Path

import pytest

from sas.experiment.trial import Condition, TrialConfig, run_trial
from tests.sim.straight_ltm import write_learned


@pytest.mark.parametrize("seed", [3])
def test_the_handover_task_runs_on_the_robot_and_the_physics_shows_it_done(
    tmp_path: Path, seed: int
) -> None:
    schema, _ = write_learned(tmp_path)
    config = TrialConfig(str(schema), str(tmp_path / "learned.scene.toml"), max_time_s=60.0)
    result = run_trial(config, Condition.DUAL, seed)
    assert result.success, result.failure_reason
    assert result.contact_episodes == 0
    verbs = [record.verb for record in result.two_arm]
    assert verbs == ["handover", "lift", "carry"]
    assert all(record.status != "failure" for record in result.two_arm)
    carry = result.two_arm[-1]
    assert carry.coupled_samples > 100 and carry.coupling_max_m < 0.002
    took = {i.subtask for i in result.intervals if i.status == "success"}
    assert {"subtask(left,take,cup)", "subtask(right,put,cup,mat)"} <= took

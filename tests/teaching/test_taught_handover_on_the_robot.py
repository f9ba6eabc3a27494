"""The shipped two-arm task taught as a user teaches it (``sas teach --synthetic --ltm
ltm/handover.schema``: one demonstration with both hands) and run on the MuJoCo robot, judged
from the physics: the taught handover, lift and carry play on both arms, with no arm-against-arm
contact and the tray kept rigid between the hands. Scene seed 11: not one the teacher's handover
and lift were tuned on (7 here, 3 by s32's runs)."""

from __future__ import annotations

from pathlib import Path

from sas.cli.main import main
from sas.experiment.trial import Condition, TrialConfig, run_trial
from sas.resources import shipped_ltm


def test_the_taught_handover_task_succeeds_on_the_robot(tmp_path: Path) -> None:
    schema = tmp_path / "learned.schema"
    assert main(["teach", "--synthetic", "--ltm", str(shipped_ltm("handover.schema")),
                 "--out", str(schema)]) == 0  # fmt: skip
    config = TrialConfig(str(schema), str(tmp_path / "learned.scene.toml"), max_time_s=60.0)
    result = run_trial(config, Condition.DUAL, 11)
    assert result.success, result.failure_reason
    assert result.contact_episodes == 0
    assert [record.verb for record in result.two_arm] == ["handover", "lift", "carry"]
    assert all(record.status != "failure" for record in result.two_arm)
    carry = result.two_arm[-1]
    assert carry.coupled_samples > 100 and carry.coupling_max_m < 0.002
    done = {i.subtask for i in result.intervals if i.status == "success"}
    assert {"subtask(left,take,cup)", "subtask(right,put,cup,mat)"} <= done

"""The figures of two-arm behaviours over an experiment's trials: per verb, how many ran and
succeeded, their durations and the hands' relative-pose errors while coupled; a trial keeps its
records through the store's plain data."""

from __future__ import annotations

import dataclasses

from sas.experiment.lower_bound import LowerBound
from sas.experiment.trial import Condition, TrialResult
from sas.experiment.two_arm import TwoArmRecord, two_arm_lines

HANDOVER = "subtask(both(left,right),handover,cup)"
CARRY = "subtask(both(left,right),carry,tray,stand)"


def test_the_lines_sum_up_each_verb_over_the_trials() -> None:
    carried = TwoArmRecord(CARRY, 9.0, 11.5, "success", 100, 0.0004, 0.0001, 0.003)
    dropped = TwoArmRecord(CARRY, 9.0, 10.0, "failure", 50, 0.002, 0.0004, 0.01)
    runs = [
        [TwoArmRecord(HANDOVER, 2.0, 6.0, "success"), carried],
        [TwoArmRecord(HANDOVER, 2.0, 5.0, "success"), dropped],
        [TwoArmRecord(HANDOVER, 1.0, 1.5, "failure")],
        [TwoArmRecord(HANDOVER, 1.0, 6.0, "idle")],
    ]
    lines = two_arm_lines(runs)
    assert lines == [
        "two-arm carry: 2 ran; 1 to their last phase, 0 stopped earlier by the executive, 1 "
        "failed; 2.50 s (2.50-2.50) each; hands' relative-pose error while coupled: max 2.0 mm, "
        "0.57 deg, mean 0.20 mm",
        "two-arm handover: 4 ran; 2 to their last phase, 1 stopped earlier by the executive, 1 "
        "failed; 4.00 s (3.00-5.00) each",
    ]
    assert two_arm_lines([[], []]) == []


def test_a_trial_keeps_its_two_arm_records_through_plain_data() -> None:
    record = TwoArmRecord(CARRY, 9.0, 11.5, "success", 100, 0.0004, 0.0001, 0.003)
    result = TrialResult(
        Condition.DUAL, 4, ("left", "right"), "done", 20.0, 2000, "", 0, (),
        LowerBound(0.0, (), 0.0, None), two_arm=(record,), object_contact_episodes=3,
    )  # fmt: skip
    again = TrialResult.from_data(result.to_data())
    assert again == result and again.two_arm[0].verb == "carry"
    old = result.to_data()
    del old["two_arm"], old["object_contact_episodes"]
    assert TrialResult.from_data(old) == dataclasses.replace(
        result, two_arm=(), object_contact_episodes=0
    )

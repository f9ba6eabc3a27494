"""A trial keeps every wait of its run (for the Gantt chart), and the paper's protocol."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pytest

from sas.executive.report import CycleInputs, CycleReport
from sas.experiment.recording import SHARED_SPACE, Recorder
from sas.experiment.trial import Condition, Protocol, TrialConfig, TrialResult, run_trial
from sas.resources import shipped_ltm
from sas.scene import draw_positions, load_scene
from sas.viz.run_timeline import read_timeline
from sas.wm.alive import RunOutcome

PIZZA_SCENE = load_scene(shipped_ltm("pizza.scene.toml"))

BOTTLES = ("tomato", "oil", "cheese", "basil")  # the pizza scene's bottles


def _symbolic(look_ahead: bool = True) -> TrialConfig:
    return TrialConfig(
        str(shipped_ltm("pizza.schema")),
        str(shipped_ltm("pizza.scene.toml")),
        world="symbolic",
        look_ahead=look_ahead,
    )


def test_the_waits_of_a_trial_are_those_its_trace_shows(tmp_path: Path) -> None:
    from sas.cli.main import main

    result = run_trial(_symbolic(), Condition.DUAL, 0)
    trace = tmp_path / "run.jsonl"
    assert main(["run", str(shipped_ltm("pizza.schema")), "--trace", str(trace), "--quiet"]) == 0
    expected = [
        (w.arm, w.task, w.resource, w.start_s, w.end_s)
        for w in read_timeline(trace).waits
        if w.end_s > w.start_s
    ]
    assert expected  # the pizza's pours wait for each other
    assert sorted((w.arm, w.task, w.resource, w.start_s, w.end_s) for w in result.waits) == sorted(
        expected
    )
    assert TrialResult.from_data(result.to_data()) == result


@dataclass
class _Spec:
    node_id: int


@dataclass
class _Behaviour:
    spec: _Spec
    waiting_for: str | None = None
    waited_s: float = 0.0


class _World:
    """Only what the recorder reads: the behaviour running on an arm."""

    def __init__(self) -> None:
        self.running: dict[str, _Behaviour] = {}

    def behaviour(self, arm: str) -> _Behaviour | None:
        return self.running.get(arm)


def test_a_segment_held_at_its_start_for_the_space_over_the_pizza_is_a_wait() -> None:
    from sas.executive import Executive, ExecutiveConfig
    from sas.ltm import load_ltm
    from sas.scene import load_scene
    from sas.world.factory import WorldRequest, make_world

    ltm = load_ltm(shipped_ltm("pizza.schema"))
    scene = load_scene(shipped_ltm("pizza.scene.toml"))
    executive = Executive(
        ltm, make_world("symbolic", WorldRequest(ltm, scene, 0)), ExecutiveConfig()
    )
    world = _World()
    recorder = Recorder(executive, world)
    recorder.running[7] = ("right", "segment(subtask(right,take,oil),0)", 1.0, True, ("oil",))
    world.running["right"] = _Behaviour(_Spec(7))
    for cycle, (t, blocker) in enumerate([(1.0, None), (1.5, "left"), (2.0, "left"), (2.5, None)]):
        world.running["right"].waiting_for = blocker
        recorder.add(_report(cycle, t))
    waits = recorder.finish(3.0, "running")
    assert [(w.arm, w.resource, w.rival, w.start_s, w.end_s) for w in waits] == [
        ("right", SHARED_SPACE, "left", 1.5, 2.5)
    ]


def _report(cycle: int, time_s: float) -> CycleReport:
    """A cycle in which nothing happened."""
    return CycleReport(
        cycle, time_s, CycleInputs(time_s), (), (), (), (), (), (), (), (), RunOutcome.RUNNING
    )


def test_the_paper_protocol_puts_every_bottle_in_the_single_arms_area() -> None:
    config = TrialConfig("x.schema", "x.scene.toml", protocol=Protocol.PAPER)
    arms = [config.arms(Condition.SINGLE, seed) for seed in range(1000, 1005)]
    assert arms == [("left",)] * 3 + [("right",)] * 2  # the paper: 3 left, 2 right
    assert config.arms(Condition.DUAL, 1000) is None
    assert config.bottle_area(Condition.DUAL, 1000) is None
    for seed in range(1000, 1005):
        area = config.bottle_area(Condition.SINGLE, seed)
        assert (area,) == config.arms(Condition.SINGLE, seed)
        positions = draw_positions(PIZZA_SCENE, seed, {b: area for b in BOTTLES})
        assert all(PIZZA_SCENE.areas[area].contains(positions[b]) for b in BOTTLES)
    randomised = TrialConfig("x.schema", "x.scene.toml")
    assert randomised.bottle_area(Condition.SINGLE, 1000) is None
    assert Protocol.PAPER.trials == 5 and Protocol.RANDOMISED.trials == 10


@pytest.mark.parametrize("look_ahead", [True, False])
def test_both_modes_run_and_the_look_ahead_reaches_the_executive(look_ahead: bool) -> None:
    result = run_trial(_symbolic(look_ahead), Condition.DUAL, 0)
    assert result.success, result.failure_reason

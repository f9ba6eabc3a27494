"""The shipped pizza task in the symbolic world: dual- and single-arm runs, attention, cues."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from sas.attention import AttentionConfig
from sas.errors import InputError
from sas.executive import Executive, ExecutiveConfig, RunStatus, run_until_done
from sas.executive.report import CycleReport
from sas.ltm import load_ltm
from sas.resources import shipped_ltm
from sas.scene import load_scene
from sas.testing import check_cycle
from sas.world.symbolic import SymbolicWorld

TOPPINGS = ("tomato", "oil", "cheese", "basil")
LTM_PIZZA = load_ltm(shipped_ltm("pizza.schema"))
SCENE = load_scene(shipped_ltm("pizza.scene.toml"))


def run(
    seed: int, arms: tuple[str, ...] | None = None
) -> tuple[Executive, list[CycleReport], RunStatus, float]:
    world = SymbolicWorld(SCENE, seed)
    ex = Executive(LTM_PIZZA, world, ExecutiveConfig(arms=arms))
    reports: list[CycleReport] = []

    def observe(report: CycleReport) -> None:
        check_cycle(ex, report)
        reports.append(report)

    result = run_until_done(ex, on_report=observe)
    return ex, reports, result.status, result.time_s


@pytest.mark.parametrize("arms", [None, ("left",), ("right",)])
@pytest.mark.parametrize("seed", range(5))
def test_pizza_completes_with_every_topping_used(seed: int, arms: tuple[str, ...] | None) -> None:
    ex, reports, status, _ = run(seed, arms)
    assert status is RunStatus.DONE
    assert {"tomato.used", "oil.used", "cheese.used", "basil.used"} <= ex.facts()
    used_arms = {spec.arm for r in reports for spec in r.started}
    assert used_arms == set(arms or ("left", "right"))


def test_toppings_follow_the_cook_s_order() -> None:
    for seed in range(5):
        _, reports, _, _ = run(seed)
        poured = [s.subject for r in reports for s in r.started if s.action == "pour"]
        assert poured.index("cheese") > poured.index("tomato")
        assert poured[-1] == "basil"


def test_two_arms_are_faster_than_one_on_average() -> None:
    dual = np.mean([run(seed)[3] for seed in range(10)])
    single = np.mean([run(seed, ("left",))[3] for seed in range(10)])
    assert dual < 0.9 * single


def test_without_the_awaited_cue_the_first_winner_is_the_most_accessible_take() -> None:
    plain = ExecutiveConfig(attention=AttentionConfig(awaited_gain=1.0))
    for seed in range(10):
        world = SymbolicWorld(SCENE, seed)
        positions = world.positions()
        ex = Executive(LTM_PIZZA, world, plain)
        report = ex.cycle()
        bottles = ("tomato", "oil")
        distances = {
            (arm, b): np.linalg.norm(positions[arm] - positions[b] - [0, 0, 0])
            for arm in ("left", "right")
            for b in bottles
        }
        first = max(report.decisions, key=lambda d: d.emphasis)
        assert first.won
        spec = next(s for s in report.started if s.node_id == first.node_id)
        assert (spec.arm, spec.subject) == min(distances, key=lambda k: distances[k])


def test_what_the_cheese_and_the_basil_wait_on_is_taken_first() -> None:
    """The tomato (the cheese, then the basil, wait on it) weighs more than the oil (only the
    basil waits on it): however near the oil is, the first take is the tomato's."""
    for seed in range(10):
        ex = Executive(LTM_PIZZA, SymbolicWorld(SCENE, seed), ExecutiveConfig(arms=("left",)))
        report = ex.cycle()
        assert [s.task for s in report.started] == ["subtask(left,take,tomato)"]
        depths = {o: ex.wm[ex.wm.find(f"add(left,{o})")[0]].awaited for o in TOPPINGS}
        assert depths == {"tomato": 2, "oil": 1, "cheese": 1, "basil": 0}


def test_a_cue_raises_a_task_over_a_closer_one() -> None:
    for seed in range(5):
        world = SymbolicWorld(SCENE, seed)
        ex = Executive(LTM_PIZZA, world)
        ex.raise_magnitude("add(right,tomato)", 100.0)
        report = ex.cycle()
        assert report.inputs.cues == (("add(right,tomato)", 100.0),)
        right = next(s for s in report.started if s.arm == "right")
        assert right.task == "subtask(right,take,tomato)"


def test_losing_arm_waits_with_a_reason_about_the_pizza() -> None:
    reasons = [d.reason for seed in range(10) for r in run(seed)[1] for d in r.decisions]
    assert any("waits: pizza held by" in reason for reason in reasons)


def test_a_disabled_arm_leaves_the_task_to_the_other() -> None:
    for seed in range(5):
        world = SymbolicWorld(SCENE, seed)
        ex = Executive(LTM_PIZZA, world)
        ex.cycle()
        world.disable_arm("left")
        result = run_until_done(ex, on_report=functools.partial(check_cycle, ex))
        assert result.status is RunStatus.DONE
        assert {"tomato.used", "oil.used", "cheese.used", "basil.used"} <= ex.facts()


def test_a_bottle_stranded_in_a_broken_hand_is_reported_stuck() -> None:
    world = SymbolicWorld(SCENE, 0)
    ex = Executive(LTM_PIZZA, world)
    ex.cycle()
    while not any(f.endswith(".taken") and f.startswith("left.") for f in world.facts()):
        world.advance(None)
        ex.cycle()
    world.disable_arm("left")
    result = run_until_done(ex)
    assert result.status is RunStatus.STUCK
    assert "no behaviour can start" in result.reason


def test_a_cycle_without_change_is_quiet_and_changes_nothing() -> None:
    world = SymbolicWorld(SCENE, 3)
    ex = Executive(LTM_PIZZA, world)
    ex.cycle()
    world.advance(None)
    ex.cycle()
    before = ex.wm.snapshot()
    report = ex.cycle()
    assert report.quiet
    assert ex.wm.snapshot() == before


def test_unknown_arm_and_task_are_input_errors() -> None:
    world = SymbolicWorld(SCENE, 0)
    with pytest.raises(InputError, match="unknown arm middle"):
        Executive(LTM_PIZZA, world, ExecutiveConfig(arms=("middle",)))
    with pytest.raises(InputError, match="names bake"):
        Executive(LTM_PIZZA, world, task="bake")
    with pytest.raises(InputError, match="magnitude factor must be positive"):
        Executive(LTM_PIZZA, world).raise_magnitude("pizza", 0.0)


def test_cues_of_unknown_tasks_and_odd_factors_are_input_errors() -> None:
    executive = Executive(LTM_PIZZA, SymbolicWorld(SCENE, 0))
    with pytest.raises(InputError, match="names bake, which is no arm, object or name"):
        executive.raise_magnitude("add(left,bake)", 2.0)
    with pytest.raises(InputError, match=r"no schema matches task subtask\(left,take,pizza,oil\)"):
        executive.raise_magnitude("subtask(left,take,pizza,oil)", 2.0)
    for factor in (float("nan"), float("inf"), -1.0):
        with pytest.raises(InputError, match="positive and finite"):
            executive.raise_magnitude("add(left,tomato)", factor)
    executive.raise_magnitude("add(A,tomato)", 2.0)  # a known task, any arm: accepted

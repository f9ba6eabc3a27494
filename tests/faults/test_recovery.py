"""Recovery from each fault in the symbolic world: re-targeting, restarts after a lost context,
the other arm taking over, and the rest going on past an impossible part."""

from __future__ import annotations

import functools
from collections.abc import Sequence

import pytest

from sas.executive import Executive, ExecutiveConfig, RunStatus, run_until_done
from sas.executive.report import CycleReport
from sas.faults import (
    Fault,
    FaultInjector,
    SupervisedRun,
    Verdict,
    arm_disabled,
    object_dropped,
    object_moved,
    object_removed,
    supervise,
    unreachable,
)
from sas.testing import check_cycle
from sas.world.symbolic import SymbolicWorld
from tests.faults.conftest import PIZZA, SCENE, TOPPINGS


def faulty_run(
    faults: Sequence[Fault],
    seed: int = 0,
    arms: tuple[str, ...] | None = None,
    max_restarts: int = 2,
) -> tuple[Executive, SupervisedRun, list[CycleReport]]:
    world = FaultInjector(SymbolicWorld(SCENE, seed), faults)
    config = ExecutiveConfig(arms=arms, keep_going=True, max_restarts=max_restarts)
    executive = Executive(PIZZA, world, config)
    reports: list[CycleReport] = []

    def observe(report: CycleReport) -> None:
        check_cycle(executive, report)
        reports.append(report)

    return executive, supervise(executive, on_report=observe), reports


def started(reports: Sequence[CycleReport], action: str, subject: str) -> list[str]:
    return [
        s.arm for r in reports for s in r.started if s.action == action and s.subject == subject
    ]


def all_used(executive: Executive) -> bool:
    return {f"{t}.used" for t in TOPPINGS} <= executive.facts()


@pytest.mark.parametrize("seed", range(3))
def test_a_bottle_moved_during_its_reach_is_re_targeted_and_the_pizza_done(seed: int) -> None:
    executive, run, reports = faulty_run([object_moved("tomato", 0.5, (0.5, 0.22, 0.75))], seed)
    assert run.verdict is Verdict.DONE, run
    assert all_used(executive)
    assert any("re-targeted to tomato" in r for r in run.recoveries)
    assert not any(r.failed for r in reports)  # recovered online, not by failing and retrying
    assert len(started(reports, "take", "tomato")) == 1


@pytest.mark.parametrize("arms", [None, ("left",), ("right",)])
def test_a_bottle_dropped_in_transit_is_taken_again_from_where_it_fell(
    arms: tuple[str, ...] | None,
) -> None:
    _, _, nominal = faulty_run([], 0, arms)
    pour_s = next(r.time_s for r in nominal for s in r.started if s.task.endswith("pour,tomato)"))
    executive, run, reports = faulty_run([object_dropped("tomato", pour_s + 0.5)], 0, arms)
    assert run.verdict is Verdict.DONE, run
    assert all_used(executive)
    assert len(started(reports, "take", "tomato")) == 2
    assert [task for _, task, _ in executive.alive.restarted] == [
        "add(left,tomato)" if arms != ("right",) else "add(right,tomato)"
    ]
    assert any("was lost" in r for r in run.recoveries)


def test_a_drop_while_the_pour_waits_for_the_pizza_restarts_the_topping_too() -> None:
    for seed in range(10):
        world = SymbolicWorld(SCENE, seed)
        executive = Executive(PIZZA, world)
        waiting: list[str] = []
        while executive.outcome.value == "running" and not waiting:
            executive.cycle()
            idle = set(executive.arms) - set(executive.running())
            waiting = [f for f in world.facts() if f.endswith(".taken") and f.split(".")[0] in idle]
            world.advance(None)
        if not waiting:
            continue  # in this seed no bottle waits in a hand: nothing to test
        arm = waiting[0].split(".")[0]
        world.set_fact(waiting[0], False)  # slips while the hand waits for the pizza
        world.set_fact(f"{arm}.hand.free", True)
        result = run_until_done(executive, on_report=functools.partial(check_cycle, executive))
        assert result.status is RunStatus.DONE
        assert [what for _, _, what in executive.alive.restarted] == [
            f"{waiting[0]} (made by subtask({arm},take,{waiting[0].split('.')[1]})) was lost"
        ]
        return
    pytest.fail("no seed of 10 has a bottle waiting in a hand")


def test_restarts_are_bounded_then_the_topping_is_reported_with_its_reason() -> None:
    drops = [object_dropped("tomato", 3.0 + 0.01 * k) for k in range(12)]
    executive, run, _ = faulty_run(drops, 0, ("left",), max_restarts=1)
    assert run.verdict is Verdict.FAILED
    assert len(executive.alive.restarted) == 1
    assert any("add(left,tomato) failed" in r for r in run.reasons), run.reasons
    assert "oil.used" in executive.facts()  # the rest went on


def test_a_normal_run_never_restarts_although_placing_undoes_the_take() -> None:
    for seed in range(5):
        executive, run, _ = faulty_run([], seed)
        assert run.verdict is Verdict.DONE
        assert executive.alive.restarted == []


@pytest.mark.parametrize("seed", range(3))
def test_a_disabled_arm_leaves_the_rest_to_the_other_arm(seed: int) -> None:
    executive, run, reports = faulty_run([arm_disabled("left", 0.5)], seed)
    assert run.verdict is Verdict.DONE, run
    assert all_used(executive)
    after = [s.arm for r in reports if r.time_s > 0.5 for s in r.started]
    assert set(after) <= {"left", "right"} and "right" in after
    failed_left = [task for r in reports for _, task, why in r.failed if "left arm disabled" in why]
    assert failed_left  # each left instance failed with the reason, and the right took over


def test_an_arm_disabled_while_holding_a_bottle_is_reported_not_hung() -> None:
    executive, run, _ = faulty_run([arm_disabled("left", 3.0)], 0)
    assert run.verdict is Verdict.FAILED
    assert any("left arm disabled at 3.00 s" in r for r in run.reasons)
    assert any("tomato is in the left hand" in r for r in run.reasons), run.reasons
    assert "oil.used" in executive.facts()


def test_an_unreachable_bottle_fails_its_topping_and_the_rest_goes_on() -> None:
    executive, run, reports = faulty_run([unreachable("tomato")], 0)
    assert run.verdict is Verdict.FAILED
    assert "oil.used" in executive.facts()
    assert "tomato.used" not in executive.facts()
    assert any("cannot reach tomato" in r and "every alternative failed" in r for r in run.reasons)
    assert any(r.startswith("add(") and "cheese) waits for tomato.used" in r for r in run.reasons)
    assert set(started(reports, "take", "tomato")) == {"left", "right"}  # both arms tried


def test_a_removed_bottle_makes_its_tasks_impossible_and_the_rest_goes_on() -> None:
    executive, run, _ = faulty_run([object_removed("oil", 0.5)], 0)
    assert run.verdict is Verdict.FAILED
    assert {"tomato.used", "cheese.used"} <= executive.facts()
    assert any("oil was removed from the scene at 0.50 s" in r for r in run.reasons)
    assert any("basil) waits for" in r for r in run.reasons)


def test_without_keep_going_the_first_impossible_part_fails_the_run() -> None:
    world = FaultInjector(SymbolicWorld(SCENE, 0), [unreachable("oil")])
    executive = Executive(PIZZA, world)
    result = run_until_done(executive)
    assert result.status is RunStatus.FAILED
    assert "cannot reach oil" in result.reason

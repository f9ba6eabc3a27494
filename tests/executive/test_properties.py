"""Properties over random solvable task hierarchies and world event streams (sas.testing)."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from sas.executive import RunStatus
from sas.executive.report import CycleReport
from sas.testing import (
    GeneratedTask,
    arm_choices,
    generated_tasks,
    run_checked,
    world_events,
)
from sas.trace.format import cycle_line

seeds = st.integers(0, 2**16)


@given(generated_tasks(), seeds, arm_choices())
def test_solvable_tasks_complete_with_one_arm_and_with_two(
    task: GeneratedTask, seed: int, arms: tuple[str, ...]
) -> None:
    started: set[str] = set()
    result = run_checked(
        task, seed, arms, on_report=lambda r: started.update(s.arm for s in r.started)
    )
    assert result.status is RunStatus.DONE, result
    assert started <= set(arms)
    assert result.cycles <= 4 * task.plan.leaves * len(arms) + 4


@given(st.data(), generated_tasks(allow_carry=False), seeds)
def test_two_arms_survive_moved_objects_and_one_broken_arm(
    data: st.DataObject, task: GeneratedTask, seed: int
) -> None:
    events = data.draw(world_events(task.plan.objects))
    result = run_checked(task, seed, None, events)
    assert result.status is RunStatus.DONE, (result, events)


@given(st.data(), generated_tasks(), seeds, arm_choices())
def test_single_arm_runs_survive_moved_objects(
    data: st.DataObject, task: GeneratedTask, seed: int, arms: tuple[str, ...]
) -> None:
    events = data.draw(world_events(task.plan.objects, arms, allow_disable=False))
    assert run_checked(task, seed, arms, events).status is RunStatus.DONE


@settings(max_examples=200)
@given(generated_tasks(), seeds)
def test_same_seed_same_trace(task: GeneratedTask, seed: int) -> None:
    def lines() -> list[dict[str, object]]:
        collected: list[dict[str, object]] = []

        def keep(report: CycleReport) -> None:
            collected.append(cycle_line(report))

        run_checked(task, seed, on_report=keep)
        return collected

    assert lines() == lines()

"""Property-test a task with :mod:`sas.testing`: every seed, every arm choice, every cycle.

Two properties, written as Hypothesis tests you could paste into your own ``tests/``:

1. *your own task* (here the shipped pizza): for any seed (object layout) and any choice of
   arms, the run finishes, and after every cycle the executive's invariants hold (the WM is a
   tree, no resource is held twice, nothing retires with a false postcondition, behaviours only
   start on allowed arms: :func:`sas.testing.check_cycle`);
2. *generated tasks*: random solvable hierarchies (:func:`sas.testing.generated_tasks`) with
   random world events (objects moved while the robot works) still finish with every invariant
   holding (:func:`sas.testing.run_checked`).

``python examples/property_test_task.py`` tries 200 cases of each; ``--fast`` tries 20.
"""

from __future__ import annotations

import argparse
import sys

from hypothesis import given, settings
from hypothesis import strategies as st

from sas.executive import Executive, ExecutiveConfig, RunStatus, run_until_done
from sas.ltm import load_ltm
from sas.resources import shipped_ltm
from sas.scene import load_scene
from sas.testing import (
    GeneratedTask,
    WorldEvent,
    arm_choices,
    check_cycle,
    generated_tasks,
    run_checked,
    world_events,
)
from sas.world.symbolic import SymbolicWorld

PIZZA = load_ltm(shipped_ltm("pizza.schema"))
PIZZA_SCENE = load_scene(shipped_ltm("pizza.scene.toml"))


def pizza_always_finishes(seed: int, arms: tuple[str, ...]) -> None:
    """Property 1 for one case: the pizza finishes and every cycle keeps the invariants."""
    executive = Executive(PIZZA, SymbolicWorld(PIZZA_SCENE, seed, arms), ExecutiveConfig(arms=arms))
    result = run_until_done(executive, on_report=lambda report: check_cycle(executive, report))
    assert result.status is RunStatus.DONE, f"seed {seed}, arms {arms}: {result}"


@st.composite
def tasks_with_events(draw: st.DrawFn) -> tuple[GeneratedTask, tuple[WorldEvent, ...]]:
    task = draw(generated_tasks(max_objects=3, max_steps=6))
    objects = task.plan.objects
    return task, draw(world_events(objects, allow_disable=False))


def generated_tasks_finish(case: tuple[GeneratedTask, tuple[WorldEvent, ...]], seed: int) -> None:
    """Property 2 for one case: a generated task finishes despite objects being moved."""
    task, events = case
    result = run_checked(task, seed, events=events)
    assert result.status is RunStatus.DONE, f"{task.task}: {result}\n{task.ltm_text}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--fast", action="store_true", help="20 cases per property, not 200")
    args = parser.parse_args(argv)
    cases = 20 if args.fast else 200
    run = settings(max_examples=cases, deadline=None, database=None)

    run(given(st.integers(0, 2**16), arm_choices())(pizza_always_finishes))()
    print(f"pizza: {cases} seeds and arm choices finished with every invariant holding")
    run(given(tasks_with_events(), st.integers(0, 2**16))(generated_tasks_finish))()
    print(f"generated tasks: {cases} random hierarchies with moved objects finished")
    return 0


if __name__ == "__main__":
    sys.exit(main())

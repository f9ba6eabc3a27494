"""Public Hypothesis strategies and invariant checks for property-testing task hierarchies.

Needs Hypothesis (``pip install 'sas[test]'``). See :mod:`sas.testing.strategies` and
:mod:`sas.testing.invariants`.
"""

try:
    import hypothesis  # noqa: F401  (the strategies below are built on it)
except ImportError as missing:
    raise ImportError(
        "sas.testing needs Hypothesis, which the 'test' extra installs: pip install 'sas[test]'",
        name="hypothesis",
    ) from missing

from sas.testing.events import DisableArm, FailBehaviour, MoveObject, WorldEvent, apply_event
from sas.testing.generated import GeneratedTask, ReachPlan, StepPlan, TaskPlan, build_task
from sas.testing.invariants import (
    InvariantViolation,
    check_arms,
    check_cycle,
    check_resources,
    check_retirements,
    check_tree,
    run_checked,
)
from sas.testing.strategies import (
    arm_choices,
    generated_tasks,
    reach_plans,
    task_plans,
    world_events,
)

__all__ = [
    "DisableArm",
    "FailBehaviour",
    "GeneratedTask",
    "InvariantViolation",
    "MoveObject",
    "ReachPlan",
    "StepPlan",
    "TaskPlan",
    "WorldEvent",
    "apply_event",
    "arm_choices",
    "build_task",
    "check_arms",
    "check_cycle",
    "check_resources",
    "check_retirements",
    "check_tree",
    "generated_tasks",
    "reach_plans",
    "run_checked",
    "task_plans",
    "world_events",
]

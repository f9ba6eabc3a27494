"""A run that always ends: done, or failed with reasons, or stopped by a watchdog.

:func:`supervise` cycles an executive and advances its world like
:func:`~sas.executive.run.run_until_done`, and adds what a run under faults needs:

* online re-targeting after every cycle (:class:`~sas.faults.recovery.Retargeter`);
* a stall (no behaviour runs and none can start: at once when jumping between events, after
  ``idle_limit_s`` of world time when stepping) ends the run FAILED with every reason found: the
  parts that failed (with ``keep_going`` the executive lists them) and why each part still open
  waits (its releaser, or the resource a rival or a hand holds);
* a :class:`Watchdog` on cycles and world time: a run that reaches either limit is HUNG, so
  "never hangs" is a measured property, not a hope.
"""

from __future__ import annotations

import enum
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from sas.executive.executive import Executive
from sas.executive.report import CycleReport
from sas.executive.run import RunResult, RunStatus
from sas.faults.recovery import Retargeter
from sas.language.ast import And, Condition
from sas.language.printer import condition_str
from sas.wm.alive import RunOutcome
from sas.wm.conditions import holds
from sas.wm.node import NodeKind, NodeState


class Verdict(enum.Enum):
    """How a supervised run ended."""

    DONE = "done"
    FAILED = "failed"
    HUNG = "hung"


@dataclass(frozen=True)
class Watchdog:
    """Limits after which a run counts as hung: cycles, world time (s); and the idle stretch
    (world time without a running behaviour, s) after which a stepped run counts as stalled."""

    max_cycles: int = 200_000
    max_world_time_s: float = 3_600.0
    idle_limit_s: float = 5.0

    def __post_init__(self) -> None:
        if self.max_cycles < 1 or self.max_world_time_s <= 0 or self.idle_limit_s <= 0:
            raise ValueError(f"watchdog limits must be positive: {self}")


@dataclass(frozen=True)
class SupervisedRun:
    """The end of a supervised run.

    ``reasons``: why it failed or hung (empty when done); ``recoveries``: what the executive did
    to get past faults (re-targeted reaches, restarted tasks, failed instances another arm took
    over), in order.
    """

    verdict: Verdict
    cycles: int
    time_s: float
    reasons: tuple[str, ...] = ()
    recoveries: tuple[str, ...] = ()


def supervise(
    executive: Executive,
    dt_s: float | None = None,
    watchdog: Watchdog | None = None,
    on_report: Callable[[CycleReport], None] | None = None,
) -> SupervisedRun:
    """Run ``executive`` on its world to the end (see the module docstring).

    ``dt_s`` ``None`` jumps the world from event to event (symbolic world); a number steps it by
    that many seconds per cycle (``executive.config.period_s`` for a physical world).
    """
    limits = watchdog or Watchdog()
    world = executive.world
    retargeter = Retargeter(executive)
    recoveries: list[str] = []
    waits: dict[int, str] = {}
    idle_since: float | None = None
    time_s = world.time_s()
    while True:
        report = executive.cycle()
        time_s = report.time_s
        if on_report is not None:
            on_report(report)
        recoveries += [f"{time_s:.2f} s: {task} failed ({why})" for _, task, why in report.failed]
        for decision in report.decisions:
            if decision.won:
                waits.pop(decision.node_id, None)
            else:
                waits[decision.node_id] = decision.reason
        retargeter.after(report)
        if executive.outcome is RunOutcome.DONE:
            return SupervisedRun(
                Verdict.DONE,
                executive.cycles,
                time_s,
                (),
                _recoveries(executive, retargeter, recoveries),
            )
        if executive.outcome is RunOutcome.FAILED:
            reasons = tuple(f"{task}: {why}" for _, task, why in report.failed[-1:])
            return SupervisedRun(
                Verdict.FAILED,
                executive.cycles,
                time_s,
                reasons or ("the task failed",),
                _recoveries(executive, retargeter, recoveries),
            )
        if executive.running():
            idle_since = None
        else:
            idle_since = time_s if idle_since is None else idle_since
            if dt_s is None or time_s - idle_since >= limits.idle_limit_s:
                return SupervisedRun(
                    Verdict.FAILED,
                    executive.cycles,
                    time_s,
                    stall_reasons(executive, waits),
                    _recoveries(executive, retargeter, recoveries),
                )
        if executive.cycles >= limits.max_cycles:
            return _hung(executive, time_s, f"watchdog: {limits.max_cycles} cycles", retargeter)
        if time_s >= limits.max_world_time_s:
            why = f"watchdog: {limits.max_world_time_s:g} s of world time"
            return _hung(executive, time_s, why, retargeter)
        world.advance(dt_s)


def stall_reasons(executive: Executive, waits: Mapping[int, str]) -> tuple[str, ...]:
    """Why a stalled run cannot go on: the parts that failed, then each open part's wait
    (``waits``: node id -> the reason of its last losing contention decision)."""
    wm = executive.wm
    failures, reasons = [], []
    for node in wm.records():
        parent = wm[node.parent] if node.parent is not None else None
        if node.state is NodeState.FAILED and (
            parent is None or parent.state is not NodeState.FAILED
        ):
            failures.append(f"{node.task} failed: {node.failure}")
        if node.kind is NodeKind.ROOT or node.state in (NodeState.DONE, NodeState.FAILED):
            continue
        parent_open = (
            parent is None
            or parent.kind is NodeKind.ROOT
            or parent.state
            in (
                NodeState.ENABLED,
                NodeState.RUNNING,
            )
        )
        if not parent_open:
            continue
        if node.state is NodeState.ALLOCATED and not node.releaser_holds:
            reasons.append(f"{node.task} waits for {condition_str(node.releaser)}")
        elif node.state is NodeState.ENABLED and node.kind is NodeKind.BEHAVIOUR:
            reasons.append(waits.get(node.id, f"{node.task} is enabled but cannot start"))
        elif node.kind is NodeKind.TASK and node.expanded and not node.children:
            unmet = _unmet(node.postcondition, executive)
            reasons.append(f"{node.task}: every part is done but not {unmet}")
    return tuple(failures + reasons) or ("no behaviour can start and nothing failed",)


def _unmet(condition: Condition | None, executive: Executive) -> str:
    """The conjuncts of ``condition`` that do not hold now, as text."""
    if condition is None:
        return "its postcondition"
    parts = condition.operands if isinstance(condition, And) else (condition,)
    alive = executive.alive
    false = [p for p in parts if not holds(p, alive.facts, alive.retired)]
    return " & ".join(condition_str(p) for p in false) or condition_str(condition)


def _recoveries(
    executive: Executive, retargeter: Retargeter, failures: list[str]
) -> tuple[str, ...]:
    retargets = [
        f"{t:.2f} s: {arm} re-targeted to {target}" for t, arm, target in retargeter.retargets
    ]
    restarts = [f"{task} restarted: {what}" for _, task, what in executive.alive.restarted]
    return tuple(retargets + restarts + failures)


def _hung(executive: Executive, time_s: float, why: str, retargeter: Retargeter) -> SupervisedRun:
    return SupervisedRun(
        Verdict.HUNG, executive.cycles, time_s, (why,), _recoveries(executive, retargeter, [])
    )


def run_supervised(
    executive: Executive,
    dt_s: float | None = None,
    max_cycles: int = 1_000_000,
    on_report: Callable[[CycleReport], None] | None = None,
    idle_limit_s: float = 5.0,
) -> RunResult:
    """:func:`supervise` with the signature and result of
    :func:`~sas.executive.run.run_until_done`, for ``sas run --fault``: a hung run is a
    CYCLE_LIMIT, the reasons are joined into one."""
    watchdog = Watchdog(max_cycles=max_cycles, idle_limit_s=idle_limit_s)
    run = supervise(executive, dt_s, watchdog, on_report)
    status = {
        Verdict.DONE: RunStatus.DONE,
        Verdict.FAILED: RunStatus.FAILED,
        Verdict.HUNG: RunStatus.CYCLE_LIMIT,
    }[run.verdict]
    return RunResult(status, run.cycles, run.time_s, "; ".join(run.reasons))

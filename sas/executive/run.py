"""Running the executive to completion on a world, streaming every cycle's report."""

from __future__ import annotations

import enum
from collections.abc import Callable
from dataclasses import dataclass

from sas.executive.executive import Executive
from sas.executive.report import CycleReport
from sas.wm.alive import RunOutcome
from sas.wm.node import NodeState


class RunStatus(enum.Enum):
    """How a run ended."""

    DONE = "done"
    FAILED = "failed"
    STUCK = "stuck"
    CYCLE_LIMIT = "cycle limit"


@dataclass(frozen=True)
class RunResult:
    """The end of a run: status, cycles run, world time (s) and why, when it did not finish."""

    status: RunStatus
    cycles: int
    time_s: float
    reason: str = ""


def run_until_done(
    executive: Executive,
    dt_s: float | None = None,
    max_cycles: int = 1_000_000,
    on_report: Callable[[CycleReport], None] | None = None,
    idle_limit_s: float = 5.0,
) -> RunResult:
    """Cycle and advance the executive's world until the root task retires or fails.

    ``dt_s`` ``None`` jumps the world from event to event (symbolic world); a number steps it by
    that many seconds per cycle (``executive.config.period_s`` for a physical world). A run is
    STUCK when no behaviour runs and none can start: at once when jumping between events, or
    after ``idle_limit_s`` of world time without a running behaviour when stepping.
    """
    world = executive.world
    idle_since: float | None = None
    report: CycleReport | None = None
    while executive.cycles < max_cycles:
        report = executive.cycle()
        if on_report is not None:
            on_report(report)
        if executive.outcome is RunOutcome.DONE:
            return RunResult(RunStatus.DONE, executive.cycles, report.time_s)
        if executive.outcome is RunOutcome.FAILED:
            reason = report.failed[-1][2] if report.failed else "the task failed"
            return RunResult(RunStatus.FAILED, executive.cycles, report.time_s, reason)
        if executive.running():
            idle_since = None
        else:
            idle_since = report.time_s if idle_since is None else idle_since
            if dt_s is None or report.time_s - idle_since >= idle_limit_s:
                return RunResult(RunStatus.STUCK, executive.cycles, report.time_s, _why(executive))
        world.advance(dt_s)
    time_s = report.time_s if report is not None else world.time_s()
    return RunResult(RunStatus.CYCLE_LIMIT, executive.cycles, time_s, f"{max_cycles} cycles")


def _why(executive: Executive) -> str:
    enabled = [r.task for r in executive.wm.records() if r.state is NodeState.ENABLED]
    if enabled:
        return "no behaviour can start; enabled: " + ", ".join(enabled)
    return "no behaviour is enabled and the task is not done"

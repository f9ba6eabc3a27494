"""The supervised run always ends: done, failed with reasons, or hung by its watchdog."""

from __future__ import annotations

import pytest

from sas.executive import Executive, ExecutiveConfig
from sas.faults import FaultInjector, Verdict, Watchdog, arm_disabled, supervise
from sas.world.symbolic import SymbolicWorld
from tests.faults.conftest import PIZZA, SCENE


def test_a_clean_run_is_done_with_nothing_to_recover() -> None:
    run = supervise(Executive(PIZZA, SymbolicWorld(SCENE, 1)))
    assert run.verdict is Verdict.DONE
    assert run.reasons == () and run.recoveries == ()
    assert run.cycles > 5 and run.time_s > 0


def test_the_cycle_watchdog_stops_a_run_and_calls_it_hung() -> None:
    run = supervise(Executive(PIZZA, SymbolicWorld(SCENE, 1)), watchdog=Watchdog(max_cycles=3))
    assert run.verdict is Verdict.HUNG
    assert run.cycles == 3
    assert run.reasons == ("watchdog: 3 cycles",)


def test_the_world_time_watchdog_stops_a_stepped_run() -> None:
    executive = Executive(PIZZA, SymbolicWorld(SCENE, 1))
    run = supervise(executive, 0.5, Watchdog(max_world_time_s=4.0))
    assert run.verdict is Verdict.HUNG
    assert run.time_s == pytest.approx(4.0)
    assert "4 s of world time" in run.reasons[0]


def test_a_stepped_run_that_stalls_is_failed_with_reasons_after_the_idle_limit() -> None:
    world = FaultInjector(SymbolicWorld(SCENE, 0), [arm_disabled("left", 0.0)])
    executive = Executive(PIZZA, world, ExecutiveConfig(arms=("left",), keep_going=True))
    run = supervise(executive, 0.25, Watchdog(idle_limit_s=2.0))
    assert run.verdict is Verdict.FAILED
    assert 2.0 <= run.time_s <= 3.0
    assert any("left arm disabled" in r for r in run.reasons)
    assert any("waits for" in r for r in run.reasons)


def test_watchdog_limits_must_be_positive() -> None:
    with pytest.raises(ValueError, match="positive"):
        Watchdog(max_cycles=0)

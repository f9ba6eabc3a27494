"""The cycle's shortcuts change nothing: contention is skipped while nothing it reads changed
since it last found no free candidate, and σ, λ, e are worked out only when read; the run and
its WM are the same as with contention every cycle and attention worked out at once."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.contention.decision import Decision
from sas.executive import Executive, ExecutiveConfig, RunStatus, run_until_done
from sas.executive.report import CycleReport, Ended
from sas.ltm import load_ltm, ltm_from_text
from sas.resources import shipped_ltm
from sas.scene import load_scene
from sas.testing import GeneratedTask, WorldEvent, apply_event, generated_tasks, world_events
from sas.trace.format import cycle_line
from sas.world.protocol import BehaviourSpec
from sas.world.symbolic import SymbolicWorld

from .scripted import ScriptedWorld

#: What contention returns: decisions, behaviours started, behaviours preempted.
Contended = tuple[list[Decision], list[BehaviourSpec], list[Ended]]


class Counted(Executive):
    """Counts the cycles that contend and those whose contention looked at the arms."""

    contended = 0
    looked = 0

    def _contend(self) -> Contended:
        self.contended += 1
        return super()._contend()

    def _arm_waits(self, blocker: np.ndarray) -> list[Decision]:
        self.looked += 1
        return super()._arm_waits(blocker)


class EveryCycle(Executive):
    """Contention in full every cycle: what it found last is forgotten before each; and
    attention worked out as soon as it is due, not when read."""

    def _contend(self) -> Contended:
        self._idle_for = None
        return super()._contend()

    def _attend(self) -> None:
        super()._attend()
        self.wm.table.emphasis  # noqa: B018 (reading it works it out)


def _run(
    kind: type[Executive],
    task: GeneratedTask,
    seed: int,
    events: Sequence[WorldEvent],
    preemption: bool,
    every: int = 1,
) -> tuple[Executive, list[tuple[dict[str, object], object]]]:
    """The run's cycle lines, and its WM after every ``every``-th cycle (None between: a WM not
    read for cycles on end must still show the attention of its last cycle)."""
    ltm = ltm_from_text(task.ltm_text, "<generated>")
    world = SymbolicWorld(task.scene, seed)
    executive = kind(ltm, world, ExecutiveConfig(preemption=preemption), task.task)
    pending = list(events)
    seen: list[tuple[dict[str, object], object]] = []

    def keep(report: CycleReport) -> None:
        read = report.cycle % every == 0
        seen.append((cycle_line(report), executive.wm.snapshot() if read else None))
        while pending and pending[0].time_s <= world.time_s():
            apply_event(world, pending.pop(0))

    # stepped, not jumping from event to event: hands move in the cycles between endings
    run_until_done(executive, dt_s=0.25, max_cycles=1_500, on_report=keep)
    return executive, seen


@settings(max_examples=40)
@given(st.data(), generated_tasks(), st.integers(0, 2**16), st.booleans(), st.integers(1, 5))
def test_skipped_contention_runs_as_contention_every_cycle(
    data: st.DataObject, task: GeneratedTask, seed: int, preemption: bool, every: int
) -> None:
    events = data.draw(world_events(task.plan.objects))
    _, fast = _run(Counted, task, seed, events, preemption, every)
    _, full = _run(EveryCycle, task, seed, events, preemption)
    assert len(fast) == len(full)
    for cycle, ((line, wm), (full_line, full_wm)) in enumerate(zip(fast, full, strict=True)):
        assert line == full_line, f"cycle {cycle} differs"
        assert wm is None or wm == full_wm, f"the WM after cycle {cycle} differs"


def test_contention_is_skipped_while_hands_move_and_nothing_else_changes() -> None:
    world = SymbolicWorld(load_scene(shipped_ltm("pizza.scene.toml")), 0)
    executive = Counted(load_ltm(shipped_ltm("pizza.schema")), world)
    result = run_until_done(executive, dt_s=0.1, max_cycles=5_000)
    assert result.status is RunStatus.DONE
    assert executive.contended > 100  # the hands moved in most cycles
    assert executive.looked < executive.contended / 2, (executive.looked, executive.contended)


RELEASED_LATER = """
arms left, right.
objects cup, box.
schema(job, <(work(left,cup), true), (work(right,box), box.ready)>, cup.finished & box.finished).
schema(work(A,O), <>, O.finished).
"""


def test_a_behaviour_released_while_the_arms_stay_as_they_were_still_starts() -> None:
    """Only the releaser changes: no arm is taken or freed, no slot changes hands."""
    world = ScriptedWorld(("left", "right"))
    executive = Counted(ltm_from_text(RELEASED_LATER, "test.schema"), world)
    assert [s.task for s in executive.cycle().started] == ["work(left,cup)"]
    for x in (0.1, 0.2):
        world.move("left", (x, 0.0, 0.0))
        assert not executive.cycle().started
    looked = executive.looked
    world.move("left", (0.3, 0.0, 0.0))
    world.set(add={"box.ready"})
    assert [s.task for s in executive.cycle().started] == ["work(right,box)"]
    assert executive.looked == looked + 1


def test_deferred_attention_is_that_of_the_cycle_that_deferred_it() -> None:
    """Changing ε, μ or a hand after the cycle (as the next one does, before it attends again)
    leaves what the cycle's attention reads as when it was worked out at once."""
    tables = []
    for kind in (Counted, EveryCycle):
        world = ScriptedWorld(("left", "right"), positions={"cup": (0.3, 0.1, 0.0)})
        executive = kind(ltm_from_text(RELEASED_LATER, "test.schema"), world)
        assert [s.task for s in executive.cycle().started] == ["work(left,cup)"]
        world.move("left", (0.1, 0.0, 0.0))
        executive.cycle()
        table = executive.wm.table
        table.running[:] = ~table.running
        table.magnitude[:] *= 2.0
        executive._seen["left"] = np.ones(3)  # as a later read would
        tables.append(table)
    lazy, eager = tables
    end = lazy.end
    assert end == eager.end == 2
    assert lazy.stimulus[0] != 1.0  # the left hand is off its cup
    for column in ("stimulus", "period_s", "emphasis"):
        assert getattr(lazy, column)[:end].tolist() == getattr(eager, column)[:end].tolist()


IN_THE_OTHER_HAND = """
arms left, right.
objects cup.
schema(job, <(work(right,cup), true)>, cup.finished).
schema(work(A,O), <>, O.finished).
"""


def test_a_behaviour_waiting_for_an_object_in_the_other_hand_is_not_decided_again() -> None:
    """Its arm is free, so it is a free candidate; while only the hands move it would wait
    for the same hand again, so contention does not look; once the hand lets go it starts."""
    world = ScriptedWorld(("left", "right"), facts={"left.cup.taken"})
    executive = Counted(ltm_from_text(IN_THE_OTHER_HAND, "test.schema"), world)
    first = executive.cycle()
    assert [d.reason for d in first.decisions] == [
        "right: work(right,cup) waits: cup is in the left hand"
    ]
    looked = executive.looked
    for x in (0.1, 0.2, 0.3):
        world.move("left", (x, 0.0, 0.0))
        world.move("right", (0.0, x, 0.0))
        report = executive.cycle()
        assert not report.decisions and not report.started
    assert executive.looked == looked
    world.set(remove={"left.cup.taken"})
    assert [s.task for s in executive.cycle().started] == ["work(right,cup)"]
    assert executive.looked == looked + 1

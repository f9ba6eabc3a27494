"""Preemption: off by default; when configured, a much stronger behaviour displaces another."""

from __future__ import annotations

from sas.contention.preemption import preemptions
from sas.contention.resources import Holder, HoldKind, Resource
from sas.contention.winner import Candidate
from sas.executive import Executive, ExecutiveConfig
from sas.ltm import ltm_from_text
from sas.testing import check_cycle

from .scripted import ScriptedWorld

TWO_LEAVES = """
arms left.
objects cup, jar.
schema(job, <(subtask(left,wipe,cup), true), (subtask(left,wipe,jar), true)>,
       cup.clean & jar.clean).
schema(subtask(A,wipe,O), <>, O.clean).
"""


def setup(preemption: bool) -> tuple[Executive, ScriptedWorld]:
    world = ScriptedWorld(("left",))
    config = ExecutiveConfig(preemption=preemption)
    ex = Executive(ltm_from_text(TWO_LEAVES, "t.schema"), world, config)
    ex.cycle()
    assert [s.task for s in world.started] == ["subtask(left,wipe,cup)"]
    ex.raise_magnitude("subtask(left,wipe,jar)", 100.0)
    return ex, world


def test_without_preemption_the_running_behaviour_keeps_its_arm() -> None:
    ex, world = setup(False)
    report = ex.cycle()
    assert not report.started and not world.stopped


def test_with_preemption_a_cued_behaviour_takes_the_arm() -> None:
    ex, world = setup(True)
    report = ex.cycle()
    check_cycle(ex, report)
    assert world.stopped == ["left"]
    assert [s.task for s in report.started] == ["subtask(left,wipe,jar)"]
    assert [e.reason for e in report.stopped] == ["preempted"]
    assert "preempted left: subtask(left,wipe,cup)" in report.decisions[-1].reason
    world.finish("left", add={"jar.clean"})
    report = ex.cycle()
    assert [s.task for s in report.started] == ["subtask(left,wipe,cup)"], "it competes again"


def candidate(node: int, e: float, objects: tuple[str, ...] = ()) -> Candidate:
    resources = (Resource.arm("left"), *(Resource.object(o) for o in objects))
    return Candidate(node, f"t{node}", "left", resources, e, (0, f"t{node}", node))


def test_margin_hands_and_this_cycle_s_winners_are_respected() -> None:
    running = Holder(HoldKind.RUNNING, "left", 9, "t9")
    held = {Resource.arm("left"): running}
    assert preemptions([candidate(1, 2.9)], held, {9: 1.0}, set(), 3.0) == []
    chosen = preemptions([candidate(1, 3.1)], held, {9: 1.0}, set(), 3.0)
    assert [(p.candidate.node_id, p.victims) for p in chosen] == [(1, (9,))]
    in_hand = {**held, Resource.object("cup"): Holder(HoldKind.HAND, "right")}
    assert preemptions([candidate(1, 50.0, ("cup",))], in_hand, {9: 1.0}, set(), 2.0) == []
    granted = {Resource.object("cup")}
    assert preemptions([candidate(1, 50.0, ("cup",))], held, {9: 1.0}, granted, 2.0) == []

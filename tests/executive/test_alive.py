"""alive: lazy allocation, alternatives, instance commitment, retirement, failure."""

from __future__ import annotations

from sas.executive import Executive
from sas.ltm import ltm_from_text
from sas.testing import check_cycle
from sas.wm import NodeKind, NodeState

from .scripted import ScriptedWorld

TWO_STEPS = """
arms left, right.
objects cup, box.
schema(job, <(fill(A,cup), true)>, cup.full & box.closed).
schema(fill(A,O), <(subtask(A,take,O), A.hand.free), (subtask(A,pour,O), A.O.taken)>, O.full).
schema(subtask(A,take,O), <>, A.O.taken).
schema(subtask(A,pour,O), <>, O.full, uses(box)).
"""


def executive(text: str, world: ScriptedWorld, task: str | None = None) -> Executive:
    return Executive(ltm_from_text(text, "test.schema"), world, task=task)


def tasks(ex: Executive) -> dict[str, NodeState]:
    return {r.task: r.state for r in ex.wm.records()}


def test_unbound_arm_gives_one_instance_per_arm_under_a_group() -> None:
    world = ScriptedWorld(("left", "right"), {"left.hand.free", "right.hand.free"})
    ex = executive(TWO_STEPS, world)
    report = ex.cycle()
    check_cycle(ex, report)
    groups = [r for r in ex.wm.records() if r.kind is NodeKind.GROUP]
    assert len(groups) == 1
    members = [ex.wm[c].task for c in groups[0].children]
    assert members == ["fill(left,cup)", "fill(right,cup)"]
    assert len(report.started) == 1, "only one instance of an open choice may start"
    assert report.started[0].arm == "left", "a tie goes to the first declared arm"


def test_lazy_allocation_and_commitment() -> None:
    world = ScriptedWorld(("left", "right"), {"left.hand.free", "right.hand.free"})
    ex = executive(TWO_STEPS, world)
    ex.cycle()
    states = tasks(ex)
    assert states["subtask(left,take,cup)"] is NodeState.RUNNING
    assert states["fill(right,cup)"] is NodeState.ALLOCATED, "committed: the sibling waits"
    assert states["subtask(right,take,cup)"] is NodeState.ALLOCATED, "nor do its behaviours"
    world.finish("left", add={"left.cup.taken"}, remove={"left.hand.free"})
    report = ex.cycle()
    check_cycle(ex, report)
    assert [s.task for s in report.started] == ["subtask(left,pour,cup)"]
    assert world.started[-1].objects == ("cup", "box")
    assert world.started[-1].target == "box"
    assert world.started[-1].action == "pour"


def test_failure_of_the_committed_instance_frees_the_sibling() -> None:
    world = ScriptedWorld(("left", "right"), {"left.hand.free", "right.hand.free"})
    ex = executive(TWO_STEPS, world)
    ex.cycle()
    world.finish("left", fail="left arm broke")
    report = ex.cycle()
    check_cycle(ex, report)
    failed = {task for _, task, _ in report.failed}
    assert {"subtask(left,take,cup)", "fill(left,cup)"} <= failed
    assert [s.task for s in report.started] == ["subtask(right,take,cup)"]
    assert tasks(ex)["fill(left,cup)"] is NodeState.FAILED


def test_retirement_deallocates_and_feeds_the_parent() -> None:
    world = ScriptedWorld(("left",), {"left.hand.free"})
    ex = executive(TWO_STEPS, world)
    ex.cycle()
    world.finish("left", add={"left.cup.taken"}, remove={"left.hand.free"})
    report = ex.cycle()
    retired = [r.task for r in report.retired]
    assert retired == ["subtask(left,take,cup)"]
    assert "subtask(left,take,cup)" not in tasks(ex)
    world.finish("left", add={"cup.full"})
    report = ex.cycle()
    assert [r.task for r in report.retired] == ["subtask(left,pour,cup)", "fill(left,cup)"]
    assert ex.outcome.value == "running", "job also needs box.closed"
    world.set(add={"box.closed"})
    report = ex.cycle()
    assert ex.outcome.value == "done"
    assert len(ex.wm) == 1


def test_a_running_behaviour_whose_subtree_retires_is_stopped() -> None:
    world = ScriptedWorld(("left",), {"left.hand.free"})
    ex = executive(TWO_STEPS, world)
    ex.cycle()
    world.set(add={"cup.full", "box.closed"})
    report = ex.cycle()
    assert world.stopped == ["left"]
    assert [s.task for s in report.stopped] == ["subtask(left,take,cup)"]
    assert ex.outcome.value == "done" and not ex.running()


def test_several_methods_are_alternatives() -> None:
    text = """
arms left.
objects cup.
schema(job, <(get(left,cup), true)>, left.cup.taken).
schema(get(A,cup), <(subtask(A,grab,cup), true)>, A.cup.taken).
schema(get(A,O), <(subtask(A,scoop,O), true)>, A.O.taken).
schema(subtask(A,grab,O), <>, A.O.taken).
schema(subtask(A,scoop,O), <>, A.O.taken).
"""
    world = ScriptedWorld(("left",))
    ex = executive(text, world)
    ex.cycle()
    group = next(r for r in ex.wm.records() if r.kind is NodeKind.GROUP)
    assert len(group.children) == 2
    assert world.started[0].action == "grab"
    world.finish("left", fail="slipped")
    ex.cycle()
    assert world.started[-1].action == "scoop"


def test_releaser_latches_once_engaged() -> None:
    world = ScriptedWorld(("left",), {"left.hand.free"})
    ex = executive(TWO_STEPS, world)
    ex.cycle()
    world.finish("left", add={"left.cup.taken"}, remove={"left.hand.free"})
    ex.cycle()
    fill = ex.wm[ex.wm.find("fill(left,cup)")[0]]
    assert fill.engaged and fill.state is NodeState.RUNNING


def test_unavailable_arm_fails_the_run() -> None:
    text = """
arms left, right.
objects cup.
schema(job, <(subtask(right,take,cup), true)>, right.cup.taken).
schema(subtask(A,take,O), <>, A.O.taken).
"""
    world = ScriptedWorld(("left",))
    ex = executive(text, world)
    report = ex.cycle()
    assert ex.outcome.value == "failed"
    assert any("right arm is not available" in reason for _, _, reason in report.failed)


def test_done_chaining() -> None:
    text = """
arms left.
objects cup.
schema(job, <(seg(left,1), true), (seg(left,2), done(seg(left,1)))>, cup.b).
schema(seg(A,1), <>, cup.a).
schema(seg(A,2), <>, cup.b).
"""
    world = ScriptedWorld(("left",))
    ex = executive(text, world)
    ex.cycle()
    assert [s.task for s in world.started] == ["seg(left,1)"]
    world.finish("left", add={"cup.a"})
    ex.cycle()
    assert [s.task for s in world.started] == ["seg(left,1)", "seg(left,2)"]


def test_ending_without_postcondition_retries_then_fails() -> None:
    world = ScriptedWorld(("left",), {"left.hand.free"})
    ex = executive(TWO_STEPS, world)
    ex.cycle()
    for _ in range(2):
        world.finish("left")
        report = ex.cycle()
        assert [s.task for s in report.started] == ["subtask(left,take,cup)"]
    world.finish("left")
    report = ex.cycle()
    assert ex.outcome.value == "failed"
    assert "ended 3 times without its postcondition left.cup.taken" in report.failed[0][2]

"""Promises of shared objects: kept between a step's segments, and decided by the look-ahead."""

from __future__ import annotations

from pathlib import Path

import pytest

from sas.executive import Executive, ExecutiveConfig, RunStatus, run_until_done
from sas.executive.lookahead import shared_objects
from sas.executive.report import CycleReport
from sas.ltm import load_ltm, ltm_from_text
from sas.resources import shipped_ltm
from sas.scene import load_scene
from sas.schedule.critical_path import ScheduleDegraded
from sas.testing import check_cycle
from sas.world.symbolic import SymbolicWorld
from sas.world.workable import workable_arms, workable_facts

from .scripted import ScriptedWorld

TWO_SEGMENT_POURS = """
arms left, right.
objects pizza, a, b.
schema(root, <(job(left,a), true), (job(right,b), true)>, a.used & b.used).
schema(job(A,O), <(pour(A,O), true)>, O.used).
schema(pour(A,O), <(tilt(A,O), true), (shake(A,O), done(tilt(A,O)))>, O.used, uses(pizza)).
schema(tilt(A,O), <>, A.O.tilted, uses(pizza)).
schema(shake(A,O), <>, O.used, uses(pizza)).
"""


def test_the_objects_in_uses_are_the_shared_ones() -> None:
    assert shared_objects(ltm_from_text(TWO_SEGMENT_POURS, "t.schema")) == {"pizza"}
    assert shared_objects(load_ltm(shipped_ltm("pizza.schema"))) == {"pizza"}


def test_a_job_keeps_the_object_between_the_segments_of_its_step() -> None:
    # The right hand waits on the pizza, the left one far from it: by proximity alone the
    # right's tilt would win the pizza as soon as the left's tilt ends.
    world = ScriptedWorld(
        ("left", "right"),
        positions={"pizza": (0.5, 0.0, 0.8), "left": (0.5, 0.5, 1.0), "right": (0.5, 0.0, 0.9)},
    )
    ex = Executive(ltm_from_text(TWO_SEGMENT_POURS, "t.schema"), world, ExecutiveConfig())
    first = ex.cycle()
    check_cycle(ex, first)
    starter = first.started[0]
    other = "left" if starter.arm == "right" else "right"
    world.finish(starter.arm, add={f"{starter.arm}.{starter.objects[0]}.tilted"})
    report = ex.cycle()
    check_cycle(ex, report)
    assert [s.task for s in report.started] == [f"shake({starter.arm},{starter.objects[0]})"]
    waits = [d for d in report.decisions if d.arm == other and not d.won]
    assert waits and "promised to" in waits[0].reason
    assert f"its pour({starter.arm},{starter.objects[0]}) has started" in waits[0].reason
    world.finish(starter.arm, add={f"{starter.objects[0]}.used"})
    report = ex.cycle()
    check_cycle(ex, report)
    assert [s.arm for s in report.started] == [other], "the promise ends with the pour"


# The right arm must put b back before it can take c, which waits for a to be poured: pouring b
# first lets that put-back overlap a's pour (the pizza's dual seed 4, in small).
HAND_ON = """
arms left, right.
objects pizza, a, b, c.
schema(root, <(job(left,a), true), (job(right,b), true), (job(right,c), a.used)>,
       a.used & b.used & c.used).
schema(job(A,O), <(take(A,O), A.hand.free), (pour(A,O), A.O.taken),
                  (place(A,O), O.used & A.O.taken)>, O.used & A.hand.free).
schema(take(A,O), <>, A.O.taken).
schema(pour(A,O), <>, O.used, uses(pizza)).
schema(place(A,O), <>, A.hand.free).
"""


def hand_on(look_ahead: bool) -> tuple[Executive, ScriptedWorld]:
    world = ScriptedWorld(("left", "right"), facts={"left.hand.free", "right.hand.free"})
    config = ExecutiveConfig(look_ahead=look_ahead)
    ex = Executive(ltm_from_text(HAND_ON, "t.schema"), world, config)
    report = ex.cycle()
    assert sorted(s.task for s in report.started) == ["take(left,a)", "take(right,b)"]
    world.finish("left", add={"left.a.taken"}, remove={"left.hand.free"})
    return ex, world


def test_the_look_ahead_promises_the_pizza_to_the_job_whose_arm_is_needed_next() -> None:
    ex, world = hand_on(look_ahead=True)
    report = ex.cycle()
    check_cycle(ex, report)
    assert not report.started, "a's pour waits for b's, though it is ready first"
    (wait,) = [d for d in report.decisions if d.task == "pour(left,a)"]
    assert "pizza promised to right: job(right,b)" in wait.reason
    assert "look-ahead: the rest takes 5.5 steps with it first, 6.0 with left: job(left,a)" in (
        wait.reason
    )
    world.finish("right", add={"right.b.taken"}, remove={"right.hand.free"})
    report = ex.cycle()
    check_cycle(ex, report)
    assert [s.task for s in report.started] == ["pour(right,b)"]


def test_without_the_look_ahead_the_first_ready_pour_takes_the_pizza() -> None:
    ex, _ = hand_on(look_ahead=False)
    report = ex.cycle()
    assert [s.task for s in report.started] == ["pour(left,a)"]


def divided_scene(tmp_path: Path) -> Path:
    """The shipped pizza scene with the table divided as in the paper: each arm works in its
    own side area and the central one."""
    text = shipped_ltm("pizza.scene.toml").read_text(encoding="utf-8")
    everywhere = 'reaches = ["left", "central", "right"]'
    assert text.count(everywhere) == 2
    left, right = text.split(everywhere, 1)
    path = tmp_path / "divided.scene.toml"
    path.write_text(
        left
        + 'reaches = ["left", "central"]'
        + right.replace(everywhere, 'reaches = ["right", "central"]'),
        encoding="utf-8",
    )
    return path


def sides(world: SymbolicWorld) -> dict[str, str]:
    return {
        name: world.scene.area_of(p) or ""
        for name, p in world.positions().items()
        if name in ("tomato", "oil", "cheese", "basil")
    }


def pours(scene_path: Path, seed: int, look_ahead: bool) -> tuple[list[str], float]:
    world = SymbolicWorld(load_scene(scene_path), seed)
    ex = Executive(
        load_ltm(shipped_ltm("pizza.schema")), world, ExecutiveConfig(look_ahead=look_ahead)
    )
    order: list[str] = []

    def observe(report: CycleReport) -> None:
        check_cycle(ex, report)
        order.extend(s.subject or "" for s in report.started if s.action == "pour")

    result = run_until_done(ex, on_report=observe)
    assert result.status is RunStatus.DONE
    return order, result.time_s


def test_the_symbolic_world_tells_which_arm_works_where(tmp_path: Path) -> None:
    world = SymbolicWorld(load_scene(divided_scene(tmp_path)), 0)
    where = sides(world)
    for name, area in where.items():
        assert workable_arms(world.facts(), name, ("left", "right")) == (area,)
    assert workable_arms(world.facts(), "pizza", ("left", "right")) == ("left", "right")
    shipped = SymbolicWorld(load_scene(shipped_ltm("pizza.scene.toml")), 0)
    assert not any(f.endswith(".workable") for f in shipped.facts()), "every arm works anywhere"


def test_workable_facts_name_only_objects_some_arm_may_not_work_at() -> None:
    facts = workable_facts({"cup": ["left"], "pan": ["left", "right"]}, ("left", "right"))
    assert facts == {"left.cup.workable"}
    assert workable_arms(facts, "cup", ("left", "right")) == ("left",)
    assert workable_arms(facts, "pan", ("left", "right")) == ("left", "right")


@pytest.mark.parametrize("seed", range(12))
def test_on_a_divided_table_the_look_ahead_pours_in_the_faster_order(
    tmp_path: Path, seed: int
) -> None:
    scene = divided_scene(tmp_path)
    where = sides(SymbolicWorld(load_scene(scene), seed))
    with_it, time_with = pours(scene, seed, look_ahead=True)
    without, time_without = pours(scene, seed, look_ahead=False)
    if where["tomato"] == where["basil"] != where["oil"] == where["cheese"]:
        # The oil's arm does the cheese next: the oil goes first (the pizza's dual seed 4);
        # faster unless contention alone happened to let the oil go first too (seed 6).
        assert with_it[:2] == ["oil", "tomato"]
        if without[:2] != with_it[:2]:
            assert time_with < time_without
        else:
            assert time_with == time_without
    elif where["tomato"] == where["cheese"] != where["oil"] == where["basil"]:
        # The tomato's arm does the cheese next: the tomato goes first.
        assert with_it[0] == "tomato"
        assert time_with <= time_without + 1e-9
    else:
        assert time_with <= time_without + 1e-9


def test_a_look_ahead_over_too_many_choices_warns() -> None:
    later = [f"c{k}" for k in range(4)]  # 4 steps not committed, on any of 3 arms: 81 choices
    text = HAND_ON.replace("arms left, right.", "arms left, right, third.")
    text = text.replace("objects pizza, a, b, c.", f"objects pizza, a, b, {', '.join(later)}.")
    text = text.replace(
        "(job(right,c), a.used)>,\n       a.used & b.used & c.used)",
        ", ".join(f"(job(A,{c}), a.used)" for c in later) + ">, a.used & b.used)",
    )
    arms = ("left", "right", "third")
    world = ScriptedWorld(arms, facts={f"{arm}.hand.free" for arm in arms})
    ex = Executive(ltm_from_text(text, "t.schema"), world, ExecutiveConfig())
    ex.cycle()
    world.finish("left", add={"left.a.taken"}, remove={"left.hand.free"})
    with pytest.warns(ScheduleDegraded, match="81 choices of instances, only the first 64"):
        ex.cycle()

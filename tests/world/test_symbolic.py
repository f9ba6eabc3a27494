"""The symbolic discrete-event world: durations, effects, carrying, refusals, changes."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sas.language.ast import TrueCond
from sas.resources import shipped_ltm
from sas.scene import load_scene, scene_from_text
from sas.world.protocol import BehaviourSpec, BehaviourStatus, World
from sas.world.symbolic import SymbolicWorld

PIZZA = load_scene(shipped_ltm("pizza.scene.toml"))


def spec(arm: str, action: str, objects: tuple[str, ...], target: str | None) -> BehaviourSpec:
    task = f"subtask({arm},{action},{objects[0] if objects else 'none'})"
    return BehaviourSpec(0, task, arm, objects, None, action, target, None, TrueCond())


def test_is_a_world() -> None:
    assert isinstance(SymbolicWorld(PIZZA, 0), World)


@given(st.integers(0, 10_000))
def test_take_lasts_travel_plus_dwell_and_adds_its_facts(seed: int) -> None:
    world = SymbolicWorld(PIZZA, seed)
    world.changes()
    hand = world.positions()["left"]
    goal = world.positions()["tomato"] + np.array([0, 0, PIZZA.hover_m])
    expected = np.linalg.norm(goal - hand) / PIZZA.speed_m_s + PIZZA.actions["take"].duration_s
    world.start(spec("left", "take", ("tomato",), "tomato"))
    assert world.status("left") is BehaviourStatus.RUNNING
    world.advance(None)
    assert world.time_s() == pytest.approx(expected)
    assert world.status("left") is BehaviourStatus.SUCCESS
    assert "left.tomato.taken" in world.facts()
    assert "left.hand.free" not in world.facts()
    changes = world.changes()
    assert changes.facts_added == {"left.tomato.taken"}
    assert changes.facts_removed == {"left.hand.free"}
    assert "left" in changes.positions_m


def test_carried_object_follows_the_hand_and_place_returns_it() -> None:
    world = SymbolicWorld(PIZZA, 1)
    origin = world.positions()["tomato"].copy()
    world.start(spec("left", "take", ("tomato",), "tomato"))
    world.advance(None)
    world.start(spec("left", "pour", ("tomato", "pizza"), "pizza"))
    world.advance(None)
    assert "tomato.used" in world.facts()
    over_pizza = world.positions()["pizza"] + np.array([0, 0, PIZZA.hover_m])
    assert np.allclose(world.positions()["left"], over_pizza)
    assert np.allclose(world.positions()["tomato"], world.positions()["pizza"])
    world.start(spec("left", "place", ("tomato",), "tomato"))
    world.advance(None)
    assert "left.hand.free" in world.facts()
    assert np.allclose(world.positions()["tomato"], origin)


def test_advance_with_a_step_interpolates_the_hand() -> None:
    world = SymbolicWorld(PIZZA, 2)
    start = world.positions()["right"].copy()
    world.start(spec("right", "take", ("oil",), "oil"))
    world.advance(0.1)
    moved = np.linalg.norm(world.positions()["right"] - start)
    assert moved == pytest.approx(0.1 * PIZZA.speed_m_s)
    assert world.status("right") is BehaviourStatus.RUNNING


def test_advance_without_running_behaviours_keeps_time() -> None:
    world = SymbolicWorld(PIZZA, 0)
    world.advance(None)
    assert world.time_s() == 0.0


def test_first_changes_report_everything_then_nothing() -> None:
    world = SymbolicWorld(PIZZA, 0)
    first = world.changes()
    assert first.facts_added == {"left.hand.free", "right.hand.free"}
    assert set(first.positions_m) == {"left", "right", *PIZZA.objects}
    assert world.changes().empty


def test_disabled_arm_fails_its_behaviour_and_later_ones() -> None:
    world = SymbolicWorld(PIZZA, 0)
    world.start(spec("left", "take", ("tomato",), "tomato"))
    world.disable_arm("left", "broken")
    assert world.status("left") is BehaviourStatus.FAILURE
    assert world.failure_reason("left") == "broken"
    world.start(spec("left", "take", ("oil",), "oil"))
    assert world.status("left") is BehaviourStatus.FAILURE


def test_object_in_the_other_hand_is_refused() -> None:
    world = SymbolicWorld(PIZZA, 0)
    world.start(spec("left", "take", ("tomato",), "tomato"))
    world.advance(None)
    world.start(spec("right", "take", ("tomato",), "tomato"))
    assert world.status("right") is BehaviourStatus.FAILURE
    assert "left hand" in world.failure_reason("right")


def test_unreachable_area_and_unknown_verb_are_refused() -> None:
    text = (
        "[areas.near]\nmin_m=[0.3,0.0]\nmax_m=[0.4,0.1]\n[areas.far]\nmin_m=[0.5,0.0]\n"
        "max_m=[0.6,0.1]\n[arms.left]\nhome_m=[0,0,1]\nreaches=['near']\n"
        "[arms.right]\nhome_m=[0,0,1]\nreaches=['far']\n"  # an object no arm reaches: no scene
        "[objects.cup]\nareas=['far']\n[actions.take]\nadds=['{A}.{O}.taken']\n"
    )
    world = SymbolicWorld(scene_from_text(text), 0)
    world.start(spec("left", "take", ("cup",), "cup"))
    assert "cannot reach cup in the far area" in world.failure_reason("left")
    world.stop("left")
    world.start(spec("left", "juggle", ("cup",), "cup"))
    assert "does not say what 'juggle' does" in world.failure_reason("left")


def test_stop_leaves_the_arm_idle_without_effects() -> None:
    world = SymbolicWorld(PIZZA, 0)
    world.start(spec("left", "take", ("tomato",), "tomato"))
    world.stop("left")
    assert world.status("left") is BehaviourStatus.IDLE
    world.advance(10.0)
    assert "left.tomato.taken" not in world.facts()


def test_single_arm_world_and_unknown_arm() -> None:
    world = SymbolicWorld(PIZZA, 0, ("left",))
    assert world.arms == ("left",)
    assert "right.hand.free" not in world.facts()
    with pytest.raises(Exception, match="no arm"):
        SymbolicWorld(PIZZA, 0, ("middle",))


def test_moved_object_is_reported_unless_held() -> None:
    world = SymbolicWorld(PIZZA, 0)
    world.changes()
    world.move_object("basil", np.array([0.4, 0.3, 0.75]))
    assert set(world.changes().positions_m) == {"basil"}
    world.start(spec("left", "take", ("basil",), "basil"))
    world.advance(None)
    world.changes()
    world.move_object("basil", np.array([0.5, 0.3, 0.75]))
    assert world.changes().empty

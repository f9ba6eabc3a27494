"""The fault injector: a World decorator that fires faults at their time, in the symbolic world."""

from __future__ import annotations

import numpy as np
import pytest

from sas.errors import InputError
from sas.executive import Executive, ExecutiveConfig, RunStatus, run_until_done
from sas.faults import (
    FaultInjector,
    arm_disabled,
    object_dropped,
    object_moved,
    object_removed,
    unreachable,
)
from sas.world.protocol import BehaviourSpec, BehaviourStatus, World
from sas.world.symbolic import SymbolicWorld
from tests.faults.conftest import PIZZA, SCENE


def first_take(world: World, arm: str = "left", obj: str = "tomato") -> BehaviourSpec:
    executive = Executive(PIZZA, world)
    executive.cycle()
    node_id = executive.running()[arm]
    spec = executive.wm[node_id].spec
    assert spec is not None and spec.subject == obj and spec.action == "take"
    return spec


def test_the_injector_is_a_world() -> None:
    assert isinstance(FaultInjector(SymbolicWorld(SCENE, 0), []), World)


def test_a_fault_fires_at_its_time_even_when_time_jumps_between_events() -> None:
    world = FaultInjector(SymbolicWorld(SCENE, 0), [arm_disabled("right", 0.5)])
    first_take(world)
    next_completion = world.inner.next_event_s()  # type: ignore[attr-defined]
    assert next_completion is not None and next_completion > 0.5
    world.advance(None)
    assert world.time_s() == pytest.approx(0.5)
    assert [(f.time_s, f.effect) for f in world.fired] == [(0.5, "right arm disabled at 0.50 s")]
    assert world.status("right") is BehaviourStatus.FAILURE
    assert world.failure_reason("right") == "right arm disabled at 0.50 s"
    assert world.status("left") is BehaviourStatus.RUNNING


def test_a_fault_inside_a_fixed_step_fires_at_the_end_of_that_step() -> None:
    world = FaultInjector(SymbolicWorld(SCENE, 0), [arm_disabled("right", 0.015)])
    first_take(world)
    world.advance(0.01)
    assert not world.fired
    world.advance(0.01)
    assert [f.time_s for f in world.fired] == [pytest.approx(0.015)]
    assert world.time_s() == pytest.approx(0.02)


def test_a_disabled_arm_refuses_every_later_behaviour_at_once() -> None:
    world = FaultInjector(SymbolicWorld(SCENE, 0), [arm_disabled("left", 0.0)])
    spec = first_take(world)
    assert world.status("left") is BehaviourStatus.FAILURE
    world.stop("left")
    assert world.status("left") is BehaviourStatus.IDLE
    world.start(spec)
    assert world.status("left") is BehaviourStatus.FAILURE
    assert "left arm disabled" in world.failure_reason("left")


def test_an_arm_disabled_while_idle_does_not_stall_time() -> None:
    world = FaultInjector(SymbolicWorld(SCENE, 0), [arm_disabled("left", 0.5)])
    world.advance(0.2)
    world.advance(None)
    world.advance(1.0)
    assert world.time_s() == pytest.approx(1.2)
    assert world.status("left") is BehaviourStatus.IDLE


def test_an_unreachable_target_fails_its_reach_at_the_same_moment() -> None:
    world = FaultInjector(SymbolicWorld(SCENE, 0), [unreachable("tomato")])
    spec = first_take(world)
    world.advance(None)
    assert world.time_s() == 0.0  # time does not jump past a failure nobody has read
    assert world.status(spec.arm) is BehaviourStatus.FAILURE
    assert "cannot reach tomato" in world.failure_reason(spec.arm)
    assert "IK fails" in world.failure_reason(spec.arm)
    world.advance(None)
    assert world.time_s() > 0.0


def test_a_removed_object_disappears_and_fails_what_uses_it() -> None:
    world = FaultInjector(SymbolicWorld(SCENE, 0), [object_removed("tomato", 0.5)])
    assert "tomato" in world.positions()
    first_take(world)
    world.changes()
    world.advance(None)
    assert "tomato" not in world.positions()
    assert "tomato" not in world.changes().positions_m
    assert world.is_removed("tomato")
    assert world.status("left") is BehaviourStatus.FAILURE
    assert world.failure_reason("left") == "tomato was removed from the scene at 0.50 s"


def test_a_drop_waits_until_a_hand_holds_the_object() -> None:
    # seed 1: the left arm's take of the tomato is the first behaviour to end
    world = FaultInjector(SymbolicWorld(SCENE, 1), [object_dropped("tomato", 0.1)])
    first_take(world)
    take_ends_s = world.inner.next_event_s()  # type: ignore[attr-defined]
    assert world.next_event_s() == pytest.approx(0.1)
    world.advance(None)
    assert world.time_s() == pytest.approx(0.1)
    assert not world.fired  # nobody holds the tomato yet
    world.advance(None)
    assert world.time_s() == pytest.approx(take_ends_s)
    assert [f.time_s for f in world.fired] == [world.time_s()]
    assert "left.tomato.taken" not in world.facts()
    assert "left.hand.free" in world.facts()
    assert world.positions()["tomato"][2] == pytest.approx(SCENE.resting_height_m("tomato"))


def test_a_move_of_a_reached_target_fails_the_reach_unless_re_targeted() -> None:
    for retarget in (False, True):
        inner = SymbolicWorld(SCENE, 0)
        world = FaultInjector(inner, [object_moved("tomato", 0.3, (0.4, 0.25, 0.75))])
        spec = first_take(world)
        world.advance(None)
        assert np.allclose(world.positions()["tomato"], (0.4, 0.25, 0.75))
        world.changes()  # the executive reads the move
        if retarget:
            world.retarget(spec.arm)
        world.advance(None)
        world.advance(None)
        if retarget:
            assert "left.tomato.taken" in world.facts()
            assert np.allclose(world.positions()["left"], (0.4, 0.25, 0.75 + SCENE.hover_m))
        else:
            assert world.status("left") is BehaviourStatus.FAILURE
            assert "not re-targeted" in world.failure_reason("left")
            assert "left.tomato.taken" not in world.facts()


def test_faults_must_name_arms_and_objects_of_the_world() -> None:
    with pytest.raises(InputError, match="no arm middle"):
        FaultInjector(SymbolicWorld(SCENE, 0), [arm_disabled("middle", 1.0)])
    with pytest.raises(InputError, match=r"no object salt \(objects: basil, cheese"):
        FaultInjector(SymbolicWorld(SCENE, 0), [object_dropped("salt", 1.0)])


def test_without_faults_the_injector_changes_nothing() -> None:
    plain = Executive(PIZZA, SymbolicWorld(SCENE, 4))
    wrapped = Executive(PIZZA, FaultInjector(SymbolicWorld(SCENE, 4), []))
    a, b = run_until_done(plain), run_until_done(wrapped)
    assert a.status is b.status is RunStatus.DONE
    assert (a.cycles, a.time_s) == (b.cycles, b.time_s)


def test_the_plain_executive_reports_a_dropped_bottle_it_may_not_retry() -> None:
    world = FaultInjector(SymbolicWorld(SCENE, 0), [object_dropped("tomato", 3.0)])
    executive = Executive(PIZZA, world, ExecutiveConfig(arms=("left",), max_restarts=0))
    result = run_until_done(executive)
    assert result.status is RunStatus.FAILED
    assert "tomato slipped from the left hand" in result.reason

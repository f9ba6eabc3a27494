"""Attentional binding: the paper's Fig. 6 counts by the rule, WTA decisions, cues, retirement."""

from __future__ import annotations

import numpy as np
import pytest

from sas.language.ast import PrimitiveKind
from sas.language.parser import parse_task
from sas.language.printer import term_str
from sas.ltm import load_ltm
from sas.resources import shipped_ltm
from sas.teaching.arm_manager import Segment
from sas.teaching.binding import Binder
from sas.teaching.events import Command, CommandKind
from sas.teaching.world import TeachingWorld

from .conftest import TaughtPizza

TOPPINGS = ("tomato", "oil", "cheese", "basil")


@pytest.mark.parametrize("arm", ["left", "right"])
def test_every_topping_comes_out_as_in_fig6(taught_pizza: TaughtPizza, arm: str) -> None:
    """Reach, grasp, carry, pour, carry back, release, withdraw: 7 segments (3 NOA), 2 grasps."""
    teaching = taught_pizza.outcomes[arm].teaching
    for topping in TOPPINGS:
        items = [
            item
            for subtask in teaching.subtasks
            if subtask.parent == f"add({arm},{topping})"
            for item in subtask.items
        ]
        segments = [i for i in items if isinstance(i, Segment)]
        assert len(segments) == 7
        assert sum(s.kind is PrimitiveKind.NOA for s in segments) == 3
        assert [i.kind for i in items if not isinstance(i, Segment)] == [
            PrimitiveKind.GRASP,
            PrimitiveKind.RELEASE,
        ]


def test_subtasks_get_their_segments_in_order(taught_pizza: TaughtPizza) -> None:
    teaching = taught_pizza.outcomes["left"].teaching
    by_task = {term_str(s.term): [i.kind.value for i in s.items] for s in teaching.subtasks}
    assert by_task["subtask(left,take,tomato)"] == ["foa", "noa", "grasp"]
    assert by_task["subtask(left,pour,tomato)"] == ["foa", "noa"]
    # The withdrawal after the release belongs to putting the bottle back (lingering).
    assert by_task["subtask(left,place,tomato)"] == ["foa", "release", "noa", "foa"]
    assert len(teaching.subtasks) == 12
    assert not taught_pizza.outcomes["left"].unbound


def test_each_decision_is_a_logged_winner_takes_all(taught_pizza: TaughtPizza) -> None:
    outcome = taught_pizza.outcomes["right"]
    items = outcome.result.emitted
    assert len(outcome.decisions) == len(items)
    for decision in outcome.decisions:
        emphases = [c.emphasis for c in decision.candidates]
        assert emphases == sorted(emphases, reverse=True)
        assert decision.winner == decision.candidates[0].task
        assert decision.winner in decision.reason and "e=" in decision.reason
        for candidate in decision.candidates:
            expected = candidate.magnitude / candidate.period_s
            assert candidate.emphasis == pytest.approx(expected)


def test_a_segment_is_bound_before_its_subtask_retires(taught_pizza: TaughtPizza) -> None:
    """The NOA that ends at the grasp, and the grasp, go to take, whose postcondition the grasp
    makes true; the NOA at the pizza goes to pour, which the pour's end retires."""
    decisions = taught_pizza.outcomes["left"].decisions
    first = {d.item_kind + "@" + str(d.target): d.winner for d in decisions[:6]}
    assert first["noa@tomato"] == "subtask(left,take,tomato)"
    assert first["grasp@tomato"] == "subtask(left,take,tomato)"
    assert first["noa@pizza"] == "subtask(left,pour,tomato)"


def _binder_world() -> tuple[Binder, TeachingWorld]:
    ltm = load_ltm(shipped_ltm("pizza.schema"))
    binder = Binder(ltm, parse_task("pizza"), "left")
    world = TeachingWorld(
        {
            "pizza": (0.45, 0.0, 0.755),
            "tomato": (0.34, 0.43, 0.84),
            "oil": (0.54, 0.43, 0.84),
            "cheese": (0.34, 0.21, 0.84),
            "basil": (0.54, 0.21, 0.84),
        },
        arms=("left",),
    )
    world.move_hand("left", 0.0, (0.25, 0.3, 0.95))
    binder.on_sample(0, world)
    return binder, world


def _magnitude(binder: Binder, task: str) -> float:
    return next(r.magnitude for r in binder.wm.records() if r.task == task)


def test_a_verbal_cue_raises_the_magnitude_of_what_it_names() -> None:
    binder, world = _binder_world()
    binder.on_cue(Command(0.0, CommandKind.CUE, None, "cheese"), world)  # allocates the WM
    before_oil = _magnitude(binder, "add(left,oil)")
    before_tomato = _magnitude(binder, "add(left,tomato)")
    before_take_oil = _magnitude(binder, "subtask(left,take,oil)")
    binder.on_cue(Command(0.1, CommandKind.POINT, "left", "oil"), world)
    assert _magnitude(binder, "add(left,oil)") == pytest.approx(2 * before_oil)
    assert _magnitude(binder, "add(left,tomato)") == pytest.approx(before_tomato)
    # The children inherit it through the top-down magnitude.
    assert _magnitude(binder, "subtask(left,take,oil)") == pytest.approx(2 * before_take_oil)


def test_cue_decides_between_two_equally_near_objects() -> None:
    """A reach that ends half-way between two bottles goes to the cued one."""
    for cued in ("tomato", "oil"):
        binder, world = _binder_world()
        binder.on_cue(Command(0.0, CommandKind.CUE, None, cued), world)
        between = np.array([0.44, 0.43, 0.95])
        segment = Segment(
            "left", 0, PrimitiveKind.FOA, None, 0, 2, np.array([0.0, 0.01]),
            np.array([[0.25, 0.3, 0.95], between]), np.tile(np.eye(3), (2, 1, 1)),
            *_boundaries(),
        )  # fmt: skip
        binder.on_segment(segment, world)
        assert binder.decisions[-1].winner == f"subtask(left,take,{cued})"


def _boundaries() -> tuple[object, object, None]:
    from sas.teaching.arm_manager import Boundary

    return Boundary.START, Boundary.COMMAND, None

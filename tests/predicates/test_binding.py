"""Fact bindings: strict reading, hand facts, and the monitor grounding them over time."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from sas.errors import InputError
from sas.predicates.binding import FactBindings
from sas.predicates.monitor import FactMonitor
from sas.predicates.state import Geometry, Snapshot
from tests.scenes import GEOMETRIES, START_M, read_facts

PIZZA_LIKE = """
[facts."{A}.hand.free"]
predicate = "hand_free"

[facts."{A}.{O}.taken"]
predicate = "held"

[facts."{O}.used"]
predicate = "poured_onto"
onto = "pizza"
tilt_deg = 100.0
spout_m = 0.11
over_m = 0.12
for_s = 1.0
latched = true

[facts."{O}.in.{C}"]
predicate = "inside"
container = "{C}"
"""


def test_roles_are_filled_from_keys_and_then_from_the_variables_in_order() -> None:
    read = {b.template.text: b for b in read_facts(PIZZA_LIKE)}
    assert read["{A}.{O}.taken"].fillers == (("arm", True, "A"), ("object", True, "O"))
    assert read["{O}.used"].fillers == (("object", True, "O"), ("onto", False, "pizza"))
    assert read["{O}.used"].params == {"tilt_deg": 100.0, "spout_m": 0.11, "over_m": 0.12}
    assert read["{O}.used"].for_s == 1.0 and read["{O}.used"].latched
    assert read["{O}.in.{C}"].fillers == (("object", True, "O"), ("container", True, "C"))
    assert read_facts(PIZZA_LIKE).shapes[:2] == ((None, "hand", "free"), (None, None, "taken"))


def test_hand_facts_come_from_the_held_and_hand_free_bindings() -> None:
    hands = read_facts(PIZZA_LIKE).hand_facts
    assert hands.holding_fact("left", "tomato") == "left.tomato.taken"
    assert hands.held_in("right.oil.taken") == ("right", "oil")
    assert hands.held_in("oil.used") is None and hands.held_in("a.b.c.taken") is None
    assert hands.free_fact("left") == "left.hand.free"
    assert hands.is_free_fact("right.hand.free") and not hands.is_free_fact("right.hand.full")
    other = read_facts('[facts."{A}.holds.{O}"]\npredicate = "held"\n').hand_facts
    assert other.held_in("left.holds.cup") == ("left", "cup") and other.free_fact("left") is None


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            '[facts."{O}.x"]\npredicate = "hold"',
            "facts.'{O}.x'.predicate: must be one of at_origin",
        ),
        (
            '[facts."{O}.x"]\npredicate = "near"\ndistance = 1.0',
            "unknown key distance (known: distance_m, for_s, latched, object, other, predicate)",
        ),
        ('[facts."{O}.x"]\npredicate = "near"\nother = "{B}"', "{B} is not a variable of {O}.x"),
        ('[facts."{O}.x"]\npredicate = "near"', "nothing fills other"),
        ('[facts."{O}.{B}.{C}"]\npredicate = "near"', "variable {C} fills no role of near"),
        (
            '[facts."{O}.x"]\npredicate = "near"\nother = "b"\ndistance_m = -1.0',
            "distance_m: must be in [0, 10]",
        ),
        (
            '[facts."{O}.x"]\npredicate = "near"\nother = "b"\ndistance_m = nan',
            "must be a finite number",
        ),
        ('[facts."{O}..x"]\npredicate = "near"', "is no fact shape"),
        (
            '[facts."{A}.{O}.x"]\npredicate = "held"\narm = "{O}"\nobject = "{O}"',
            "variable {A} fills no role",
        ),
        ('[facts."{A}.x"]\npredicate = "on"\nobject = "{A}"\nsupport = "{A}"', None),
    ],
)
def test_a_malformed_binding_names_its_key_path_and_the_valid_names(
    text: str, message: str | None
) -> None:
    if message is None:
        assert len(read_facts(text)) == 1  # one variable may fill two roles of one kind
        return
    with pytest.raises(InputError) as error:
        read_facts(text)
    assert str(error.value).startswith("scene.toml: facts.")
    assert message in str(error.value)


def tilted(deg: float) -> np.ndarray:
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def tomato_tilted_over_the_pizza() -> Snapshot:
    """Both hands free, the tomato bottle tipped 112 degrees just over the pizza."""
    return Snapshot(
        {"pizza": np.array([0.45, 0.0, 0.755]), "tomato": np.array([0.45, 0.04, 0.9])},
        arms=("left", "right"),
        rotations={"tomato": tilted(112.0)},
        geometries={"pizza": Geometry.plate(0.12, 0.01), "tomato": Geometry.cylinder(0.03, 0.18)},
    )


def test_the_monitor_grounds_every_binding_and_times_the_pour() -> None:
    state = Snapshot(
        {"pizza": np.array([0.45, 0.0, 0.755]), "tomato": np.array([0.45, 0.3, 0.84])},
        arms=("left", "right"),
        geometries={"pizza": Geometry.plate(0.12, 0.01), "tomato": Geometry.cylinder(0.03, 0.18)},
    )
    monitor = FactMonitor(read_facts(PIZZA_LIKE), state.arms, state.objects)
    assert monitor.facts(state) == {"left.hand.free", "right.hand.free"}
    state.holding["left"] = "tomato"
    state.positions["tomato"] = np.array([0.45, 0.04, 0.9])
    state.rotations["tomato"] = tilted(112.0)
    assert monitor.update(state, 0.6) == []
    state.rotations["tomato"] = tilted(20.0)  # a break: the time starts again
    monitor.update(state, 0.1)
    state.rotations["tomato"] = tilted(112.0)
    monitor.update(state, 0.6)
    assert "tomato.used" not in monitor.facts(state)
    became = monitor.update(state, 0.4)
    assert [g.fact for g in became] == ["tomato.used"]
    assert became[0].of == {"object": "tomato", "onto": "pizza"}
    state.holding.clear()  # latched: still used after the release
    monitor.update(state, 0.1)
    assert monitor.facts(state) == {"left.hand.free", "right.hand.free", "tomato.used"}


def test_the_monitor_asks_a_timed_held_role_test_only_while_a_hand_holds_its_object() -> None:
    state = tomato_tilted_over_the_pizza()
    asked: list[str] = []

    def counted(state, of, params):  # type: ignore[no-untyped-def]
        asked.append(of["object"])
        return pour.predicate.test(state, of, params)

    (pour,) = (b for b in read_facts(PIZZA_LIKE) if b.predicate.name == "poured_onto")
    counting = replace(pour, predicate=replace(pour.predicate, test=counted))
    monitor = FactMonitor(FactBindings((counting,)), state.arms, state.objects)
    monitor.update(state, 0.6)  # tilted over the pizza, but in no hand: no pour, not asked
    assert asked == [] and "tomato.used" not in monitor.facts(state)
    state.holding["right"] = "tomato"
    monitor.update(state, 0.6)
    assert asked == ["tomato"]
    assert [g.fact for g in monitor.update(state, 0.4)] == ["tomato.used"]


def test_the_monitor_returns_the_same_facts_until_one_changes() -> None:
    """The world's changes tell "no fact changed" by identity: a new set at every change."""
    state = tomato_tilted_over_the_pizza()
    monitor = FactMonitor(read_facts(PIZZA_LIKE), state.arms, state.objects)
    first = monitor.facts(state)
    monitor.update(state, 0.6)
    assert monitor.facts(state) is first
    state.holding["left"] = "tomato"
    taken = monitor.facts(state)
    assert taken == {"left.tomato.taken", "right.hand.free"}
    monitor.update(state, 0.6)
    assert monitor.facts(state) is taken  # pouring, not for long enough yet
    monitor.update(state, 0.4)
    assert monitor.facts(state) == taken | {"tomato.used"}


def test_a_cup_carried_into_a_bin_is_in_the_bin_once_it_is_there() -> None:
    """A demonstration-like sequence of poses: grasp, carry over the bin, lower, release."""
    state = Snapshot(
        {name: np.array(START_M[name]) for name in ("cup", "bin")},
        arms=("left",),
        geometries={name: GEOMETRIES[name] for name in ("cup", "bin")},
    )
    monitor = FactMonitor(read_facts(PIZZA_LIKE), state.arms, state.objects)
    seen = []
    path = [
        np.array([0.40, 0.30, 0.80]) + k / 10 * np.array([0.05, -0.60, 0.10]) for k in range(11)
    ]
    path += [np.array([0.45, -0.30, 0.90 - k * 0.01]) for k in range(9)]
    state.holding["left"] = "cup"
    for point in path:
        state.positions["cup"] = point
        seen.append("cup.in.bin" in monitor.facts(state))
    state.holding.clear()
    assert not any(seen[:11]) and seen[-1]
    assert "cup.in.bin" in monitor.facts(state) and "bin.in.cup" not in monitor.facts(state)


def test_sampled_bindings_are_tested_at_their_period_and_the_others_when_asked() -> None:
    """The MuJoCo kitchen's relations between objects at 20 Hz: a cup put into the bin is
    in it once the period has passed since the last test, the hand free at once."""
    state = Snapshot(
        {name: np.array(START_M[name]) for name in ("cup", "bin")},
        arms=("left",),
        geometries={name: GEOMETRIES[name] for name in ("cup", "bin")},
        holding={"left": "cup"},
    )
    monitor = FactMonitor(
        read_facts(PIZZA_LIKE),
        state.arms,
        state.objects,
        sampled=lambda binding: binding.predicate.name == "inside",
        sample_period_s=0.05,
    )
    assert monitor.facts(state) == {"left.cup.taken"}  # the first ask tests every binding
    state.positions["cup"] = np.array(START_M["bin"])
    state.holding.clear()
    assert monitor.facts(state) == {"left.hand.free"}
    monitor.update(state, 0.03)
    assert "cup.in.bin" not in monitor.facts(state)
    monitor.update(state, 0.02)
    assert monitor.facts(state) == {"left.hand.free", "cup.in.bin"}


def test_the_hand_facts_follow_every_take_and_release_as_if_tested_each_time() -> None:
    """``held`` and ``hand_free`` read only what the hands hold, so the monitor tests them
    again only when that changed: the facts equal every binding tested at every ask, through
    takes, a handover-like second grasp, a swap and releases."""
    state = Snapshot(
        {name: np.array(START_M[name]) for name in ("cup", "bin")},
        arms=("left", "right"),
        geometries={name: GEOMETRIES[name] for name in ("cup", "bin")},
    )
    bindings = read_facts(PIZZA_LIKE)
    monitor = FactMonitor(bindings, state.arms, state.objects)
    assert {b.predicate.name for b in bindings if b.predicate.holding_only} == {
        "held",
        "hand_free",
    }
    holdings = [{}, {"left": "cup"}, {"left": "cup", "right": "cup"}, {"right": "cup"}]
    holdings += [{"right": "bin"}, {"left": "bin", "right": "cup"}, {}, {}]
    for holding in holdings:
        state.holding.clear()
        state.holding.update(holding)
        fresh = FactMonitor(bindings, state.arms, state.objects)  # asked for the first time
        assert monitor.facts(state) == fresh.facts(state)
        taken = {f"{arm}.{name}.taken" for arm, name in holding.items()}
        free = {f"{arm}.hand.free" for arm in state.arms if arm not in holding}
        hand = {f for f in monitor.facts(state) if f.endswith((".taken", ".hand.free"))}
        assert hand == taken | free

"""The one placement sampler: every object in its areas, apart from the others, reproducible;
the pizza dealt two bottles a side; teaching layouts; and one layout in every world."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sas.errors import InputError
from sas.resources import shipped_ltm
from sas.scene import draw_positions, load_scene, scene_from_text, teaching_positions
from sas.scene.checks import least_distance_m
from sas.scene.placement import all_in_area, overlaps

PIZZA = load_scene(shipped_ltm("pizza.scene.toml"))
BOTTLES = ("tomato", "oil", "cheese", "basil")


@given(st.integers(0, 2**32 - 1))
def test_drawn_layouts_respect_areas_capacities_and_distances(seed: int) -> None:
    positions = draw_positions(PIZZA, seed)
    assert list(positions) == list(PIZZA.objects)
    counts = dict.fromkeys(PIZZA.areas, 0)
    for name, position in positions.items():
        area = PIZZA.area_of(position)
        assert area in PIZZA.objects[name].areas
        assert position[2] == PIZZA.resting_height_m(name)
        counts[area] += 1
    assert counts == {"left": 2, "central": 1, "right": 2}
    names = list(positions)
    for k, first in enumerate(names):
        for second in names[k + 1 :]:
            distance = np.linalg.norm(positions[first][:2] - positions[second][:2])
            need = least_distance_m(PIZZA, PIZZA.objects[first], PIZZA.objects[second])
            assert distance >= need
    # bottles 0.10 m apart (0.03 m radius and 0.02 m clearance each), 2 cm off the pizza's rim
    oil, basil, pizza = (PIZZA.objects[n] for n in ("oil", "basil", "pizza"))
    assert least_distance_m(PIZZA, oil, basil) == 0.1
    assert least_distance_m(PIZZA, oil, pizza) == pytest.approx(0.17)


@given(st.integers(0, 2**32 - 1))
def test_same_seed_same_layout(seed: int) -> None:
    first, second = draw_positions(PIZZA, seed), draw_positions(PIZZA, seed)
    for name in first:
        np.testing.assert_array_equal(first[name], second[name])


def test_different_seeds_move_objects() -> None:
    layouts = {tuple(np.round(draw_positions(PIZZA, s)["tomato"], 6)) for s in range(20)}
    assert len(layouts) == 20


def test_bottles_can_be_sent_to_one_side_beyond_its_capacity() -> None:
    areas_of = all_in_area(PIZZA, "left")
    assert areas_of == dict.fromkeys(BOTTLES, "left")
    positions = draw_positions(PIZZA, 3, areas_of)
    assert all(PIZZA.areas["left"].contains(positions[b]) for b in BOTTLES)
    assert PIZZA.areas["central"].contains(positions["pizza"])


def test_an_object_cannot_be_sent_outside_its_areas() -> None:
    with pytest.raises(InputError, match=r"oil cannot stand in area 'central' \(its areas: left"):
        draw_positions(PIZZA, 0, {"oil": "central"})
    with pytest.raises(InputError, match="no area 'middle'"):
        all_in_area(PIZZA, "middle")


def test_given_places_are_kept_and_the_rest_drawn_around_them() -> None:
    positions = draw_positions(PIZZA, 5, fixed_m={"tomato": np.array([0.40, 0.30])})
    np.testing.assert_array_equal(positions["tomato"], [0.40, 0.30, 0.84])
    assert not overlaps(PIZZA, "oil", positions["oil"], positions)
    with pytest.raises(InputError, match="no object salt"):
        draw_positions(PIZZA, 5, fixed_m={"salt": np.array([0.4, 0.3])})


def test_overlap_is_detected() -> None:
    placed = {"pizza": np.array([0.45, 0.0, 0.755])}
    assert overlaps(PIZZA, "oil", np.array([0.45, 0.16, 0.84]), placed)
    assert not overlaps(PIZZA, "oil", np.array([0.45, 0.18, 0.84]), placed)


def test_a_layout_with_no_room_is_an_input_error() -> None:
    text = (
        "[areas.tiny]\nmin_m=[0.4,0]\nmax_m=[0.41,0.01]\n[arms.left]\nhome_m=[0,0,0]\n"
        + "".join(
            f"[objects.b{k}]\nareas=['tiny']\nshape='sphere'\nradius_m=0.05\n" for k in range(2)
        )
    )
    scene = scene_from_text(text, "tiny.scene.toml")
    with pytest.raises(InputError, match="no room for b1 in the tiny area after 1000 tries"):
        draw_positions(scene, 0)


def test_fixed_places_stay_and_shapeless_objects_lie_on_the_table() -> None:
    text = (
        "table_height_m = 0.7\n[areas.a]\nmin_m=[0.3,-0.2]\nmax_m=[0.6,0.2]\n"
        "[arms.left]\nhome_m=[0,0,0]\n"
        "[objects.box]\nat_m=[0.4,0.1]\nshape='box'\nsize_m=[0.1,0.1,0.2]\n"
        "[objects.mark]\nareas=['a']\n"
    )
    positions = draw_positions(scene_from_text(text), 1)
    np.testing.assert_allclose(positions["box"], [0.4, 0.1, 0.8])
    assert positions["mark"][2] == 0.7


@pytest.mark.parametrize("seed", [0, 1, 7])
def test_the_pizza_teaching_layout_puts_the_bottles_on_the_teachers_side(seed: int) -> None:
    left, right = teaching_positions(PIZZA, "left", seed), teaching_positions(PIZZA, "right", seed)
    np.testing.assert_array_equal(left["pizza"], [0.45, 0.0, 0.755])
    np.testing.assert_array_equal(right["pizza"], [0.45, 0.0, 0.755])
    assert np.signbit(right["pizza"][1]) == np.False_  # mirrored, still +0.0
    for bottle in BOTTLES:
        assert left[bottle][1] > 0.15  # on the left of the pizza
        np.testing.assert_array_equal(right[bottle], left[bottle] * [1, -1, 1])
    assert abs(left["tomato"][0] - 0.34) <= 0.015 and abs(left["tomato"][1] - 0.43) <= 0.015


def test_a_scene_without_a_teaching_layout_teaches_on_the_worlds_layout() -> None:
    text = (
        "[areas.a]\nmin_m=[0.3,-0.2]\nmax_m=[0.6,0.2]\n[arms.left]\nhome_m=[0,0,0]\n"
        "[objects.cup]\nareas=['a']\nshape='cylinder'\nradius_m=0.03\nheight_m=0.1\n"
    )
    scene = scene_from_text(text)
    for seed in (0, 4):
        np.testing.assert_array_equal(
            teaching_positions(scene, "left", seed)["cup"], draw_positions(scene, seed)["cup"]
        )
    with pytest.raises(InputError, match="unknown arm 'right'"):
        teaching_positions(scene, "right", 0)

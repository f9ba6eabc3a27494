"""Seeded layouts keep every object in its area, apart from the others, and reproducible."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sas.errors import InputError
from sas.sim.layout import (
    AREAS,
    BOTTLES,
    MIN_BOTTLE_SEPARATION_M,
    PIZZA,
    PIZZA_RADIUS_M,
    draw_object_positions,
    overlaps,
    resting_height_m,
)


@given(st.integers(0, 2**32 - 1))
def test_drawn_layouts_respect_the_areas(seed: int) -> None:
    positions = draw_object_positions(seed)
    assert set(positions) == {PIZZA, *BOTTLES}
    assert AREAS["central"].contains(positions[PIZZA])
    sides = [
        "left" if AREAS["left"].contains(positions[b]) else "right"
        for b in BOTTLES
        if AREAS["left"].contains(positions[b]) or AREAS["right"].contains(positions[b])
    ]
    assert sorted(sides) == ["left", "left", "right", "right"]
    for i, a in enumerate(BOTTLES):
        assert positions[a][2] == pytest.approx(resting_height_m(a))
        assert np.linalg.norm(positions[a][:2] - positions[PIZZA][:2]) > PIZZA_RADIUS_M + 0.03
        for b in BOTTLES[i + 1 :]:
            assert np.linalg.norm(positions[a][:2] - positions[b][:2]) >= MIN_BOTTLE_SEPARATION_M


@given(st.integers(0, 2**32 - 1))
def test_same_seed_same_layout(seed: int) -> None:
    first, second = draw_object_positions(seed), draw_object_positions(seed)
    for name in first:
        np.testing.assert_array_equal(first[name], second[name])


def test_bottles_can_be_sent_to_one_side() -> None:
    positions = draw_object_positions(3, {b: "left" for b in BOTTLES})
    assert all(AREAS["left"].contains(positions[b]) for b in BOTTLES)


def test_a_bottle_cannot_go_to_the_central_area() -> None:
    with pytest.raises(InputError, match="left or right"):
        draw_object_positions(0, {"oil": "central"})


def test_overlap_is_detected() -> None:
    placed = {PIZZA: np.array([0.45, 0.0, 0.755])}
    assert overlaps("oil", np.array([0.45, 0.14, 0.84]), placed)
    assert not overlaps("oil", np.array([0.45, 0.16, 0.84]), placed)

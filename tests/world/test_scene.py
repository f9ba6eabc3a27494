"""Scenes as data: the shipped pizza scene, seeded placements, validation errors."""

from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sas.errors import InputError
from sas.resources import shipped_ltm
from sas.world.scene import (
    MoveTarget,
    draw_positions,
    load_scene,
    scene_from_data,
    scene_from_text,
    scene_to_data,
)

PIZZA = load_scene(shipped_ltm("pizza.scene.toml"))


def test_shipped_scene_has_the_paper_layout() -> None:
    assert set(PIZZA.areas) == {"left", "central", "right"}
    assert PIZZA.areas["central"].min_m == (0.35, -0.12)
    assert PIZZA.areas["left"].max_m == (0.55, 0.45)
    assert PIZZA.table_height_m == 0.75
    assert PIZZA.objects["pizza"].areas == ("central",)
    for arm in PIZZA.arms.values():
        assert set(arm.reaches) == set(PIZZA.areas)
    assert PIZZA.actions["place"].moves_to is MoveTarget.ORIGIN
    assert PIZZA.actions["take"].adds == ("{A}.{O}.taken",)


@given(st.integers(0, 2**32 - 1))
def test_positions_lie_in_allowed_areas_with_capacity(seed: int) -> None:
    positions = draw_positions(PIZZA, seed)
    counts = dict.fromkeys(PIZZA.areas, 0)
    for name, position in positions.items():
        area = PIZZA.area_of(position)
        assert area in PIZZA.objects[name].areas
        assert position[2] == PIZZA.table_height_m
        counts[area] += 1
    for name, count in counts.items():
        capacity = PIZZA.areas[name].capacity
        assert capacity is None or count <= capacity


@given(st.integers(0, 2**32 - 1))
def test_same_seed_same_positions(seed: int) -> None:
    first, second = draw_positions(PIZZA, seed), draw_positions(PIZZA, seed)
    assert all(np.array_equal(first[n], second[n]) for n in first)


def test_different_seeds_move_objects() -> None:
    layouts = {tuple(np.round(draw_positions(PIZZA, s)["tomato"], 6)) for s in range(20)}
    assert len(layouts) == 20


def test_data_round_trip() -> None:
    assert scene_from_data(scene_to_data(PIZZA)) == PIZZA


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("speed_m_s = 1\n[arms.left]\nhome_m = [0, 0]\n", "arms.left.home_m: must be a list of 3"),
        ("[arms.left\n", "not valid TOML"),
        (
            "[areas.a]\nmin_m=[0,0]\nmax_m=[1,1]\n[arms.left]\nhome_m=[0,0,0]\nreaches=['b']\n",
            "unknown area 'b'",
        ),
        (
            "[arms.left]\nhome_m=[0,0,0]\nreaches=[]\n[objects.x]\nareas=['nowhere']\n",
            "unknown area 'nowhere'",
        ),
        (
            "speed_m_s = 0\n[arms.left]\nhome_m=[0,0,0]\nreaches=[]\n",
            "speed_m_s: must be in [0.001, 100], not 0",
        ),
        ("", "no [arms.*] table"),
        (
            "[arms.left]\nhome_m=[0,0,0]\nreaches=[]\n[actions.grasp]\ncloses='yes'\n",
            "actions.grasp.closes: must be true or false, not 'yes'",
        ),
        (
            "[arms.left]\nhome_m=[0,0,0]\nreaches=[]\n[actions.noa]\nholding_targets=['p']\n",
            "holding target 'p' is no object",
        ),
        (
            "at_m = -1\n[arms.left]\nhome_m=[0,0,0]\nreaches=[]\n",
            "at_m: must be in [0, 10], not -1",
        ),
        ("[arms.left]\nhome_m=[0,0,0]\n[actions.foa]\nmoves_to='away'\n", "must be one of target"),
        # numbers that are not numbers, or out of range
        (
            "speed_m_s = nan\n[arms.left]\nhome_m=[0,0,0]\n",
            "speed_m_s: must be a finite number, not nan",
        ),
        (
            "[arms.left]\nhome_m=[0,0,0]\n[actions.take]\nduration_s = inf\n",
            "actions.take.duration_s: must be a finite number, not inf",
        ),
        ("[arms.left]\nhome_m=[0,-inf,0]\n", "arms.left.home_m[1]: must be a finite number"),
        ("hover_m = 1e999\n[arms.left]\nhome_m=[0,0,0]\n", "hover_m: must be a finite number"),
        ("at_m = 99999999999999999999999\n[arms.left]\nhome_m=[0,0,0]\n", "at_m: must be in"),
        ("at_m = true\n[arms.left]\nhome_m=[0,0,0]\n", "at_m: must be a number, not true"),
        (
            "[arms.left]\nhome_m=[0,0,0]\n[areas.a]\nmin_m=[0,0]\nmax_m=[1,1]\ncapacity=-1\n",
            "capacity: must be between 0",
        ),
        ("[arms.left]\nhome_m=[0,0,0]\nfacts='x'\n", "arms.left.facts: must be a list of strings"),
        ("arms = 3\n", "arms: must be a table, not 3"),
        # unknown keys: a typo must not fall back to a default
        ("speed_ms = 1\n[arms.left]\nhome_m=[0,0,0]\n", "unknown key speed_ms (known: "),
        (
            "[arms.left]\nhome_m=[0,0,0]\nreach=['a']\n",
            "arms.left: unknown key reach (known: facts",
        ),
        ("[arms.left]\nhome_m=[0,0,0]\n[actions.take]\nduraton_s=1\n", "actions.take: unknown key"),
    ],
)
def test_malformed_scenes_are_input_errors(text: str, message: str) -> None:
    with pytest.raises(InputError, match=re.escape(message)):
        scene_from_text(text, "bad.scene.toml")


def test_missing_scene_file() -> None:
    with pytest.raises(InputError, match="cannot read scene file"):
        load_scene("/nonexistent/x.scene.toml")


@pytest.mark.parametrize("kind", ["latin", "loop", "fifo", "big"])
def test_scene_files_that_are_not_what_they_claim(tmp_path: Path, kind: str) -> None:
    path = tmp_path / "s.scene.toml"
    expected = {
        "latin": "s.scene.toml:2: not valid UTF-8 (byte 0xe9)",
        "loop": "Too many levels of symbolic links",
        "fifo": "not a regular file",
        "big": "is larger than the limit of 1.0 MiB",
    }[kind]
    if kind == "latin":
        path.write_bytes(b"speed_m_s = 0.2\n# caf\xe9\n")
    elif kind == "loop":
        path.symlink_to(path.name)
    elif kind == "fifo":
        os.mkfifo(path)
    else:
        path.write_text("# padding\n" * 120_000)
    with pytest.raises(InputError, match=re.escape(expected)):
        load_scene(path)

"""Teaching scene files and the teaching world's facts."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from sas.errors import InputError
from sas.teaching.scene import TeachingScene, read_scene, write_scene
from sas.teaching.world import TeachingWorld


def test_scene_round_trip(tmp_path: Path) -> None:
    scene = TeachingScene({"pizza": (0.45, 0.0, 0.755)}, {"left": (0.25, 0.3, 0.95)})
    write_scene(tmp_path / "s.json", scene)
    assert read_scene(tmp_path / "s.json") == scene


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[]", "not a sas teaching scene"),
        ('{"format": "sas-teaching-scene", "version": 9}', "version 9"),
        ('{"format": "sas-teaching-scene", "version": 1, "objects": {"a": [1, 2]}, '
         '"home_m": {"left": [0, 0, 0]}}', "objects 'a' must be [x, y, z]"),
        ("{", "not a JSON scene file"),
    ],
)  # fmt: skip
def test_bad_scene_files(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "bad.json"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(InputError, match=re.escape(message)):
        read_scene(path)


def test_a_grasped_object_follows_the_hand_and_stays_where_released() -> None:
    world = TeachingWorld({"cup": (1.0, 0.0, 0.0), "pizza": (0.0, 1.0, 0.0)}, arms=("left",))
    assert world.facts() == {"left.hand.free"}
    world.move_hand("left", 0.0, (0.9, 0.0, 0.0))
    world.grasp("left", "cup")
    assert world.facts() == {"left.cup.taken"}
    world.move_hand("left", 1.0, (0.5, 0.5, 0.5))
    np.testing.assert_allclose(world.position("cup"), [0.6, 0.5, 0.5])
    world.release("left")
    world.move_hand("left", 2.0, (0.0, 0.0, 0.0))
    np.testing.assert_allclose(world.position("cup"), [0.6, 0.5, 0.5])
    assert world.facts() == {"left.hand.free"}


def test_a_bottle_tilted_over_the_pizza_for_a_second_is_used_at_the_next_event() -> None:
    """The pizza scene's ``{O}.used``: poured_onto(O, pizza), for_s = 1, on the demonstrated
    hand's pose (the bottle turns with the hand from its pose at the grasp)."""
    world = TeachingWorld({"tomato": (0.4, 0.3, 0.84), "pizza": (0.45, 0.0, 0.755)}, ("left",))
    world.move_hand("left", 0.0, (0.4, 0.3, 0.84), np.eye(3))
    world.grasp("left", "tomato")
    angle = np.radians(112.0)
    tilted = np.array(
        [[1.0, 0.0, 0.0], [0.0, np.cos(angle), -np.sin(angle)], [0.0, np.sin(angle), np.cos(angle)]]
    )
    for k in range(13):  # 1.2 s at 10 Hz over the pizza, tilted
        world.move_hand("left", 1.0 + k / 10, (0.45, 0.04, 0.83), tilted)
    assert world.facts() == {"left.tomato.taken"}  # read at events only
    world.observe()
    assert world.facts() == {"left.tomato.taken", "tomato.used"}
    world.release("left")
    assert world.facts() == {"left.hand.free", "tomato.used"}


def test_a_short_or_upright_hold_over_the_pizza_pours_nothing() -> None:
    for angle_deg, hold_s in ((112.0, 0.8), (60.0, 2.0)):
        world = TeachingWorld({"tomato": (0.4, 0.3, 0.84), "pizza": (0.45, 0.0, 0.755)}, ("left",))
        world.move_hand("left", 0.0, (0.4, 0.3, 0.84), np.eye(3))
        world.grasp("left", "tomato")
        world.move_hand("left", 0.9, (0.45, 0.04, 0.83), np.eye(3))  # over it, upright
        angle = np.radians(angle_deg)
        c, s = np.cos(angle), np.sin(angle)
        tilted = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
        for k in range(round(hold_s * 10) + 1):
            world.move_hand("left", 1.0 + k / 10, (0.45, 0.04, 0.83), tilted)
        world.observe()
        assert "tomato.used" not in world.facts()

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
    world = TeachingWorld({"cup": (1.0, 0.0, 0.0), "plate": (0.0, 1.0, 0.0)}, arms=("left",))
    assert world.facts() == {"left.hand.free"}
    world.move_hand("left", 0.0, (0.9, 0.0, 0.0))
    world.grasp("left", "cup")
    assert world.facts() == {"left.cup.taken"}
    world.move_hand("left", 1.0, (0.5, 0.5, 0.5))
    np.testing.assert_allclose(world.position("cup"), [0.6, 0.5, 0.5])
    world.release("left")
    world.move_hand("left", 2.0, (0.0, 0.0, 0.0))
    np.testing.assert_allclose(world.position("cup"), [0.6, 0.5, 0.5])
    world.mark_used("cup")
    assert world.facts() == {"left.hand.free", "cup.used"}

"""The teaching world evaluates a scene's own bindings on the demonstrated hand: a cup carried
into a bin and a block stacked on another make ``cup.in.bin`` and ``blue.on.red`` true at the
release, as a task's postconditions need while its demonstration is bound."""

from __future__ import annotations

import tomllib

import numpy as np

from sas.io.typed import Fields
from sas.predicates.binding import read_bindings
from sas.predicates.state import Geometry, ShapeKind
from sas.scene import scene_from_text
from sas.teaching.world import TeachingWorld

BINDINGS = """
[facts."{A}.hand.free"]
predicate = "hand_free"

[facts."{A}.holds.{O}"]
predicate = "held"

[facts."{O}.on.{S}"]
predicate = "on"

[facts."{O}.in.{C}"]
predicate = "inside"
"""

GEOMETRIES = {
    "cup": Geometry.cylinder(0.03, 0.10),
    "bin": Geometry.container((0.30, 0.20, 0.12), wall_m=0.01),
    "red": Geometry.box((0.05, 0.05, 0.05)),
    "blue": Geometry.box((0.05, 0.05, 0.05)),
}
START = {
    "cup": (0.40, 0.30, 0.80),
    "bin": (0.45, -0.30, 0.81),
    "red": (0.55, 0.0, 0.775),
    "blue": (0.35, 0.10, 0.775),
}


def world() -> TeachingWorld:
    facts = read_bindings(Fields(tomllib.loads(BINDINGS), "t.scene.toml").table("facts"))
    return TeachingWorld(START, ("left",), facts, GEOMETRIES)


def carry(taught: TeachingWorld, name: str, to: tuple[float, float, float], t0: float) -> float:
    """Reach ``name``, grasp it at its centre, carry it in a straight line to ``to`` at 50 Hz
    (the hand turns not at all), release it; the time at the end."""
    start = np.array(taught.position(name))
    taught.move_hand("left", t0, start, np.eye(3))
    taught.grasp("left", name)
    steps = 50
    for k in range(1, steps + 1):
        point = start + k / steps * (np.array(to) - start)
        taught.move_hand("left", t0 + k / 50, point, np.eye(3))
    assert f"left.holds.{name}" in taught.facts()
    taught.release("left")
    for k in range(1, 6):  # the hand withdraws upwards
        taught.move_hand(
            "left", t0 + 1 + k / 50, np.array(to) + np.array([0.0, 0.0, 0.02 * k]), np.eye(3)
        )
    return t0 + 1.2


def test_a_cup_put_in_the_bin_and_a_block_stacked_make_their_facts_true() -> None:
    taught = world()
    assert taught.facts() == {"left.hand.free"}
    t = carry(taught, "cup", (0.47, -0.31, 0.80), 0.0)
    assert taught.facts() == {"left.hand.free", "cup.in.bin"}
    carry(taught, "blue", (0.552, 0.003, 0.8255), t)  # on red: 0.5 mm above its top
    assert taught.facts() == {"left.hand.free", "cup.in.bin", "blue.on.red"}


def test_an_object_let_go_beside_or_above_its_target_is_not_on_or_in_it() -> None:
    taught = world()
    t = carry(taught, "cup", (0.65, -0.30, 0.80), 0.0)  # beyond the bin's wall
    carry(taught, "blue", (0.55, 0.0, 0.86), t)  # 3.5 cm above red: not resting on it
    assert taught.facts() == {"left.hand.free"}


SCENE = """
[areas.left]
min_m = [0.30, 0.15]
max_m = [0.60, 0.45]

[areas.right]
min_m = [0.30, -0.45]
max_m = [0.60, -0.15]

[arms.left]
home_m = [0.25, 0.30, 0.95]
reaches = ["left", "right"]

[objects.cup]
areas = ["left"]
shape = "cylinder"
radius_m = 0.03
height_m = 0.10

[objects.bin]
areas = ["right"]
shape = "container"
size_m = [0.30, 0.20, 0.12]
wall_m = 0.01
free = false

[facts."{O}.in.{C}"]
predicate = "inside"

[facts."{O}.over.{R}"]
predicate = "in_area"

[facts."{A}.holds.{O}"]
predicate = "held"
"""


def test_the_teaching_world_of_a_scene_takes_its_bindings_shapes_and_areas() -> None:
    scene = scene_from_text(SCENE, "cup.scene.toml")
    taught = TeachingWorld.of_scene(scene, {"cup": START["cup"], "bin": START["bin"]}, ("left",))
    assert taught.geometry("bin").kind is ShapeKind.CONTAINER
    taught.observe()
    assert taught.facts() == {"cup.over.left", "bin.over.right"}
    carry(taught, "cup", (0.47, -0.31, 0.80), 0.0)
    assert taught.facts() == {"cup.in.bin", "cup.over.right", "bin.over.right"}

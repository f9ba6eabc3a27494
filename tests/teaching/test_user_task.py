"""A user's own task, written here (not shipped): four objects, a slide that is no pick and
place, a cup put into a tray, its own scene with the verbs' templates. It is taught by the
synthetic teacher with a script derived from the task and run in the symbolic world through
the public API alone, so no library change is needed for a task of one's own."""

from __future__ import annotations

from pathlib import Path

import pytest

from sas.cli.main import main
from sas.language.printer import term_str
from sas.ltm import load_ltm
from sas.teaching.teach import teach_task

SCHEMA = """\
% A user's own task: slide a cube up to a block, then put a cup in a tray.
arms left, right.
objects tray, block, cube, cup.

schema(serve, <
    (nudge(A,cube,block), true),
    (store(A,cup,tray), cube.near.block)
>, cube.near.block & cup.in.tray & !left.cup.taken & !right.cup.taken
   & !left.cube.taken & !right.cube.taken).

schema(nudge(A,O,T), <
    (subtask(A,push,O,T), A.hand.free)
>, O.near.T & A.hand.free).

schema(store(A,O,C), <
    (subtask(A,take,O), A.hand.free),
    (subtask(A,put,O,C), A.O.taken)
>, O.in.C & A.hand.free).

schema(subtask(A,take,O), <>, A.O.taken).
schema(subtask(A,push,O,T), <>, O.near.T & A.hand.free, uses(T)).
schema(subtask(A,put,O,C), <>, O.in.C & A.hand.free, uses(C)).
"""

SCENE = """\
[areas.left]
min_m = [0.35, 0.22]
max_m = [0.55, 0.45]
[areas.middle]
min_m = [0.35, -0.2]
max_m = [0.55, 0.2]
[areas.right]
min_m = [0.35, -0.45]
max_m = [0.55, -0.22]

[arms.left]
home_m = [0.25, 0.30, 0.95]
facts = ["{A}.hand.free"]
[arms.right]
home_m = [0.25, -0.30, 0.95]
facts = ["{A}.hand.free"]

[objects.tray]
at_m = [0.45, -0.06]
shape = "container"
size_m = [0.12, 0.12, 0.08]
wall_m = 0.006
free = false
[objects.block]
at_m = [0.45, 0.12]
shape = "box"
size_m = [0.05, 0.05, 0.05]
free = false
[objects.cube]
areas = ["left", "right"]
shape = "box"
size_m = [0.05, 0.05, 0.05]
density_kg_m3 = 500
[objects.cup]
areas = ["left", "right"]
shape = "cylinder"
radius_m = 0.03
height_m = 0.09
density_kg_m3 = 500

[actions.take]
template = "grasp"
adds = ["{A}.{O}.taken"]
removes = ["{A}.hand.free"]
[actions.push]
template = { motion = "slide", gap_m = 0.02 }
adds = ["{O}.near.{T}"]
[actions.put]
template = "place_into"
adds = ["{O}.in.{T}", "{A}.hand.free"]
removes = ["{A}.{O}.taken"]

[facts."{A}.hand.free"]
predicate = "hand_free"
[facts."{A}.{O}.taken"]
predicate = "held"
[facts."{O}.near.{T}"]
predicate = "near"
[facts."{O}.in.{C}"]
predicate = "inside"

[teaching.left]
jitter_m = 0.01
places = { tray = [0.45, -0.06], block = [0.45, 0.12], cube = [0.36, 0.33], cup = [0.54, 0.40] }
[teaching.right]
mirror = "left"
"""


@pytest.fixture(scope="module")
def learned(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("serve")
    (folder / "serve.schema").write_text(SCHEMA, encoding="utf-8")
    (folder / "serve.scene.toml").write_text(SCENE, encoding="utf-8")
    return teach_task(folder / "taught", folder / "serve.schema", "serve", teach_seed=0)


def test_every_leaf_is_learned_for_each_arm(learned: Path) -> None:
    ltm = load_ltm(learned)
    taught = {term_str(p.task.args[0]) for p in ltm.primitives}  # segment(LEAF, k)
    assert taught == {
        f"subtask({arm},{leaf})"
        for arm in ("left", "right")
        for leaf in ("push,cube,block", "take,cup", "put,cup,tray")
    }
    assert learned.with_name("learned.scene.toml").read_text(encoding="utf-8") == SCENE


@pytest.mark.parametrize("arms", ["both", "left", "right"])
def test_the_learned_task_checks_and_runs_to_done(
    learned: Path, arms: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["check", str(learned)]) == 0
    assert main(["run", str(learned), "--task", "serve", "--arms", arms]) == 0
    assert "done in" in capsys.readouterr().out

"""Your own task on the robot: write a task and its scene, teach it, run it in MuJoCo.

Nothing here is the pizza's, and nothing in sas is changed for it: the script writes a small
task of its own (a cube stacked on a block, then a ball dropped into a tray) and the scene it
happens in (shapes, sizes, masses, where each object stands, what each verb does and how the
synthetic teacher demonstrates it, which predicate makes each fact true). The synthetic teacher
demonstrates it with each arm, from a script derived from the task itself; the learned LTM then
runs in MuJoCo, and each run is judged from the physics: the cube resting on the block, the
ball inside the tray, everything at rest, nothing held (:mod:`sas.sim.outcome`).

``python examples/own_task_on_robot.py --out DIR``: both arms and one arm, three scenes each.
``--fast``: one scene, both arms.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")  # offscreen MuJoCo, before it is imported

import argparse
import sys
import tempfile
from pathlib import Path

from sas.experiment.task_table import task_config
from sas.experiment.trial import Condition, run_trial
from sas.teaching.teach import teach_task

TASK = """\
% Stack the cube on the block, then drop the ball into the tray.
arms left, right.
objects block, cube, tray, ball.

schema(tidy_up, <
    (stack(A,cube,block), true),
    (store(A,ball,tray), cube.on.block)
>, cube.on.block & ball.in.tray & !left.cube.taken & !right.cube.taken
   & !left.ball.taken & !right.ball.taken).

schema(stack(A,O,T), <
    (subtask(A,take,O), A.hand.free),
    (subtask(A,put,O,T), A.O.taken)
>, O.on.T & A.hand.free).

schema(store(A,O,C), <
    (subtask(A,take,O), A.hand.free),
    (subtask(A,drop,O,C), A.O.taken)
>, O.in.C & A.hand.free).

schema(subtask(A,take,O), <>, A.O.taken).
schema(subtask(A,put,O,T), <>, O.on.T & A.hand.free, uses(T)).
schema(subtask(A,drop,O,C), <>, O.in.C & A.hand.free, uses(C)).
"""

SCENE = """\
# The robot's base frame: x forward, left arm on +y; metres, kilograms.
[areas.left]               # while both arms work, an area named after an arm is its own
min_m = [0.35, 0.2]
max_m = [0.55, 0.45]
capacity = 1               # the cube and the ball are dealt one to each side
[areas.middle]
min_m = [0.35, -0.18]
max_m = [0.55, 0.18]
[areas.right]
min_m = [0.35, -0.45]
max_m = [0.55, -0.2]
capacity = 1

[arms.left]
home_m = [0.25, 0.30, 0.95]
facts = ["{A}.hand.free"]
[arms.right]
home_m = [0.25, -0.30, 0.95]
facts = ["{A}.hand.free"]

[objects.block]            # fixed: what the cube is stacked on
at_m = [0.45, 0.08]
shape = "box"
size_m = [0.07, 0.07, 0.06]
free = false
colour = [0.3, 0.3, 0.8]
[objects.tray]             # fixed: an open box the ball goes into
at_m = [0.45, -0.09]
shape = "container"
size_m = [0.14, 0.14, 0.07]
wall_m = 0.008
free = false
colour = [0.6, 0.6, 0.6]
[objects.cube]
areas = ["left", "right"]
shape = "box"
size_m = [0.05, 0.05, 0.05]
density_kg_m3 = 500
colour = [0.9, 0.2, 0.1]
[objects.ball]
areas = ["left", "right"]
shape = "sphere"
radius_m = 0.025
density_kg_m3 = 500
friction = [1.0, 0.02, 0.01]
colour = [0.9, 0.7, 0.1]

# What each verb does in the symbolic world, and how the synthetic teacher demonstrates it.
[actions.take]
template = "grasp"
adds = ["{A}.{O}.taken"]
removes = ["{A}.hand.free"]
[actions.put]
template = "place_on"
adds = ["{O}.on.{T}", "{A}.hand.free"]
removes = ["{A}.{O}.taken"]
[actions.drop]
template = "place_into"
adds = ["{O}.in.{T}", "{A}.hand.free"]
removes = ["{A}.{O}.taken"]

# Which predicate makes each fact true on the physics and in the teaching world.
[facts."{A}.hand.free"]
predicate = "hand_free"
[facts."{A}.{O}.taken"]
predicate = "held"
[facts."{O}.on.{T}"]
predicate = "on"
[facts."{O}.in.{C}"]
predicate = "inside"

# Where the objects stand while the left arm demonstrates; the right arm's is its mirror.
[teaching.left]
jitter_m = 0.01
places = { block = [0.45, 0.08], tray = [0.45, -0.09], cube = [0.36, 0.33], ball = [0.54, 0.36] }
[teaching.right]
mirror = "left"
"""


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", help="folder for the task, its scene and the learned LTM")
    parser.add_argument("--seed", type=int, default=500, help="first scene seed (500)")
    parser.add_argument("--fast", action="store_true", help="one scene, both arms only")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(args.out or scratch)
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "tidy_up.schema").write_text(TASK, encoding="utf-8")
        (folder / "tidy_up.scene.toml").write_text(SCENE, encoding="utf-8")
        learned = teach_task(folder / "taught", folder / "tidy_up.schema", teach_seed=0)
        print(f"taught {learned} (and its scene beside it)")
        config = task_config(learned, None, max_time_s=120.0)
        conditions = (Condition.DUAL,) if args.fast else (Condition.DUAL, Condition.SINGLE)
        seeds = range(args.seed, args.seed + (1 if args.fast else 3))
        failed = 0
        for condition in conditions:
            for seed in seeds:
                result = run_trial(config, condition, seed)
                verdict = "success" if result.success else f"failed: {result.failure_reason}"
                print(
                    f"{condition.value}-arm, scene {seed}, arms {'+'.join(result.arms)}: "
                    f"{verdict} in {result.time_s:.1f} s of world time"
                )
                failed += not result.success
        return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

"""Run a learned task on the simulated robot in MuJoCo, filmed with each arm's subtask on it.

Teaches the pizza from the synthetic teacher (as ``examples/teach_synthetic.py``), then runs the
learned LTM in the MuJoCo kitchen: contention winners start on their arms as learned primitives
(linear DS / DMP stepped at 100 Hz in their target's frame, whole-body IK, physics grasps and
pours), and what the executive reads (``left.tomato.taken``, ``tomato.used``) comes from the
physics. Every fourth control step (tenth with ``--fast``) is rendered, captioned with each
arm's current subtask (:mod:`sas.viz.overlay`), into ``robot.mp4``; the run's trace goes to
``robot.jsonl`` (replay it with ``sas replay``, draw it with ``sas timeline``: neither needs
MuJoCo).

``python examples/run_on_robot.py --out DIR``: both arms, the whole pizza. ``--fast``: the left
arm only, one topping, a small video.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")  # offscreen rendering, before MuJoCo is imported

import argparse
import sys
import tempfile
from pathlib import Path

from sas.executive import Executive, ExecutiveConfig, RunStatus, run_until_done
from sas.language.parser import parse_task
from sas.ltm import LTM, load_ltm
from sas.resources import shipped_ltm
from sas.scene import load_scene
from sas.sim.mujoco_world import MujocoWorld
from sas.sim.render import VideoWriter
from sas.sim.video import subtask_of
from sas.teaching.teach import teach_synthetic_ltm
from sas.trace import TraceWriter, trace_header
from sas.viz.overlay import caption_lines, overlay_text
from sas.world.factory import WorldRequest, make_world


def learned_pizza(folder: Path, arms: tuple[str, ...], script: str | None = None) -> LTM:
    """Teach the pizza to ``arms`` from the synthetic teacher demonstrating ``script`` (default:
    every topping); the learned LTM, loaded."""
    base = load_ltm(shipped_ltm("pizza.schema"))
    return load_ltm(teach_synthetic_ltm(base, parse_task("pizza"), arms, folder, script=script))


def subtask(task: str | None) -> str | None:
    """The subtask a running learned segment belongs to (``None`` for an idle arm)."""
    return None if task is None else subtask_of(task)


def film(world: MujocoWorld, video: VideoWriter, every: int, size: tuple[int, int]) -> None:
    """Add a captioned frame to ``video`` every ``every`` control steps of ``world``."""
    steps = iter(range(10**9))

    def observe(observed: MujocoWorld) -> None:
        if next(steps) % every:
            return
        frame = observed.kitchen.render(width=size[0], height=size[1])
        running = {arm: subtask(observed.running_task(arm)) for arm in observed.arms}
        video.append(overlay_text(frame, caption_lines(observed.time_s(), running)))

    world.add_observer(observe)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", help="folder for robot.mp4 and robot.jsonl (default: temporary)")
    parser.add_argument("--seed", type=int, default=1, help="object layout (1)")
    parser.add_argument("--fast", action="store_true", help="left arm, one topping, small video")
    args = parser.parse_args(argv)
    arms = ("left",) if args.fast else ("left", "right")
    task = "add(left,tomato)" if args.fast else "pizza"
    size = (320, 240) if args.fast else (640, 480)
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(args.out or scratch)
        folder.mkdir(parents=True, exist_ok=True)
        script = "take tomato, pour on pizza, put it back" if args.fast else None
        ltm = learned_pizza(folder, arms, script)
        scene = load_scene(shipped_ltm("pizza.scene.toml"))
        world = make_world("mujoco", WorldRequest(ltm, scene, args.seed, arms))
        assert isinstance(world, MujocoWorld)
        executive = Executive(ltm, world, ExecutiveConfig(arms=arms), task)
        header = trace_header(executive, "mujoco", args.seed, scene)
        every = 10 if args.fast else 4
        with VideoWriter(folder / "robot.mp4", 1.0 / (every * world.control_period_s)) as video:
            film(world, video, every, size)
            with TraceWriter(folder / "robot.jsonl", header) as trace:
                result = run_until_done(executive, executive.config.period_s, on_report=trace.write)
                trace.close(result)
        world.kitchen.close()
        print(
            f"{task} on the robot: {result.status.value} in {result.time_s:.1f} s of world time, "
            f"{video.frames_written} frames filmed"
        )
        return 0 if result.status is RunStatus.DONE else 1


if __name__ == "__main__":
    sys.exit(main())

"""The shipped synthetic human teacher: demonstrations without a motion capture suit.

From a scene (object positions in the robot base frame, the objects' shapes and the verbs'
motion templates) and a script per arm such as ``"take tomato, pour on pizza, put it back"``
(:mod:`sas.teaching.script`; :mod:`sas.teaching.derive` derives one from a task), the teacher
produces
what a person in an Xsens suit would: 11 body parts at 100 Hz written as an MVNX file, plus the
commands (events file) and the scene, so that teaching from it goes through the real reader,
Eq. (1) and the arm managers. It plans the robot hand's path (:mod:`sas.teaching.plan`) and
performs it with a human body of its own (:mod:`sas.teaching.human`). A task with two-arm
leaves is demonstrated with both hands in one session (:func:`teach_synthetic_two_hands`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sas.errors import InputError
from sas.scene import Scene
from sas.teaching.derive import HandStep
from sas.teaching.events import write_events
from sas.teaching.human import HumanBody, human_tracks
from sas.teaching.mvnx_writer import write_mvnx
from sas.teaching.pair_plan import plan_two_hands
from sas.teaching.plan import FRAME_RATE_HZ, PlannedMotion, plan_session
from sas.teaching.retarget import RobotGeometry
from sas.teaching.scene import TeachingScene, teaching_scene, write_scene
from sas.teaching.script import ScriptStep, pizza_script


@dataclass(frozen=True, eq=False)
class SyntheticSession:
    """What the synthetic teacher produced: the files, the plan behind them, the body used."""

    arm: str
    seed: int
    scene: TeachingScene
    body: HumanBody
    plan: PlannedMotion
    mvnx_path: Path
    events_path: Path
    scene_path: Path


def teach_synthetic(
    arm: str,
    out_dir: str | Path,
    seed: int = 0,
    script: str | Sequence[ScriptStep] | None = None,
    scene: TeachingScene | None = None,
    geometry: RobotGeometry | None = None,
    task_scene: Scene | None = None,
) -> SyntheticSession:
    """Demonstrate ``script`` (its text or steps; default: the scene's script for ``arm``, the
    whole pizza in the pizza's scene) with ``arm`` in ``task_scene`` (the task's scene model:
    shapes, verbs' templates; default: the pizza's); write MVNX and events. A task's script
    can be derived from the task (:func:`sas.teaching.derive.derive_script`).

    Files: ``<out_dir>/synthetic_<arm>_<seed>.mvnx``, ``.events.jsonl`` and ``.scene.json``.
    """
    scene = scene or teaching_scene(arm, seed, task_scene)
    geometry = geometry or RobotGeometry.paper_rodyman()
    if not script:
        script = task_scene.teaching_script(arm) if task_scene is not None else pizza_script()
    if not script:
        raise InputError(
            f"no script for the {arm} arm: the scene gives none; give one, or derive it from "
            f"the task (sas.teaching.derive.derive_script)"
        )
    plan = plan_session(arm, script, scene, seed, task_scene=task_scene)
    rng = np.random.default_rng([seed, 2])
    body = HumanBody.draw(rng)
    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    mvnx_path = folder / f"synthetic_{arm}_{seed}.mvnx"
    events_path = folder / f"synthetic_{arm}_{seed}.events.jsonl"
    write_mvnx(mvnx_path, FRAME_RATE_HZ, human_tracks(plan, geometry, body, rng))
    write_events(events_path, plan.commands)
    scene_path = folder / f"synthetic_{arm}_{seed}.scene.json"
    write_scene(scene_path, scene)
    return SyntheticSession(arm, seed, scene, body, plan, mvnx_path, events_path, scene_path)


def teach_synthetic_two_hands(
    out_dir: str | Path,
    steps: Sequence[HandStep],
    task_scene: Scene,
    seed: int = 0,
    scene: TeachingScene | None = None,
    geometry: RobotGeometry | None = None,
) -> SyntheticSession:
    """Demonstrate a two-hand script (:func:`sas.teaching.derive.derive_two_hand_script`) with
    both hands in ONE session in ``task_scene`` (:mod:`sas.teaching.pair_plan`); write one MVNX
    file holding both hands, its events and its scene.

    Files: ``<out_dir>/synthetic_both_<seed>.mvnx``, ``.events.jsonl`` and ``.scene.json``; the
    session's ``arm`` is ``"both"``.
    """
    arms = tuple(task_scene.arms)
    scene = scene or teaching_scene(arms[0], seed, task_scene)
    geometry = geometry or RobotGeometry.paper_rodyman()
    plan = plan_two_hands(steps, scene, seed, task_scene)
    rng = np.random.default_rng([seed, 2])
    body = HumanBody.draw(rng)
    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    stem = folder / f"synthetic_both_{seed}"
    mvnx_path, events_path = stem.with_suffix(".mvnx"), stem.with_suffix(".events.jsonl")
    write_mvnx(mvnx_path, FRAME_RATE_HZ, human_tracks(plan, geometry, body, rng))
    write_events(events_path, plan.commands)
    scene_path = stem.with_suffix(".scene.json")
    write_scene(scene_path, scene)
    return SyntheticSession("both", seed, scene, body, plan, mvnx_path, events_path, scene_path)

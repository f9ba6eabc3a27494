"""A small learned LTM for the execution tests, taught here by the real teaching pipeline.

The shipped synthetic teacher demonstrates one topping (take it, pour it on the pizza, put it
back) with one arm; the demonstration goes through the MVNX reader, retargeting, the arm
manager's segmentation, learning and binding, and the learned LTM is written next to the
shipped pizza scene. A run of ``add(ARM,TOPPING)`` on it takes about ten simulated seconds.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from sas.language.parser import parse_task
from sas.ltm import load_ltm
from sas.resources import shipped_ltm
from sas.scene import draw_positions, load_scene
from sas.teaching.teach import teach_synthetic_ltm

PIZZA_SCENE = load_scene(shipped_ltm("pizza.scene.toml"))


def teach_topping(folder: Path, arm: str = "left", topping: str = "tomato", seed: int = 0) -> Path:
    """Teach ``topping`` to ``arm`` into ``folder/learned.schema``; returns its path."""
    base = load_ltm(shipped_ltm("pizza.schema"))
    script = f"take {topping}, pour on pizza, put it back"
    schema = teach_synthetic_ltm(base, parse_task("pizza"), [arm], folder, seed=seed, script=script)
    shutil.copyfile(shipped_ltm("pizza.scene.toml"), folder / "learned.scene.toml")
    return schema


def seed_with(name: str, area: str, start: int = 0) -> int:
    """The first scene seed from ``start`` whose layout puts object ``name`` in ``area``."""
    for seed in range(start, start + 1000):
        if PIZZA_SCENE.areas[area].contains(draw_positions(PIZZA_SCENE, seed)[name]):
            return seed
    raise AssertionError(f"no seed puts {name} in the {area} area")

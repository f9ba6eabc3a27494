"""Shared set-up of the fault tests: the shipped pizza task and scene."""

from __future__ import annotations

from sas.ltm import LTM, load_ltm
from sas.resources import shipped_ltm
from sas.scene import Scene, load_scene

PIZZA: LTM = load_ltm(shipped_ltm("pizza.schema"))
SCENE: Scene = load_scene(shipped_ltm("pizza.scene.toml"))
TOPPINGS = ("tomato", "oil", "cheese", "basil")

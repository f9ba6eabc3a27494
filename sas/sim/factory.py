"""The MuJoCo world of a :class:`~sas.world.factory.WorldRequest` (``--world mujoco``)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from sas.errors import InputError
from sas.ltm.learned import learned_pairs, learned_parameters
from sas.scene import draw_positions
from sas.scene.placement import all_in_area
from sas.sim.kitchen import KitchenSim
from sas.sim.mujoco_world import MujocoWorld
from sas.sim.work_areas import WorkAreas

if TYPE_CHECKING:
    from sas.world.factory import WorldRequest


def from_request(request: WorldRequest) -> MujocoWorld:
    """The MuJoCo world of a request: the scene's objects built from their shapes
    (:mod:`sas.sim.scene_spec`), drawn from its seed (every object that may stand in
    ``request.bottle_area`` and elsewhere in that area, if it names one), parameters from the
    LTM's sidecars (with its paired primitives, for the two-arm leaves), the requested arms."""
    scene = request.scene
    missing = [name for name in request.ltm.objects if name not in scene.objects]
    if missing:
        raise InputError(
            f"scene {scene.source} has no {', '.join(missing)} that the task uses "
            f"(objects: {', '.join(scene.objects)})"
        )
    areas_of = all_in_area(request.scene, request.bottle_area)
    positions = draw_positions(request.scene, request.seed, areas_of)
    kitchen = KitchenSim.build(positions, seed=request.seed, scene=request.scene)
    arms = request.arms or tuple(a for a in request.ltm.arms if a in kitchen.robot.arm_names)
    areas = WorkAreas.of_scene(request.scene, arms)
    return MujocoWorld(
        kitchen,
        learned_parameters(request.ltm),
        arms,
        work_areas=areas,
        pairs=learned_pairs(request.ltm),
    )

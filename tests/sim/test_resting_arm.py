"""The arm that does not take part in a single-arm run rests out of the working arm's way."""

from __future__ import annotations

import mujoco
import numpy as np

from sas.resources import shipped_ltm
from sas.robot.ik import HandTarget
from sas.scene import draw_positions, load_scene
from sas.sim.contacts import subtree_bodies
from sas.sim.kitchen import KitchenSim
from sas.sim.mujoco_world import MujocoWorld

#: Single-arm seed 59, right arm alone: the commanded pose (Pinocchio q) as the right hand went
#: for a bottle at the far left, over the resting left hand, torso turned left by 56 degrees.
#: With the hand resting at 0.90 m, the right forearm touched the left fingers (6 mm deep).
REACH_OVER_Q = (
    0.977, 0.284, 0.000, 0.550, -0.318, 0.206, 0.272, -2.077, 0.534, 0.429, -0.983, 0.000,
    0.000, -1.341, 0.496, -0.150, -1.514, 0.776, 0.960, -0.798, 0.000, 0.000,
)  # fmt: skip

PIZZA_SCENE = load_scene(shipped_ltm("pizza.scene.toml"))


def _clearance_m(model: mujoco.MjModel, data: mujoco.MjData, kitchen: KitchenSim) -> float:
    """Smallest distance (m, negative when they overlap) between the geoms of the two arms."""
    geoms = [
        np.flatnonzero(
            np.isin(
                model.geom_bodyid,
                subtree_bodies(model, int(model.joint(arm.joints[0]).bodyid[0])),
            )
        )
        for arm in kitchen.robot.arms
    ]
    return min(
        mujoco.mj_geomDistance(model, data, int(a), int(b), 1.0, None)
        for a in geoms[0]
        for b in geoms[1]
    )


def test_the_resting_hand_is_clear_of_a_reach_over_it() -> None:
    kitchen = KitchenSim.build(draw_positions(PIZZA_SCENE, 59), seed=59)
    world = MujocoWorld(kitchen, {}, ("right",))
    controller = world.controller
    q = np.array(REACH_OVER_Q)
    working = HandTarget(*controller.robot.frame_pose(q, kitchen.robot.arm("right").hand_body))
    resting = controller.targets()["left"]
    solved = controller.ik.solve(q, {"right": working, "left": resting})
    assert solved.report.converged
    controller.joint_map.set_qpos(kitchen.data, solved.q)
    mujoco.mj_forward(kitchen.model, kitchen.data)
    assert world.contacts.update(kitchen.data) == 0
    assert _clearance_m(kitchen.model, kitchen.data, kitchen) > 0.02

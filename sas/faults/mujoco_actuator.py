"""Faults on the MuJoCo kitchen: objects moved, dropped and removed through the physics.

* A move puts a bottle upright, at rest, on the table at the fault's (x, y) (its z is the
  table's: an object is put down, never left floating); the pizza, a static body, slides there.
  A running primitive aimed at the bottle follows it, since its frame tracks the target every
  control period (:mod:`sas.execution.behaviours`).
* A drop opens the hand's gripper: the weld is released and the bottle falls under gravity
  from where it was, as it would slip.
* A removal puts the object on the floor behind the robot, out of every arm's reach (the
  injector also hides it from the executive).
"""

from __future__ import annotations

import mujoco
import numpy as np

from sas.errors import InputError
from sas.sim.mujoco_world import MujocoWorld

#: Where removed objects go: on the floor, this far behind the robot's base (m).
FLOOR_BEHIND_M = -2.0


class MujocoActuator:
    """Faults on a :class:`~sas.sim.mujoco_world.MujocoWorld` (see the module docstring)."""

    def __init__(self, world: MujocoWorld) -> None:
        self.world = world
        self.kitchen = world.kitchen
        self._removed = 0

    def move_object(self, name: str, position_m: np.ndarray) -> None:
        if self.world.holder(name) is not None:
            return
        x, y = float(position_m[0]), float(position_m[1])
        self._place(name, np.array([x, y, self.kitchen.scene.table_height_m]))

    def drop_object(self, arm: str, name: str) -> None:
        if self.kitchen.held(arm) == name:
            self.kitchen.set_gripper(arm, False)

    def remove_object(self, name: str) -> None:
        self._removed += 1
        spot = np.array([FLOOR_BEHIND_M, 0.4 * self._removed, 0.0])
        self._place(name, spot)

    def _place(self, name: str, base_m: np.ndarray) -> None:
        """Put ``name`` with its base at ``base_m`` (upright, still) and update the kinematics."""
        model, data = self.kitchen.model, self.kitchen.data
        try:
            body = model.body(name)
        except KeyError:
            raise InputError(f"the kitchen has no object {name!r}") from None
        lift = np.array([0.0, 0.0, self.kitchen.scene.objects[name].half_height_m])
        if int(body.jntnum[0]) == 0:  # a static body (the pizza): move the body itself
            model.body_pos[body.id] = base_m + lift
        else:
            joint = int(body.jntadr[0])
            qpos, qvel = int(model.jnt_qposadr[joint]), int(model.jnt_dofadr[joint])
            data.qpos[qpos : qpos + 3] = base_m + lift
            data.qpos[qpos + 3 : qpos + 7] = (1.0, 0.0, 0.0, 0.0)
            data.qvel[qvel : qvel + 6] = 0.0
        mujoco.mj_forward(model, data)

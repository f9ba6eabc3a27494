"""The kitchen as the behaviours' :class:`~sas.execution.plant.Plant`: hand poses and targets,
the gripper, where objects are and were taken from, the approach and the surroundings.

:class:`KitchenPlant` is the Plant half of :class:`~sas.sim.mujoco_world.MujocoWorld`, which
builds the state it reads (the kitchen, the controller, the bodies, the shared area).
"""

from __future__ import annotations

import numpy as np

from sas.arrays import FloatArray
from sas.errors import InputError
from sas.execution.clearance import Carried, Surroundings
from sas.execution.frames import heading_rad
from sas.execution.shared_area import SharedArea
from sas.robot.controller import WholeBodyController
from sas.scene import ObjectSpec
from sas.sim.grasping import clear_approach
from sas.sim.kitchen import KitchenSim
from sas.sim.world_settings import MujocoWorldSettings
from sas.world.behaviour import Behaviour


class KitchenPlant:
    """The Plant protocol on the kitchen's physics (see the module docstring)."""

    settings: MujocoWorldSettings
    kitchen: KitchenSim
    controller: WholeBodyController
    shared_area: SharedArea
    _shoulders: dict[str, FloatArray]
    _hand_body: dict[str, int]
    _object_body: dict[str, int]
    _taken_from: dict[str, FloatArray]
    _behaviours: dict[str, Behaviour]

    @property
    def control_period_s(self) -> float:
        return self.settings.control_period_s

    def commanded_hand_pose(self, arm: str) -> tuple[FloatArray, FloatArray]:
        body = self.kitchen.robot.arm(arm).hand_body
        return self.controller.robot.frame_pose(self.controller.q_command, body)

    def measured_hand_pose(self, arm: str) -> tuple[FloatArray, FloatArray]:
        pose = self.kitchen.hand_pose(arm)
        return pose.position_m, pose.rotation()

    def measured_hand_position(self, arm: str) -> FloatArray:
        return self.kitchen.data.xpos[self._hand_body[arm]].copy()

    def object_position(self, name: str) -> FloatArray:
        return self.kitchen.data.xpos[self._object_body[name]].copy()

    def holder(self, name: str) -> str | None:
        return self.kitchen.holder(name)

    def taken_from(self, name: str) -> FloatArray:
        if name not in self._taken_from:
            raise InputError(
                f"{name} is not something a hand takes "
                f"(graspable: {', '.join(self.kitchen.graspable)})"
            )
        return self._taken_from[name].copy()

    def approach_heading(self, arm: str, target: str, origin_m: FloatArray) -> float | None:
        """From the arm's shoulder to the target; for a graspable object, the approach whose
        corridor is clearest of the other standing objects (:func:`sas.sim.grasping.
        clear_approach`, turned by at most 60 degrees), so the palm does not come down on a
        neighbour taught farther away than it stands now. None for a part of a two-arm
        behaviour: its frames do not turn, since each hand's own heading would put the two
        grips where the demonstration did not (a tray held off its ends)."""
        shoulder = self._shoulders[arm]
        running = self._behaviours.get(arm)
        if running is not None and running.spec.followers:
            return None
        if target not in self.kitchen.graspable:
            return heading_rad(np.asarray(origin_m) - shoulder)
        others = [self.object_position(o.name) for o in self._standing() if o.name != target]
        try:
            direction = clear_approach(shoulder, origin_m, others)
        except InputError:
            return None
        return heading_rad(direction)

    def surroundings(self, arm: str) -> Surroundings:
        """The standing objects (none in a hand, none flat) as obstacles, each by its own
        footprint and top; the fixed objects (the pizza, a base, a bin) as what a carried object
        passes above."""
        positions = self.kitchen.positions()
        scene = self.kitchen.scene
        standing = self._standing()
        fixed = [o for o in scene.shaped() if not o.free]
        return Surroundings(
            obstacles_m=np.array([positions[o.name] for o in standing]).reshape(-1, 3),
            obstacle_radii_m=np.array([o.footprint_radius_m for o in standing]),
            obstacle_tops_m=np.array([o.top_m for o in standing]),
            supports_m=np.array([positions[o.name] for o in fixed]).reshape(-1, 3),
            support_radii_m=np.array([o.footprint_radius_m for o in fixed]),
            table_z_m=scene.table_height_m,
        )

    def _standing(self) -> list[ObjectSpec]:
        """The objects that stand in a hand's way: shaped, not flat, in no hand."""
        return [
            o for o in self.kitchen.scene.shaped() if not o.flat and self.holder(o.name) is None
        ]

    def carried(self, arm: str) -> Carried | None:
        held = self.kitchen.held(arm)
        if held is None:
            return None
        hand_m, hand_rotation = self.measured_hand_pose(arm)
        pose = self.kitchen.object_pose(held)
        obj = self.kitchen.scene.objects[held]
        return Carried(
            hand_rotation.T @ (pose.position_m - hand_m),
            hand_rotation.T @ pose.rotation()[:, 2],
            obj.half_height_m,
            obj.footprint_radius_m,
        )

    def shared_area_blocker(self, behaviour: Behaviour, target_m: FloatArray) -> str | None:
        """As the Plant protocol says; never for a part of a two-arm behaviour, which runs on
        both arms there are (the arm it would wait for is its partner)."""
        running = self._behaviours.get(behaviour.spec.arm)
        if running is not None and running.spec.followers:
            return None
        # the hand's row of the physics' positions in place: the shared area only compares it
        hand_m = self.kitchen.data.xpos[self._hand_body[behaviour.spec.arm]]
        return self.shared_area.blocker(behaviour, target_m, hand_m)

    def set_hand_target(self, arm: str, position_m: FloatArray, rotation: FloatArray) -> None:
        self.controller.set_target(arm, position_m, rotation)

    def hold_arm(self, arm: str) -> None:
        self.controller.clear_target(arm)

    def follow(self, follower: str, leader: str) -> None:
        """Couple the two hands (:meth:`WholeBodyController.couple`) at the pose the two welds
        hold the object at: the follower's hand frame in the leader's, ``G_L G_F⁻¹`` with
        ``G`` each hand's grip (the object's pose in its hand frame)."""
        held = self.kitchen.held(follower)
        if held is None or self.kitchen.held(leader) != held:
            raise InputError(
                f"the {follower} hand cannot follow the {leader} one: they do not hold one "
                f"object ({follower}: {held or 'nothing'}, "
                f"{leader}: {self.kitchen.held(leader) or 'nothing'})"
            )
        lead, own = self.kitchen.grip(leader), self.kitchen.grip(follower)
        rotation = lead.rotation() @ own.rotation().T
        self.controller.couple(
            follower, leader, lead.position_m - rotation @ own.position_m, rotation
        )

    def coupling_error(self, follower: str) -> tuple[float, float]:
        coupling = self.controller.coupling(follower)
        if coupling is None:
            return 0.0, 0.0
        leader_m, leader_rotation = self.measured_hand_pose(coupling.leader)
        wanted = coupling.follower_pose(leader_m, leader_rotation)
        hand_m, rotation = self.measured_hand_pose(follower)
        assert wanted.rotation is not None
        cosine = (float(np.trace(rotation.T @ wanted.rotation)) - 1.0) / 2.0
        return (
            float(np.linalg.norm(hand_m - wanted.position_m)),
            float(np.arccos(np.clip(cosine, -1.0, 1.0))),
        )

    def set_gripper(self, arm: str, closed: bool) -> str | None:
        """Close or open the gripper; an object this hand takes was taken from where it was
        just before, also from another hand (a handover's receiver took the cup at the meeting
        point, where a put-back would bring it, not where the giver had taken it)."""
        had = self.kitchen.held(arm)
        before = {name: self.object_position(name) for name in self.kitchen.graspable}
        held = self.kitchen.set_gripper(arm, closed)
        if held is not None and held != had:
            self._taken_from[held] = before[held]
        return held

    def held(self, arm: str) -> str | None:
        return self.kitchen.held(arm)

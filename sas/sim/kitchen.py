"""The MuJoCo kitchen world: physics, grasp welds, pouring, and facts read from the physics.

The scene is built from the scene model (:mod:`sas.sim.scene_spec`: the bare room and one body
per object of the scene); the pizza's is ``ltm/pizza.scene.toml``.

Grasping is a weld, not friction: when a gripper closes with its hand frame within
``grasp_tolerance_m`` of a graspable object's axis (between its bottom and top), the weld
between that hand and that object is activated with the relative pose they have at that instant
(so the object does not jump), and the object stops colliding with the robot; closing far from
every graspable object grasps nothing; opening deactivates the weld and the object falls under
gravity. An open container (a tray) is grasped at its rim: within the tolerance of its outer box.

Two hands may hold one object: each arm has its own weld to each object, and a hand that closes
on an object another hand holds welds it too (a second grasp: a handover's receiver, a
two-handed lift). Opening one of two hands deactivates only its weld: the object stays welded to
the other hand (the handover's giver lets go), and collides with the robot again only once no
hand holds it. Two active welds hold the object rigidly only while the hands keep the relative
pose they had when the second closed (:meth:`sas.robot.controller.WholeBodyController.couple`).

Facts (strings, as the executive reads them) come from the scene's fact bindings evaluated on
the physics (:mod:`sas.predicates`, on :class:`~sas.sim.physical_state.BodyState`): the pizza
scene's ``<arm>.hand.free`` when the arm holds nothing, ``<arm>.<bottle>.taken`` while it holds
that bottle, ``<bottle>.used`` once poured. A pour (``poured_onto``) is a held bottle tilted at
least ``tilt_deg`` from upright with its mouth over the pizza disc (and above it) for ``for_s``
without a break; when one becomes true the parts ``shown_by`` that object appear (the pizza's
topping disc).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import NamedTuple

import mujoco
import numpy as np

from sas.arrays import FloatArray
from sas.errors import InputError
from sas.predicates.binding import FactBinding
from sas.predicates.library import RoleKind
from sas.predicates.monitor import FactMonitor
from sas.predicates.state import ShapeKind
from sas.robot.description import RobotDescription, rodyman
from sas.scene import ObjectSpec, Scene, draw_positions, pizza_scene
from sas.sim.physical_state import BodyState
from sas.sim.render import SceneRenderer
from sas.sim.scene_spec import OBJECT_CONAFFINITY, Table, scene_spec

#: Collision bits: robot geoms have contype 2, which a held object stops accepting.
_HELD_CONAFFINITY = 1


@dataclass(frozen=True)
class KitchenSettings:
    """Threshold of grasping (see the module docstring) and how often the relations between
    objects are tested (s: every untimed binding whose roles are all objects, such as ``on``
    and ``inside``; the others every step)."""

    grasp_tolerance_m: float = 0.03
    relation_period_s: float = 0.05


class Pose(NamedTuple):
    """A frame's world position (3,) m and orientation as a unit quaternion (w, x, y, z)."""

    position_m: FloatArray
    quaternion_wxyz: FloatArray

    def rotation(self) -> FloatArray:
        """The orientation as a rotation matrix (3, 3)."""
        matrix = np.zeros(9)
        mujoco.mju_quat2Mat(matrix, self.quaternion_wxyz)
        return matrix.reshape(3, 3)


class KitchenSim:
    """The simulated kitchen with the robot in it; build it with :meth:`KitchenSim.build`."""

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        robot: RobotDescription,
        settings: KitchenSettings,
        scene: Scene,
        table: Table,
    ) -> None:
        self.model = model
        self.scene = scene
        self.table = table
        self.data = data
        self.robot = robot
        self.settings = settings
        # fixed once compiled; MuJoCo builds its options' wrapper anew on every read (4 us)
        self._dt_s = float(model.opt.timestep)
        #: The scene's objects (all have a shape here) and those a hand may grasp, in order.
        self.objects = tuple(scene.objects)
        self.graspable = tuple(o.name for o in scene.objects.values() if o.graspable)
        self._body = {
            name: model.body(name).id
            for name in (*self.objects, *(arm.hand_body for arm in robot.arms))
        }
        self._weld = {
            (arm, name): model.equality(f"{arm}_{name}").id
            for arm in robot.arm_names
            for name in self.graspable
        }
        self._grasp_geoms = {
            name: [g for g in range(model.ngeom) if model.geom_bodyid[g] == self._body[name]]
            for name in self.graspable
        }
        self._half_length_m = {name: _axis_half_m(scene.objects[name]) for name in self.graspable}
        self._rim_half_m = {
            name: np.asarray(shape.size_m, dtype=np.float64) / 2
            for name in self.graspable
            if (shape := scene.objects[name].shape) is not None
            and shape.kind is ShapeKind.CONTAINER
        }
        self._shown_geoms: dict[str, list[int]] = {}
        for obj in scene.objects.values():
            for part in obj.parts:
                if part.shown_by:
                    geom = model.geom(f"{obj.name}_{part.name}").id
                    self._shown_geoms.setdefault(part.shown_by, []).append(geom)
        self._gripper_actuators = {
            arm.name: [model.actuator(a).id for a in arm.gripper_actuators] for arm in robot.arms
        }
        self._held: dict[str, str] = {}
        self._origins: dict[str, FloatArray] = {}
        self._used: set[str] = set()
        self._renderers: dict[tuple[int, int], SceneRenderer] = {}
        objects = self.objects
        self.state = BodyState(
            model,
            data,
            {name: self._body[name] for name in objects},
            {name: scene.objects[name].geometry() for name in objects},
            robot.arm_names,
            self._held,
            self._origins,
            scene.areas,
        )
        self.fact_bindings = scene.facts
        self.monitor = FactMonitor(
            self.fact_bindings,
            robot.arm_names,
            objects,
            scene.areas,
            sampled=_relates_objects,
            sample_period_s=settings.relation_period_s,
        )

    @classmethod
    def build(
        cls,
        object_positions: Mapping[str, FloatArray] | None = None,
        seed: int = 0,
        robot: RobotDescription | None = None,
        settings: KitchenSettings | None = None,
        scene: Scene | None = None,
    ) -> KitchenSim:
        """The kitchen of ``scene`` (default: the shipped pizza scene) with objects at
        ``object_positions`` (drawn from ``seed`` if ``None``).

        Positions are (x, y) on the table, or (x, y, z) whose z is replaced by the height at
        which the object rests on the table. Missing objects are drawn from ``seed`` around the
        given ones (:func:`sas.scene.draw_positions`); objects off the table or whose
        footprints overlap are an :class:`InputError`. The robot (default: sas's RoDyMan-like
        one) starts in its home posture, holding targets there.
        """
        description = robot or rodyman()
        scene = scene or pizza_scene()
        positions = draw_positions(scene, seed, fixed_m=object_positions)
        spec, table = scene_spec(description, scene, positions)
        for name, position in positions.items():
            if not table.holds(position):
                raise InputError(f"{name} at {np.round(position[:2], 3)} is not on the table")
            if _overlapping(scene, name, position, positions):
                raise InputError(f"{name} at {np.round(position[:2], 3)} overlaps another object")
        model = spec.compile()
        data = mujoco.MjData(model)
        kitchen = cls(model, data, description, settings or KitchenSettings(), scene, table)
        kitchen._go_home()
        return kitchen

    @property
    def dt_s(self) -> float:
        """Physics time step (s)."""
        return self._dt_s

    @property
    def time_s(self) -> float:
        """Simulated time since the start (s)."""
        return float(self.data.time)

    def step(self, n: int = 1) -> None:
        """Advance the physics by ``n`` steps, then the timed facts over the elapsed time."""
        mujoco.mj_step(self.model, self.data, nstep=n)
        for became in self.monitor.update(self.state, n * self._dt_s):
            if became.binding.predicate.name == "poured_onto":
                poured = became.of["object"]
                self._used.add(poured)
                self.model.geom_rgba[self._shown_geoms.get(poured, []), 3] = 1.0

    def set_gripper(self, arm: str, closed: bool) -> str | None:
        """Close or open ``arm``'s gripper; returns the object it now holds (``None`` if empty).

        Closing within the grasp tolerance of a graspable object grasps the nearest one;
        opening releases what the hand holds. When that changes, the relations between objects
        (``on``, sampled at ``relation_period_s``) are tested again when the facts are next
        read, so they never contradict the hand facts: a cup let go on the mat is on it at
        once, not up to a sample period later (meanwhile its arm's hand was free and the cup
        nowhere, which started a take again).
        """
        description = self.robot.arm(arm)
        value = description.gripper_closed if closed else description.gripper_open
        self.data.ctrl[self._gripper_actuators[arm]] = value
        before = self._held.get(arm)
        if not closed:
            self._release(arm)
        elif arm not in self._held:
            name = self._graspable(arm)
            if name is not None:
                self._grasp(arm, name)
        if self._held.get(arm) != before:
            self.monitor.resample()
        return self._held.get(arm)

    def held(self, arm: str) -> str | None:
        """The object ``arm`` holds, ``None`` if its hand is free."""
        self.robot.arm(arm)
        return self._held.get(arm)

    def grip(self, arm: str) -> Pose:
        """How ``arm``'s weld holds its object: the object's pose in the hand's frame (position
        (3,) m, quaternion (w, x, y, z)); :class:`InputError` if the hand is free."""
        held = self.held(arm)
        if held is None:
            raise InputError(f"the {arm} hand holds nothing")
        data = self.model.eq_data[self._weld[(arm, held)]]
        return Pose(data[3:6].copy(), data[6:10].copy())

    def holders(self, name: str) -> tuple[str, ...]:
        """The arms whose hands hold object ``name``, in the robot's order (empty: none)."""
        return tuple(arm for arm in self.robot.arm_names if self._held.get(arm) == name)

    def holder(self, name: str) -> str | None:
        """The first of :meth:`holders` (``None``: no hand holds ``name``); a running segment
        asks it for its target every control period."""
        held = self._held
        for arm in self.robot.arm_names:
            if held.get(arm) == name:
                return arm
        return None

    @property
    def used(self) -> frozenset[str]:
        """Objects poured so far (a ``poured_onto`` fact became true)."""
        return frozenset(self._used)

    def facts(self) -> frozenset[str]:
        """The symbolic state read from the physics (see the module docstring)."""
        return self.monitor.facts(self.state)

    def positions(self) -> dict[str, FloatArray]:
        """World positions (3,) m of the hands (by arm name) and of the objects (by name)."""
        found = {
            arm.name: self.data.xpos[self._body[arm.hand_body]].copy() for arm in self.robot.arms
        }
        found.update({name: self.data.xpos[self._body[name]].copy() for name in self.objects})
        return found

    def object_pose(self, name: str) -> Pose:
        """Pose of object ``name`` of the scene or of a hand frame body."""
        if name not in self._body:
            raise InputError(f"no kitchen object {name!r}; objects: {', '.join(self._body)}")
        body = self._body[name]
        return Pose(self.data.xpos[body].copy(), self.data.xquat[body].copy())

    def hand_pose(self, arm: str) -> Pose:
        """Pose of ``arm``'s hand frame (x approach, y finger closing, z = x cross y)."""
        return self.object_pose(self.robot.arm(arm).hand_body)

    def bottle_tilt_rad(self, name: str) -> float:
        """Angle (rad) between object ``name``'s axis and the world's vertical."""
        axis_z = self.data.xmat[self._body[name]].reshape(3, 3)[2, 2]
        return float(np.arccos(np.clip(axis_z, -1.0, 1.0)))

    def render(self, camera: str | None = None, width: int = 640, height: int = 480) -> np.ndarray:
        """An RGB frame (height, width, 3) uint8 from ``camera`` (default: ``overview``)."""
        key = (width, height)
        if key not in self._renderers:
            self._renderers[key] = SceneRenderer(self.model, width, height)
        return self._renderers[key].render(self.data, camera or "overview")

    def close(self) -> None:
        """Free the renderers' GL contexts (the physics needs no closing)."""
        for renderer in self._renderers.values():
            renderer.close()
        self._renderers.clear()

    def _go_home(self) -> None:
        """Put the robot in its home posture, actuators holding it, grippers open."""
        for joint, angle in self.robot.home_rad.items():
            self.data.qpos[self.model.jnt_qposadr[self.model.joint(joint).id]] = angle
        for actuator in range(self.model.nu):
            joint_id = int(self.model.actuator_trnid[actuator, 0])
            self.data.ctrl[actuator] = self.data.qpos[self.model.jnt_qposadr[joint_id]]
        for arm in self.robot.arm_names:
            self.data.ctrl[self._gripper_actuators[arm]] = self.robot.arm(arm).gripper_open
        mujoco.mj_forward(self.model, self.data)
        for name in self.graspable:
            self._origins[name] = self.data.xpos[self._body[name]].copy()

    def _graspable(self, arm: str) -> str | None:
        """The graspable object whose axis segment (its own z axis between its bottom and
        top; a sphere's centre; an open container's outer box) is nearest the hand, if within
        tolerance; it may be in the other hand already (a second grasp)."""
        hand = self.data.xpos[self._body[self.robot.arm(arm).hand_body]]
        best, best_distance = None, self.settings.grasp_tolerance_m
        for name in self.graspable:
            body = self._body[name]
            frame = self.data.xmat[body].reshape(3, 3)
            offset = hand - self.data.xpos[body]
            rim = self._rim_half_m.get(name)
            if rim is not None:
                outside = np.maximum(np.abs(frame.T @ offset) - rim, 0.0)
                distance = float(np.linalg.norm(outside))
            else:
                axis = frame[:, 2]
                half = self._half_length_m[name]
                along = float(np.clip(offset @ axis, -half, half))
                distance = float(np.linalg.norm(offset - along * axis))
            if distance <= best_distance:
                best, best_distance = name, distance
        return best

    def _grasp(self, arm: str, bottle: str) -> None:
        hand = self._body[self.robot.arm(arm).hand_body]
        body = self._body[bottle]
        rotation = self.data.xmat[hand].reshape(3, 3)
        hand_inverse = np.zeros(4)
        mujoco.mju_negQuat(hand_inverse, self.data.xquat[hand])
        relative_quat = np.zeros(4)
        mujoco.mju_mulQuat(relative_quat, hand_inverse, self.data.xquat[body])
        weld = self._weld[(arm, bottle)]
        self.model.eq_data[weld, 0:3] = 0.0
        self.model.eq_data[weld, 3:6] = rotation.T @ (self.data.xpos[body] - self.data.xpos[hand])
        self.model.eq_data[weld, 6:10] = relative_quat
        self.data.eq_active[weld] = 1
        self.model.geom_conaffinity[self._grasp_geoms[bottle]] = _HELD_CONAFFINITY
        if not self.holders(bottle):
            self._origins[bottle] = self.data.xpos[body].copy()
        self._held[arm] = bottle

    def _release(self, arm: str) -> None:
        bottle = self._held.pop(arm, None)
        if bottle is None:
            return
        self.data.eq_active[self._weld[(arm, bottle)]] = 0
        if not self.holders(bottle):
            self.model.geom_conaffinity[self._grasp_geoms[bottle]] = OBJECT_CONAFFINITY


def _relates_objects(binding: FactBinding) -> bool:
    """Whether every role of ``binding``'s predicate is an object (``on``, ``inside``)."""
    return all(kind is RoleKind.OBJECT for _, kind in binding.predicate.roles)


def _overlapping(
    scene: Scene, name: str, position_m: FloatArray, placed: Mapping[str, FloatArray]
) -> bool:
    """Whether object ``name``'s footprint at ``position_m`` overlaps another's in ``placed``."""
    radius = scene.objects[name].footprint_radius_m
    return any(
        float(np.linalg.norm(position_m[:2] - other_m[:2]))
        < radius + scene.objects[other].footprint_radius_m
        for other, other_m in placed.items()
        if other != name
    )


def _axis_half_m(obj: ObjectSpec) -> float:
    """Half the length of the segment a hand grasps an object along (0 for a sphere)."""
    if obj.shape is not None and obj.shape.kind is ShapeKind.SPHERE:
        return 0.0
    return obj.half_height_m

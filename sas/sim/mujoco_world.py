"""The MuJoCo world: learned tasks executed on the simulated robot, facts read from the physics.

:class:`MujocoWorld` implements the :class:`~sas.world.protocol.World` protocol (for the
executive) and the :class:`~sas.execution.plant.Plant` protocol (for the behaviours, in
:mod:`sas.sim.kitchen_plant`); its settings are :mod:`sas.sim.world_settings`, and
:mod:`sas.sim.factory` builds it for ``--world mujoco``. A
contention winner starts on its arm as a behaviour (:mod:`sas.execution.behaviours`): a learned
FOA/NOA steps its primitives every control period (100 Hz) in its target's frame, and the
resulting hand pose goes through the whole-body IK (:class:`~sas.robot.controller.
WholeBodyController`, both arms and the torso together) to the joint position actuators, over
2 ms physics steps; a learned grasp or release closes or opens the gripper.

What the executive reads comes from the physics (:class:`~sas.sim.kitchen.KitchenSim`, through
the scene's fact bindings), never from what it asked for: the pizza scene's ``A.O.taken`` while
the weld between hand and bottle is active, ``A.hand.free`` when it holds nothing, ``O.used``
once the bottle was poured over the pizza.
Positions are the hand frames and the objects' bodies; a position is reported as moved when it
moved by more than ``position_tolerance_m`` since it was last reported.

Objects are placed per seed by the scene's placement sampler (:func:`sas.scene.draw_positions`)
inside the scene's areas (two bottles per side, pizza in the central area, all reachable by
either arm). While both arms work, each side area is its own arm's and the central one is
shared, as in the paper (:mod:`sas.sim.work_areas`); a lone arm works everywhere. The world
reports which arm may work at which object as facts (``right.cheese.workable``; the facts it
reports are :mod:`sas.sim.world_facts`'s). Contacts
between the two arms are counted every control step (:mod:`sas.sim.contacts`).

A two-arm behaviour (a learned ``pair`` leaf: a handover, a two-handed lift or carry) runs on
both its arms as one :class:`~sas.execution.paired.PairedMotion` of its paired primitive
(``pairs``, by the spec's ``params_ref``): both arms report its status, stopping either stops
it, and it is ticked once per control step. Two hands may hold one object (two welds,
:mod:`sas.sim.kitchen`); while one follows the other, the whole-body IK keeps their relative
pose (:meth:`~sas.robot.controller.WholeBodyController.couple`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from functools import partial

import numpy as np

from sas.arrays import FloatArray
from sas.errors import InputError
from sas.execution.behaviours import HandCommand, PrimitiveMotion, Refusal
from sas.execution.paired import PairedMotion, unplayable
from sas.execution.shared_area import SharedArea, Spot
from sas.execution.withdrawal import Withdrawals
from sas.language.ast import PrimitiveKind
from sas.predicates.binding import HandFacts
from sas.primitives import DMP, EulerDMP, LinearDS
from sas.primitives.base import Primitive as MotionPrimitive
from sas.primitives.paired import PairedPrimitive
from sas.robot.controller import WholeBodyController
from sas.sim.contacts import ArmContactMonitor, link_points
from sas.sim.kitchen import KitchenSim
from sas.sim.kitchen_plant import KitchenPlant
from sas.sim.work_areas import WorkAreas
from sas.sim.world_facts import ReportedFacts
from sas.sim.world_settings import MujocoWorldSettings
from sas.world.behaviour import Behaviour
from sas.world.protocol import BehaviourSpec, BehaviourStatus, WorldChanges

#: Observers are called after every control step with the world.
Observer = Callable[["MujocoWorld"], None]


class MujocoWorld(KitchenPlant):
    """The kitchen with the robot executing learned primitives (see the module docstring)."""

    #: Two-arm behaviours run here (the executive refuses two-arm tasks on a world without).
    runs_two_arm_behaviours = True

    def __init__(
        self,
        kitchen: KitchenSim,
        parameters: Mapping[str, MotionPrimitive],
        arms: tuple[str, ...] | None = None,
        settings: MujocoWorldSettings | None = None,
        work_areas: WorkAreas | None = None,
        pairs: Mapping[str, PairedPrimitive] | None = None,
    ) -> None:
        self.settings = settings or MujocoWorldSettings()
        self.pairs = dict(pairs or {})
        #: Every two-arm behaviour played so far, in start order (their times and coupling).
        self.two_arm_motions: list[PairedMotion] = []
        if abs(self.settings.controller.control_period_s - self.settings.control_period_s) > 1e-12:
            raise InputError("the controller's period must be the world's control period")
        self.kitchen = kitchen
        self.parameters = dict(parameters)
        robot_arms = kitchen.robot.arm_names
        chosen = robot_arms if arms is None else arms
        unknown = [a for a in chosen if a not in robot_arms]
        if unknown:
            raise InputError(
                f"the robot has no arm {', '.join(unknown)} (arms: {', '.join(robot_arms)})"
            )
        self._arms = tuple(chosen)
        self.work_areas = work_areas
        self.controller = WholeBodyController(kitchen, self.settings.controller)
        self.contacts = ArmContactMonitor(
            kitchen.model,
            {
                arm.name: int(kitchen.model.joint(arm.joints[0]).bodyid[0])
                for arm in kitchen.robot.arms
            },
            tuple(kitchen.model.body(name).id for name in kitchen.objects),
        )
        home = self.controller.robot.home_q()
        self._shoulders = {
            arm.name: self.controller.robot.joint_origin(home, arm.joints[0])
            for arm in kitchen.robot.arms
        }
        model = kitchen.model
        self._hand_body = {arm.name: model.body(arm.hand_body).id for arm in kitchen.robot.arms}
        self._object_body = {name: model.body(name).id for name in kitchen.objects}
        self._object_rows = np.array(list(self._object_body.values()), dtype=np.int64)
        start = kitchen.positions()
        self._taken_from = {name: start[name].copy() for name in kitchen.graspable}
        self._behaviours: dict[str, Behaviour] = {}
        self.withdrawals = Withdrawals(self, work_areas.homes if work_areas is not None else {})
        self.shared_area = SharedArea(
            self._shared_spots(),
            self._arms,
            lambda arm: link_points(kitchen.model, kitchen.data, self.contacts.bodies[arm]),
            self._moving,
            self.running_task,
            now=self.time_s,
        )
        for arm in robot_arms:
            if arm not in self._arms:
                self._rest(arm)
        self._observers: list[Observer] = []
        self._reported_facts: frozenset[str] = frozenset()
        self._reported_facts_of = ReportedFacts(
            kitchen,
            self._arms,
            work_areas,
            tuple(self._object_body),
            self._taken_from,
            self.settings.position_tolerance_m,
        )
        self._reported_names = (*self._arms, *self._object_body)
        self._reported_bodies = np.array(
            [self._hand_body[a] for a in self._arms] + list(self._object_body.values())
        )
        #: Where each of them was last reported (Python floats; none yet: infinitely far).
        self._reported_m = [[math.inf] * 3 for _ in self._reported_names]

    # ------------------------------------------------------------------ World protocol

    @property
    def arms(self) -> tuple[str, ...]:
        return self._arms

    @property
    def hand_facts(self) -> HandFacts:
        return self.kitchen.fact_bindings.hand_facts

    def time_s(self) -> float:
        return self.kitchen.time_s

    def facts(self) -> frozenset[str]:
        places = self.kitchen.data.xpos.take(self._object_rows, axis=0).tolist()
        return self._reported_facts_of.read(places)

    def positions(self) -> Mapping[str, np.ndarray]:
        xpos = self.kitchen.data.xpos
        found = {arm: xpos[self._hand_body[arm]].copy() for arm in self._arms}
        found.update({name: xpos[body].copy() for name, body in self._object_body.items()})
        return found

    def changes(self) -> WorldChanges:
        # the positions read once (what moved, where objects stand: take is quicker than
        # indexing)
        now = self.kitchen.data.xpos.take(self._reported_bodies, axis=0)
        rows, reported, names = now.tolist(), self._reported_m, self._reported_names
        moved: dict[str, np.ndarray] = {}
        for k in moved_rows(rows, reported, self.settings.position_tolerance_m):
            reported[k] = rows[k]
            moved[names[k]] = now[k].copy()
        facts = self._reported_facts_of.read(rows[len(self._arms) :])
        if facts is self._reported_facts:  # most periods: the same set, nothing changed
            return WorldChanges(positions_m=moved)
        added, removed = facts - self._reported_facts, self._reported_facts - facts
        self._reported_facts = facts
        return WorldChanges(added, removed, moved)

    def start(self, behaviour: BehaviourSpec) -> None:
        for arm in behaviour.arms:
            current = self._behaviours.get(self._arm(arm))
            if current is not None and current.status is BehaviourStatus.RUNNING:
                raise RuntimeError(f"arm {arm} is busy with {current.spec.task}")
        running = self._behaviour_for(behaviour)
        for arm in behaviour.arms:
            self._behaviours[arm] = running
        running.tick(self.time_s())

    def stop(self, arm: str) -> None:
        behaviour = self._behaviours.pop(self._arm(arm), None)
        if behaviour is not None:
            for other in behaviour.spec.arms:
                if self._behaviours.get(other) is behaviour:
                    del self._behaviours[other]
            behaviour.stop()

    def status(self, arm: str) -> BehaviourStatus:
        behaviour = self._behaviours.get(self._arm(arm))
        return BehaviourStatus.IDLE if behaviour is None else behaviour.status

    def failure_reason(self, arm: str) -> str:
        behaviour = self._behaviours.get(self._arm(arm))
        return "" if behaviour is None else behaviour.failure_reason

    def advance(self, dt_s: float | None) -> None:
        if dt_s is None:
            raise InputError("the MuJoCo world runs at a fixed rate: advance it by a period")
        if dt_s < 0:
            raise ValueError(f"dt_s must not be negative, not {dt_s}")
        for _ in range(max(1, round(dt_s / self.control_period_s))):
            self._control_step()

    # ------------------------------------------------------------------------- more

    def add_observer(self, observer: Observer) -> None:
        """Call ``observer(world)`` after every control step (video, live views)."""
        self._observers.append(observer)

    def move_object(self, name: str, position_m: FloatArray) -> None:
        """Put graspable object ``name`` (a bottle) upright at (x, y) of ``position_m`` (its z
        is the resting height), at rest, unless a hand holds it: someone moved it on the
        table."""
        import mujoco

        graspable = self.kitchen.graspable
        if name not in graspable:
            raise InputError(f"no {name!r} to move (graspable: {', '.join(graspable)})")
        if self.holder(name) is not None:
            return
        model, data = self.kitchen.model, self.kitchen.data
        joint = model.body(name).jntadr[0]
        qpos, qvel = model.jnt_qposadr[joint], model.jnt_dofadr[joint]
        x, y = (float(v) for v in np.asarray(position_m, dtype=np.float64)[:2])
        height = self.kitchen.scene.resting_height_m(name)
        data.qpos[qpos : qpos + 7] = [x, y, height, 1.0, 0.0, 0.0, 0.0]
        data.qvel[qvel : qvel + 6] = 0.0
        mujoco.mj_forward(model, data)

    def behaviour(self, arm: str) -> Behaviour | None:
        """The behaviour last started on ``arm`` (``None`` if none, or it was stopped)."""
        return self._behaviours.get(self._arm(arm))

    def running_task(self, arm: str) -> str | None:
        """The task of the behaviour running on ``arm``, ``None`` if it is idle."""
        behaviour = self._behaviours.get(arm)
        if behaviour is None or behaviour.status is not BehaviourStatus.RUNNING:
            return None
        return behaviour.spec.task

    def _moving(self, arm: str) -> bool:
        """Whether ``arm`` moves by itself now or soon (:class:`SharedArea`'s ``moving``)."""
        if self.running_task(arm) is not None:
            return getattr(self._behaviours[arm], "waiting_for", None) is None
        return not self.withdrawals.settled(arm)

    def _arm(self, arm: str) -> str:
        if arm not in self._arms:
            raise InputError(f"world has no arm {arm!r} (arms: {', '.join(self._arms)})")
        return arm

    def _rest(self, arm: str) -> None:
        """Send the idle ``arm``'s hand to its resting place beside the body (see the
        settings); the controller holds it there in the world, whatever the torso does."""
        x, y, z = self.settings.rest_m
        side = 1.0 if self._shoulders[arm][1] >= 0.0 else -1.0
        _, rotation = self.commanded_hand_pose(arm)
        self.controller.set_target(arm, np.array([x, side * abs(y), z]), rotation)

    def _shared_spots(self) -> list[Spot]:
        """The objects standing in a shared work area now, each with its footprint radius."""
        shared = self.work_areas.shared() if self.work_areas is not None else ()
        # a spot reads its object's row of the physics' positions in place (asked several
        # times every control period, never kept)
        xpos = self.kitchen.data.xpos
        return [
            Spot(name, partial(xpos.__getitem__, self._object_body[name]), radius)
            for name, radius in (
                (o.name, o.footprint_radius_m) for o in self.kitchen.scene.objects.values()
            )
            if any(area.contains(self.object_position(name)) for area in shared)
        ]

    def _control_step(self) -> None:
        for arm in self._arms:
            self.withdrawals.step(arm, self.running_task(arm) is None)
        self.controller.step()
        self.kitchen.step(self.controller.substeps)
        self.contacts.update(self.kitchen.data)
        now = self.time_s()
        # a two-arm behaviour is on both its arms: ticked once (a loop: cheaper than a dict)
        ticked: set[int] = set()
        for behaviour in list(self._behaviours.values()):
            if id(behaviour) in ticked:
                continue
            ticked.add(id(behaviour))
            if behaviour.status is BehaviourStatus.RUNNING:
                behaviour.tick(now)
        for observer in self._observers:
            observer(self)

    def _behaviour_for(self, spec: BehaviourSpec) -> Behaviour:
        motion = self.settings.motion
        if spec.followers:
            return self._paired_behaviour(spec)
        if self.work_areas is not None and spec.target in self._object_body:
            target = spec.target
            where = (
                self.taken_from(target)
                if self.holder(target) == spec.arm
                else self.object_position(target)
            )
            reason = self.work_areas.refusal(spec.arm, target, where)
            if reason:
                return Refusal(spec, reason)
        if spec.kind in (PrimitiveKind.GRASP, PrimitiveKind.RELEASE):
            return HandCommand(spec, self, motion)
        if spec.kind is None or spec.params_ref is None:
            return Refusal(
                spec,
                f"{spec.task} is not learned: the MuJoCo world executes learned primitives "
                f"(teach the task first, e.g. with sas teach)",
            )
        position = self.parameters.get(f"{spec.params_ref}.position")
        orientation = self.parameters.get(f"{spec.params_ref}.orientation")
        if not isinstance(position, LinearDS | DMP) or not isinstance(orientation, EulerDMP):
            return Refusal(
                spec, f"no learned parameters {spec.params_ref!r} (position and orientation)"
            )
        return PrimitiveMotion(spec, self, position, orientation, motion)

    def _paired_behaviour(self, spec: BehaviourSpec) -> Behaviour:
        """The two-arm behaviour of ``spec``: its learned paired primitive, played."""
        if spec.kind is not PrimitiveKind.PAIR or spec.params_ref is None:
            return Refusal(
                spec,
                f"{spec.task} is not learned: the MuJoCo world executes a two-arm leaf as a "
                f"learned pair primitive (teach the task first, e.g. with sas teach)",
            )
        primitive = self.pairs.get(spec.params_ref)
        if primitive is None:
            return Refusal(spec, f"no learned paired primitive {spec.params_ref!r}")
        reason = unplayable(primitive, spec.arms)
        if reason:
            return Refusal(spec, f"{spec.task}: {reason}")
        motion = PairedMotion(spec, self, primitive, self.settings.motion)
        self.two_arm_motions.append(motion)
        return motion


def moved_rows(
    rows: list[list[float]], reported: list[list[float]], tolerance_m: float
) -> list[int]:
    """The rows of positions ``rows`` farther than ``tolerance_m`` from the same rows of
    ``reported``: each distance as ``np.sqrt(np.add.reduce(d * d, axis=1))`` works it out,
    ((x^2 + y^2) + z^2) and its square root, in Python floats (the same numbers, without
    numpy's calls on a few rows every control period)."""
    sqrt = math.sqrt
    found = []
    for k, (row, last) in enumerate(zip(rows, reported, strict=True)):
        dx, dy, dz = row[0] - last[0], row[1] - last[1], row[2] - last[2]
        if sqrt(dx * dx + dy * dy + dz * dz) > tolerance_m:
            found.append(k)
    return found

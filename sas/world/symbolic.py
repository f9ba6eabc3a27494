"""A discrete-event world: hands travel in straight lines, actions change facts, time jumps.

Each started behaviour becomes a :class:`TimedAction`: the hand travels from where it is to the
action's goal (its target object's work point, hovering ``hover_m`` above it, or the subject's
origin for a ``moves_to = "origin"`` action such as putting a bottle back) at the scene's
``speed_m_s``, dwells ``duration_s``, and then the verb's effects from the scene apply to the
facts (``take`` adds ``left.tomato.taken`` and removes ``left.hand.free``). So a duration is
``distance / speed + duration_s``. An object is carried by the hand of arm ``A`` while the fact
the scene binds to ``held`` (:attr:`~sas.scene.Scene.hand_facts`; the pizza's
``A.O.taken``) holds, and is set down below the hand when it stops holding: onto what is under
it, a container's floor, the top of another object or the table (:mod:`sas.world.resting`,
which also makes the scene's ``on`` and ``inside`` facts true where objects rest).

Learned primitives (paper Sec. III-B) run by their kind, as the shipped scene says: a FOA
(``moves_to = "approach"``) travels towards its target's work point and stops ``approach_m``
short of it (the paper's proximity radius: where the NOA takes over), or carries a held target
all the way back above its origin; a NOA travels to the work point, and if it ends there holding
a bottle over the pizza (``holding_adds``) the bottle is poured (``tomato.used``); a GRASP
(``closes``) closes the hand where it is, on the object whose work point lies within ``at_m``
of the hand, and fails if there is none or it is not its target; a RELEASE opens the hand where
it is, leaving what it held on the table below. Every fact so comes from where the hands and
objects are and what the hands hold, never from what the behaviour was meant to achieve (its
postcondition, which the world does not read).

A two-arm behaviour (a handover, a two-handed carry: :mod:`sas.ltm.arms`) is one
:class:`~sas.world.paired.PairedAction` on both arms: both hands travel together to their grips
at the action's point (``moves_to = "meet"``: the action's ``meet_m``, where a handover
happens), dwell, and then the verb's effects apply with ``{A}`` the leader and ``{B}`` the
follower, its adds before its removes: a handover's receiver holds the object before the giver
lets go (the transfer rule), so the object is never on the table in between. An object held by
two hands is carried midway between them. A two-arm behaviour is refused when either arm is
disabled or does not reach its target (or a handover's meeting point), or when a handover's
giver does not hold its subject. A *learned* two-arm leaf (a ``pair`` primitive) runs its
paired primitive's phases instead (:mod:`sas.world.phased`): the hands go through the learned
end points, and its grasps and releases, not the verb's effects, change who holds what.

``advance(None)`` jumps to the next completion; ``advance(dt_s)`` moves time by ``dt_s`` (hands
in between are interpolated), so the same world also runs under a fixed executive rate.

A behaviour fails (status FAILURE with a reason) when its arm is disabled
(:meth:`SymbolicWorld.disable_arm`), when its target lies in an area the arm does not reach, when
the scene does not say what its verb does, or when its subject is in the other hand; a closing
action fails when it ends (:meth:`SymbolicWorld._closing_failure`).

Longer than 400 lines on purpose: the World protocol, the verbs' effects and the fault hooks
(disable an arm, move an object, set a fact) all read and change one state (hands, holdings,
facts, the reported changes), which a split would have to hand around between modules.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING

import numpy as np

from sas.errors import InputError
from sas.language.ast import PrimitiveKind
from sas.ltm.learned import learned_pairs
from sas.predicates.binding import HandFacts
from sas.primitives.paired import PairedPrimitive
from sas.scene import ActionEffect, MoveTarget, Scene, draw_positions
from sas.scene.placement import all_in_area
from sas.world.paired import PairedAction, grip_goals
from sas.world.phased import PhasedPairAction, phase_commands, phase_goals, roles_of
from sas.world.protocol import BehaviourSpec, BehaviourStatus, WorldChanges
from sas.world.resting import RestingFacts
from sas.world.timed import TravelThenDwell
from sas.world.workable import workable_facts

if TYPE_CHECKING:
    from sas.world.factory import WorldRequest


class TimedAction(TravelThenDwell):
    """A straight-line travel from ``start_m`` to ``goal_m`` then a dwell of ``dwell_s``
    (:class:`~sas.world.timed.TravelThenDwell`)."""

    def __init__(
        self,
        spec: BehaviourSpec,
        start_m: np.ndarray,
        goal_m: np.ndarray,
        speed_m_s: float,
        dwell_s: float,
        outcome: Callable[[], str] = lambda: "",
    ) -> None:
        super().__init__(spec, speed_m_s, dwell_s, outcome)
        self.start_m = start_m.copy()
        self.goal_m = goal_m.copy()
        self.travel_s = float(np.linalg.norm(goal_m - start_m)) / speed_m_s

    def reaim(self, time_s: float, start_m: np.ndarray, goal_m: np.ndarray) -> None:
        """Travel on from ``start_m`` (the hand now) to a new ``goal_m``, then dwell in full."""
        self.start_m = start_m.copy()
        self.goal_m = goal_m.copy()
        self.travel_s = float(np.linalg.norm(goal_m - start_m)) / self.speed_m_s
        self.started_s = time_s

    def hands_at(self, time_s: float) -> dict[str, np.ndarray]:
        """Its arm's hand position at ``time_s``, by arm (as :class:`PairedAction` gives both)."""
        return {self.spec.arm: self.hand_at(time_s)}

    def hand_at(self, time_s: float) -> np.ndarray:
        """Hand position (metres, shape (3,)) at ``time_s``: linear travel, then at the goal."""
        if self.travel_s <= 0.0:
            return self.goal_m.copy()
        fraction = min(1.0, max(0.0, (time_s - self.started_s) / self.travel_s))
        position: np.ndarray = self.start_m + fraction * (self.goal_m - self.start_m)
        return position


class SymbolicWorld:
    """The :class:`~sas.world.protocol.World` of a scene with object positions from a seed;
    ``pairs`` are the paired primitives of a learned LTM's two-arm leaves, by ref."""

    #: It executes two-arm behaviours (the executive refuses them on a world without this).
    runs_two_arm_behaviours = True

    def __init__(
        self,
        scene: Scene,
        seed: int,
        arms: tuple[str, ...] | None = None,
        areas_of: Mapping[str, str] | None = None,
        pairs: Mapping[str, PairedPrimitive] | None = None,
    ) -> None:
        chosen = tuple(scene.arms) if arms is None else arms
        unknown = [a for a in chosen if a not in scene.arms]
        if unknown:
            raise InputError(
                f"scene has no arm {', '.join(unknown)} (arms: {', '.join(scene.arms)})"
            )
        self.scene = scene
        self.seed = seed
        self.pairs = dict(pairs or {})
        self._arms = chosen
        self._time_s = 0.0
        self._origins_m = draw_positions(scene, seed, areas_of)
        self._positions_m: dict[str, np.ndarray] = {
            name: p.copy() for name, p in self._origins_m.items()
        }
        for arm in chosen:
            self._positions_m[arm] = np.array(scene.arms[arm].home_m, dtype=float)
        self._facts: set[str] = {
            fact.replace("{A}", arm) for arm in chosen for fact in scene.arms[arm].facts
        }
        self._actions: dict[str, TimedAction | PairedAction | PhasedPairAction] = {}
        self._disabled: dict[str, str] = {}
        self._workable: frozenset[str] = frozenset()
        self._added: set[str] = set(self._facts)
        self._removed: set[str] = set()
        self._moved: set[str] = set(self._positions_m)
        self._resting = RestingFacts(scene, chosen)
        #: Objects a hand has carried since they were last let go, and where released ones
        #: rest (z, m; the table for the others).
        self._carried: set[str] = set()
        self._rest_z: dict[str, float] = {}
        self._resting_facts: frozenset[str] = frozenset()
        self._update_workable()
        self._update_resting()

    # -------------------------------------------------------------------- World protocol

    @property
    def arms(self) -> tuple[str, ...]:
        return self._arms

    @property
    def hand_facts(self) -> HandFacts:
        return self.scene.hand_facts

    def time_s(self) -> float:
        return self._time_s

    def facts(self) -> frozenset[str]:
        return frozenset(self._facts)

    def positions(self) -> Mapping[str, np.ndarray]:
        return {name: p.copy() for name, p in self._positions_m.items()}

    def changes(self) -> WorldChanges:
        changes = WorldChanges(
            frozenset(self._added),
            frozenset(self._removed),
            {name: self._positions_m[name].copy() for name in sorted(self._moved)},
        )
        self._added.clear()
        self._removed.clear()
        self._moved.clear()
        return changes

    def start(self, behaviour: BehaviourSpec) -> None:
        for each in behaviour.arms:
            current = self._actions.get(self._arm(each))
            if current is not None and current.status is BehaviourStatus.RUNNING:
                raise RuntimeError(f"arm {each} is busy with {current.spec.task}")
        if behaviour.kind is PrimitiveKind.PAIR:
            self._start_phased(behaviour)
            return
        if behaviour.followers:
            self._start_paired(behaviour)
            return
        arm = behaviour.arm
        action = TimedAction(
            behaviour,
            self._positions_m[arm],
            self._goal_of(behaviour),
            self.scene.speed_m_s,
            self._effect(behaviour.action).duration_s
            if behaviour.action in self.scene.actions
            else 0.0,
            lambda: self._closing_failure(behaviour),
        )
        self._actions[arm] = action
        reason = self._refusal(behaviour)
        if reason:
            action.fail(reason)
        elif action.tick(self._time_s) is BehaviourStatus.SUCCESS:
            self._move_hand(arm, action.hand_at(self._time_s))
            self._apply(behaviour)

    def _start_paired(self, behaviour: BehaviourSpec) -> None:
        effect = self.scene.actions.get(behaviour.action)
        action = PairedAction(
            behaviour,
            {arm: self._positions_m[arm] for arm in behaviour.arms},
            self._pair_goals(behaviour),
            self.scene.speed_m_s,
            effect.duration_s if effect is not None else 0.0,
        )
        for arm in behaviour.arms:
            self._actions[arm] = action
        reason = self._refusal(behaviour)
        if reason:
            action.fail(reason)
        elif action.tick(self._time_s) is BehaviourStatus.SUCCESS:
            for arm, position in action.hands_at(self._time_s).items():
                self._move_hand(arm, position)
            self._apply(behaviour)

    def _start_phased(self, behaviour: BehaviourSpec) -> None:
        pair = self.pairs.get(behaviour.params_ref or "")
        grasp = self.scene.actions.get("grasp")
        action = PhasedPairAction(
            behaviour,
            pair.phases if pair is not None else (),
            lambda: self._positions_m,
            lambda k: self._phase_goals(behaviour, k),
            lambda k: self._phase_finish(behaviour, k),
            self.scene.speed_m_s,
            grasp.duration_s if grasp is not None else 0.0,
        )
        for arm in behaviour.arms:
            self._actions[arm] = action
        reason = self._phased_refusal(behaviour)
        if reason:
            action.fail(reason)
        else:
            action.tick(self._time_s)
            for arm, position in action.hands_at(self._time_s).items():
                self._move_hand(arm, position)

    def stop(self, arm: str) -> None:
        action = self._actions.pop(self._arm(arm), None)
        if action is not None:
            for other in action.spec.followers if arm == action.spec.arm else action.spec.arms:
                if self._actions.get(other) is action:
                    del self._actions[other]
            action.stop()

    def status(self, arm: str) -> BehaviourStatus:
        action = self._actions.get(self._arm(arm))
        return BehaviourStatus.IDLE if action is None else action.status

    def failure_reason(self, arm: str) -> str:
        action = self._actions.get(self._arm(arm))
        return "" if action is None else action.failure_reason

    def advance(self, dt_s: float | None) -> None:
        if dt_s is None:
            running = [
                a.end_s for a in self._actions.values() if a.status is BehaviourStatus.RUNNING
            ]
            if not running:
                return
            self._time_s = max(self._time_s, min(running))
        else:
            if dt_s < 0:
                raise ValueError(f"dt_s must not be negative, not {dt_s}")
            self._time_s += dt_s
        for arm in self._arms:
            action = self._actions.get(arm)
            if action is None or action.status is not BehaviourStatus.RUNNING:
                continue  # also the follower of a two-arm action ticked with its leader
            for each, position in action.hands_at(self._time_s).items():
                self._move_hand(each, position)
            if isinstance(action, PhasedPairAction):  # its phases changed the holdings
                action.tick(self._time_s)
                for each, position in action.hands_at(self._time_s).items():
                    self._move_hand(each, position)
            elif action.tick(self._time_s) is BehaviourStatus.SUCCESS:
                self._apply(action.spec)

    def next_event_s(self) -> float | None:
        """World time of the next completion, where ``advance(None)`` jumps (None: nothing runs)."""
        ends = [a.end_s for a in self._actions.values() if a.status is BehaviourStatus.RUNNING]
        return min(ends) if ends else None

    def retarget(self, arm: str) -> None:
        """Re-aim the behaviour running on ``arm`` at where its target is now (online
        re-targeting, as a DS whose attractor follows the object): the hand travels on from
        where it is."""
        action = self._actions.get(self._arm(arm))
        if action is None or action.status is not BehaviourStatus.RUNNING:
            return
        if isinstance(action, PhasedPairAction):
            return  # its end points are taken at each phase's start
        if isinstance(action, PairedAction):
            action.reaim(self._time_s, self._positions_m, self._pair_goals(action.spec))
        else:
            action.reaim(self._time_s, self._positions_m[arm], self._goal_of(action.spec))

    # ------------------------------------------------------------------- world events

    def disable_arm(self, arm: str, reason: str = "arm disabled") -> None:
        """Fail the behaviour running on ``arm`` and every later one (a fault)."""
        self._disabled[self._arm(arm)] = reason
        action = self._actions.get(arm)
        if action is not None:
            action.fail(reason)

    def fail_behaviour(self, arm: str, reason: str) -> None:
        """Fail the behaviour running on ``arm`` now, if one runs; later ones run as usual."""
        action = self._actions.get(self._arm(arm))
        if action is not None:
            action.fail(reason)

    def move_object(self, name: str, position_m: np.ndarray) -> None:
        """Put object ``name`` at ``position_m`` (metres, shape (3,)) unless a hand holds it."""
        if name not in self._origins_m:
            raise InputError(f"scene has no object {name!r}")
        if self._holder(name) is None:
            self._positions_m[name] = np.asarray(position_m, dtype=float).copy()
            self._rest_z.pop(name, None)
            self._moved.add(name)
            self._update_workable()
            self._update_resting()

    def set_fact(self, fact: str, holds: bool) -> None:
        """Make ``fact`` hold or not, as an outside event would (a person using a bottle)."""
        if holds:
            self._add(fact)
        else:
            self._remove(fact)

    # -------------------------------------------------------------------------- inside

    def _arm(self, arm: str) -> str:
        if arm not in self._arms:
            raise InputError(f"world has no arm {arm!r} (arms: {', '.join(self._arms)})")
        return arm

    def _effect(self, verb: str) -> ActionEffect:
        return self.scene.actions[verb]

    def _goal_of(self, spec: BehaviourSpec) -> np.ndarray:
        effect = self.scene.actions.get(spec.action)
        moves_to = effect.moves_to if effect is not None else MoveTarget.TARGET
        hand: np.ndarray = self._positions_m[spec.arm].copy()
        hover = np.array([0.0, 0.0, self.scene.hover_m])
        if moves_to is MoveTarget.HAND:
            return hand
        if moves_to is MoveTarget.ORIGIN and spec.subject:
            goal: np.ndarray = self._origins_m[spec.subject] + hover
            return goal
        if spec.target is None or spec.target not in self._positions_m:
            return hand
        if self._holder(spec.target) == spec.arm:
            if moves_to is MoveTarget.APPROACH:
                goal = self._origins_m[spec.target] + hover
                return goal
            return hand
        work_m = self._positions_m[spec.target] + hover
        if moves_to is MoveTarget.APPROACH:
            return _short_of(hand, work_m, self.scene.approach_m)
        return work_m

    def _pair_goals(self, spec: BehaviourSpec) -> dict[str, np.ndarray]:
        """Where each hand of a two-arm behaviour goes (:func:`~sas.world.paired.grip_goals`):
        the meeting point, else the target's work point (the hands stay if it has none)."""
        effect = self.scene.actions.get(spec.action)
        if effect is not None and effect.meet_m is not None:
            point: np.ndarray = np.array(effect.meet_m, dtype=float)
        elif spec.target is not None and spec.target in self._positions_m:
            point = self._work_point(spec.target)
        else:
            return {arm: self._positions_m[arm].copy() for arm in spec.arms}
        subject = self.scene.objects.get(spec.subject or "")
        half_width_m = subject.footprint_radius_m if subject is not None else 0.0
        homes = {arm: self.scene.arms[arm].home_m[1] for arm in spec.arms}
        return grip_goals(point, spec.arms, homes, half_width_m)

    def _pair_refusal(self, spec: BehaviourSpec, effect: ActionEffect) -> str:
        """Why a two-arm behaviour cannot start: an arm that does not reach its point, or a
        handover whose giver does not hold its subject; "" if it can."""
        if effect.meet_m is not None:
            if spec.subject is not None and self._holder(spec.subject) != spec.arm:
                return f"the {spec.arm} hand does not hold {spec.subject} to hand over"
            area = self.scene.area_of(np.array(effect.meet_m, dtype=float))
            for arm in spec.arms:
                if area is not None and area not in self.scene.arms[arm].reaches:
                    return f"{arm} cannot reach the meeting point in the {area} area"
            return ""
        target = spec.target
        if target is None or target not in self._origins_m or self._holder(target) in spec.arms:
            return ""
        for arm in spec.arms:
            area = self._area_out_of_reach(arm, target)
            if area is not None:
                return f"{arm} cannot reach {target} in the {area} area"
        return ""

    def _phased_refusal(self, spec: BehaviourSpec) -> str:
        """Why a learned two-arm leaf cannot start: a disabled arm, no paired primitive, or an
        object in a third hand; "" if it can."""
        for arm in spec.arms:
            if arm in self._disabled:
                return self._disabled[arm]
        if spec.params_ref not in self.pairs:
            return f"no learned paired primitive {spec.params_ref!r} for {spec.task}"
        for name in spec.objects:
            holder = self._holder(name)
            if holder is not None and holder not in spec.arms:
                return f"{name} is in the {holder} hand"
        return ""

    def _phase_goals(self, spec: BehaviourSpec, phase: int) -> dict[str, np.ndarray] | str:
        """The end points of ``phase`` of a learned two-arm leaf (:func:`phase_goals`), or why
        an arm cannot go there."""
        pair = self.pairs[spec.params_ref or ""]
        goals = phase_goals(
            pair.phases[phase],
            roles_of(spec),
            self._positions_m,
            self._frame_position,
            self._holder,
        )
        if isinstance(goals, str):
            return goals
        for arm, goal in goals.items():
            area = self.scene.area_of(goal)
            if area is not None and area not in self.scene.arms[arm].reaches:
                return f"{arm} cannot reach the end of phase {phase + 1} in the {area} area"
        return goals

    def _frame_position(self, arm: str, name: str) -> np.ndarray | None:
        """Where object ``name`` is, as the origin of a learned step of ``arm``: the place it
        was taken from if ``arm`` holds it (as one-arm segments, sas.execution.frames)."""
        if name not in self._origins_m:
            return None
        if self._holder(name) == arm:
            return self._origins_m[name].copy()
        return self._positions_m[name].copy()

    def _phase_finish(self, spec: BehaviourSpec, phase: int) -> str:
        """Apply the grasps and releases of ``phase`` of a learned two-arm leaf; why one failed
        ("" if none did). A grasp closes on the leaf's subject if the hand is near it."""
        pair = self.pairs[spec.params_ref or ""]
        facts = self.scene.hand_facts
        for arm, command in phase_commands(pair.phases[phase], roles_of(spec)):
            held = self._held_by(arm)
            if command == "grasp":
                subject = spec.subject
                if subject is None:
                    return f"the {arm} hand has nothing to grasp in {spec.task}"
                if held is not None:
                    return f"the {arm} hand already holds {held}"
                shape = self.scene.objects.get(subject)
                near_m = self.scene.at_m + self.scene.hover_m
                near_m += shape.footprint_radius_m if shape is not None else 0.0
                distance_m = float(
                    np.linalg.norm(self._positions_m[subject] - self._positions_m[arm])
                )
                if distance_m > near_m + 1e-9:
                    return (
                        f"the {arm} hand closed on nothing: it is {distance_m * 100:.1f} cm "
                        f"from {subject}"
                    )
                changes = ((facts.holding_fact(arm, subject), True), (facts.free_fact(arm), False))
            else:
                if held is None:
                    return f"the {arm} hand holds nothing to release"
                changes = ((facts.free_fact(arm), True), (facts.holding_fact(arm, held), False))
            for fact, holds in changes:
                if fact is not None:
                    self.set_fact(fact, holds)
        self._update_workable()
        self._update_resting()
        return ""

    def _refusal(self, spec: BehaviourSpec) -> str:
        for arm in spec.arms:
            if arm in self._disabled:
                return self._disabled[arm]
        if spec.action not in self.scene.actions:
            return f"the scene does not say what {spec.action!r} does"
        effect = self.scene.actions[spec.action]
        templates = " ".join((*effect.adds, *effect.removes))
        if ("{O}" in templates and spec.subject is None) or (
            "{T}" in templates and spec.target is None
        ):
            return f"{spec.action} needs an object, and {spec.task} names none"
        for name in spec.objects:
            holder = self._holder(name)
            if holder is not None and holder not in spec.arms:
                return f"{name} is in the {holder} hand"
        if spec.followers:
            return self._pair_refusal(spec, effect)
        if spec.target is not None and spec.target in self._origins_m:
            area = self._area_out_of_reach(spec.arm, spec.target)
            if self._holder(spec.target) is None and area is not None:
                return f"{spec.arm} cannot reach {spec.target} in the {area} area"
        return ""

    def _area_out_of_reach(self, arm: str, name: str) -> str | None:
        """The area object ``name`` lies in now if ``arm`` does not reach it, else ``None``."""
        area = self.scene.area_of(self._positions_m[name])
        return area if area is not None and area not in self.scene.arms[arm].reaches else None

    def _apply(self, spec: BehaviourSpec) -> None:
        effect = self._effect(spec.action)
        held = self._held_by(spec.arm)
        values = {
            "{A}": spec.arm,
            "{B}": spec.followers[0] if spec.followers else "",
            "{O}": spec.subject or "",
            "{T}": spec.target or "",
            "{H}": held or "",
            "{G}": (self._object_at(spec.arm) or "") if effect.closes else "",
        }
        adds = list(effect.adds)
        if (
            held is not None
            and spec.target is not None
            and held != spec.target
            and (not effect.holding_targets or spec.target in effect.holding_targets)
            and self._object_at(spec.arm) == spec.target
        ):
            adds += effect.holding_adds
        if not spec.followers:
            for template in effect.removes:
                fact = _fill(template, values)
                if fact is not None:
                    self._remove(fact)
        for template in adds:
            fact = _fill(template, values)
            if fact is not None:
                self._add(fact)
        if spec.followers:  # the transfer rule: the receiver holds before the giver lets go
            for template in effect.removes:
                fact = _fill(template, values)
                if fact is not None:
                    self._remove(fact)
        self._update_workable()
        self._update_resting()

    def _update_resting(self) -> None:
        """Make the resting facts (module docstring) what the objects' places say now."""
        holding = {arm: name for arm in self._arms if (name := self._held_by(arm)) is not None}
        facts = self._resting.facts(self._positions_m, self._origins_m, holding)
        for fact in self._resting_facts - facts:
            self._remove(fact)
        for fact in facts - self._resting_facts:
            self._add(fact)
        self._resting_facts = facts

    def _update_workable(self) -> None:
        """Report which arm may work at each object lying in an area some arm does not reach
        (:mod:`sas.world.workable`); a held object keeps what was told where it was taken."""
        allowed: dict[str, list[str]] = {}
        for name in self._origins_m:
            if self._holder(name) is not None:
                continue
            allowed[name] = [a for a in self._arms if self._area_out_of_reach(a, name) is None]
        held = {f for f in self._workable if f.split(".")[1] not in allowed}
        facts = workable_facts(allowed, self._arms) | held
        for fact in self._workable - facts:
            self._remove(fact)
        for fact in facts - self._workable:
            self._add(fact)
        self._workable = facts

    def _closing_failure(self, spec: BehaviourSpec) -> str:
        """Why a closing action (a grasp) failed when it ended: the hand already held
        something, was at no object, or at another object than its subject; "" if it did not."""
        effect = self.scene.actions.get(spec.action)
        if effect is None or not effect.closes:
            return ""
        held = self._held_by(spec.arm)
        if held is not None:
            return f"the {spec.arm} hand already holds {held}"
        grasped = self._object_at(spec.arm)
        if grasped is not None and (spec.subject is None or grasped == spec.subject):
            return ""
        if grasped is not None:
            return f"the {spec.arm} hand closed on {grasped}, not {spec.subject}"
        where = ""
        if spec.subject is not None:
            hand = self._positions_m[spec.arm]
            distance_m = float(np.linalg.norm(self._work_point(spec.subject) - hand))
            where = f": the hand is {distance_m * 100:.1f} cm from where it grasps {spec.subject}"
        return f"the {spec.arm} hand closed on nothing{where}"

    def _work_point(self, name: str) -> np.ndarray:
        """Where a hand works on object ``name``: ``hover_m`` above it (metres, shape (3,))."""
        point: np.ndarray = self._positions_m[name] + np.array([0.0, 0.0, self.scene.hover_m])
        return point

    def _object_at(self, arm: str) -> str | None:
        """The free object whose work point is nearest the hand of ``arm``, within ``at_m``."""
        hand = self._positions_m[arm]
        best: tuple[float, str] | None = None
        for name in self._origins_m:
            if self._holder(name) is not None:
                continue
            distance_m = float(np.linalg.norm(self._work_point(name) - hand))
            if distance_m <= self.scene.at_m + 1e-9 and (best is None or distance_m < best[0]):
                best = (distance_m, name)
        return best[1] if best is not None else None

    def _holder(self, name: str) -> str | None:
        holding = self.scene.hand_facts.holding_fact
        for arm in self._arms:
            if holding(arm, name) in self._facts:
                return arm
        return None

    def _held_by(self, arm: str) -> str | None:
        holding = self.scene.hand_facts.holding_fact
        for name in self._origins_m:
            if holding(arm, name) in self._facts:
                return name
        return None

    def _move_hand(self, arm: str, position_m: np.ndarray) -> None:
        if not np.array_equal(position_m, self._positions_m[arm]):
            self._positions_m[arm] = position_m
            self._moved.add(arm)
        holding = self.scene.hand_facts.holding_fact
        for name in self._origins_m:
            if holding(arm, name) in self._facts:
                self._carry(name, position_m)

    def _carry(self, name: str, hand_m: np.ndarray) -> None:
        holding = self.scene.hand_facts.holding_fact
        holders = [arm for arm in self._arms if holding(arm, name) in self._facts]
        if len(holders) > 1:  # held by two hands: midway between them
            hand_m = np.mean([self._positions_m[arm] for arm in holders], axis=0)
        below = hand_m - np.array([0.0, 0.0, self.scene.hover_m])
        self._carried.add(name)
        if not np.array_equal(below, self._positions_m[name]):
            self._positions_m[name] = below
            self._moved.add(name)

    def _add(self, fact: str) -> None:
        if fact not in self._facts:
            self._facts.add(fact)
            if fact in self._removed:
                self._removed.discard(fact)
            else:
                self._added.add(fact)

    def _remove(self, fact: str) -> None:
        if fact in self._facts:
            self._facts.discard(fact)
            if fact in self._added:
                self._added.discard(fact)
            else:
                self._removed.add(fact)
        self._settle_released()

    def _settle_released(self) -> None:
        for name in sorted(self._carried):
            if self._holder(name) is None:
                self._carried.discard(name)
                height = self._resting.rest_height_m(
                    name, self._positions_m[name], self._positions_m
                )
                self._rest_z[name] = height
        for name, position in self._positions_m.items():
            if name in self._origins_m and self._holder(name) is None:
                on_table = position.copy()
                on_table[2] = self._rest_z.get(name, self.scene.resting_height_m(name))
                if not np.array_equal(on_table, position):
                    self._positions_m[name] = on_table
                    self._moved.add(name)


def _fill(template: str, values: Mapping[str, str]) -> str | None:
    """``template`` with its placeholders filled; ``None`` if it names one that is unbound."""
    for key, value in values.items():
        if key in template and not value:
            return None
        template = template.replace(key, value)
    return template


def _short_of(start_m: np.ndarray, goal_m: np.ndarray, margin_m: float) -> np.ndarray:
    """The point ``margin_m`` before ``goal_m`` on the line from ``start_m`` (shape (3,),
    metres); ``start_m`` itself if it is already that close."""
    distance_m = float(np.linalg.norm(goal_m - start_m))
    if distance_m <= margin_m:
        return start_m.copy()
    point: np.ndarray = goal_m - (goal_m - start_m) * (margin_m / distance_m)
    return point


def from_request(request: WorldRequest) -> SymbolicWorld:
    """The symbolic world of a request, after checking that the scene fits the LTM; a learned
    LTM's two-arm leaves bring their paired primitives (its sidecar, read only then)."""
    missing = [name for name in request.ltm.objects if name not in request.scene.objects]
    if missing:
        raise InputError(
            f"scene {request.scene.source} has no object {', '.join(missing)} that the task uses"
        )
    arms = tuple(arm for arm in request.ltm.arms if arm in request.scene.arms)
    areas_of = all_in_area(request.scene, request.bottle_area)
    paired = any(p.kind is PrimitiveKind.PAIR for p in request.ltm.primitives)
    pairs = learned_pairs(request.ltm) if paired else {}
    return SymbolicWorld(request.scene, request.seed, arms, areas_of, pairs)

"""A learned two-arm leaf on both arms of a :class:`Plant`: a :class:`PairedPrimitive` played.

A two-arm behaviour (a handover, a two-handed lift or carry) is one behaviour on both arms
(:class:`~sas.world.protocol.BehaviourSpec` with ``followers``), so :class:`PairedMotion` runs
the phases of its :class:`~sas.primitives.paired.PairedPrimitive` in order, each phase's two
steps at once, and moves on when both have ended (the semantics of
:mod:`sas.primitives.paired`):

* ``move`` is a one-arm :class:`~sas.execution.behaviours.PrimitiveMotion` of that arm (a
  :class:`~sas.primitives.LinearDS` as a far-object motion, a :class:`~sas.primitives.DMP` as a
  near-object one) relative to the step's ``frame`` (none: the robot base frame);
* ``grasp`` / ``release`` is a :class:`~sas.execution.behaviours.HandCommand` of that arm on
  the leaf's object, judged from the physics (the hand holds it, or holds nothing);
* ``follow`` couples the hand to the other one (:meth:`Plant.follow`): the whole-body IK keeps
  it at its grip on the object both hands hold while the other arm's step moves it; it ends
  when the other step does. The grip is the one the physics holds (the weld made when this
  hand closed), not the taught ``grip_m`` / ``grip_quat``: the hand closed where the executed
  motion brought it, a few millimetres off the demonstration, and holding it at the taught grip
  instead would pull the object between its two welds;
* ``stay`` holds the hand where it is and ends at once.

The behaviour fails as soon as one step fails, with that step's reason. While a hand follows,
the relative pose of the two hands is compared every control period with the pose they were
coupled at (:meth:`Plant.coupling_error`): :attr:`PairedMotion.coupling` keeps the largest and
mean errors, the carry's figure of how well the object was kept rigid between the hands.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from sas.execution.behaviours import HandCommand, MotionSettings, PrimitiveMotion
from sas.execution.plant import Plant
from sas.language.ast import PrimitiveKind
from sas.primitives import DMP, EulerDMP, LinearDS
from sas.primitives.paired import ArmStep, PairedPrimitive
from sas.world.behaviour import Behaviour
from sas.world.protocol import BehaviourSpec, BehaviourStatus


@dataclass
class CouplingErrors:
    """How far the hands' relative pose drifted while one followed the other: the largest and
    position (m) and angle (rad) errors and the mean position error over ``samples`` control
    periods."""

    samples: int = 0
    max_m: float = 0.0
    max_rad: float = 0.0
    sum_m: float = field(default=0.0, repr=False)

    def add(self, error_m: float, error_rad: float) -> None:
        """Count one control period's errors."""
        self.samples += 1
        self.max_m = max(self.max_m, error_m)
        self.max_rad = max(self.max_rad, error_rad)
        self.sum_m += error_m

    @property
    def mean_m(self) -> float:
        """Mean position error (m), 0 without samples."""
        return self.sum_m / self.samples if self.samples else 0.0


class PairedMotion(Behaviour):
    """A paired primitive executed on the two arms of ``spec`` (see the module docstring)."""

    def __init__(
        self,
        spec: BehaviourSpec,
        plant: Plant,
        primitive: PairedPrimitive,
        settings: MotionSettings | None = None,
    ) -> None:
        super().__init__(spec)
        if len(spec.arms) != 2:
            raise ValueError(f"a paired motion runs on two arms, not {', '.join(spec.arms)}")
        self.plant = plant
        self.primitive = primitive
        self.settings = settings or MotionSettings()
        self.phase = 0
        self.phase_started_s: list[float] = []
        self.ended_s: float | None = None
        self.coupling = CouplingErrors()
        self._now_s = 0.0
        self._steps: dict[str, Behaviour | None] = {}
        self._following: str | None = None

    @property
    def leader(self) -> str:
        """The arm named first in ``both(Leader, Follower)`` (the giver of a handover)."""
        return self.spec.arms[0]

    @property
    def follower(self) -> str:
        """The other arm (the receiver of a handover)."""
        return self.spec.arms[1]

    @property
    def started_s(self) -> float | None:
        """When it started (world time, s); ``None`` before."""
        return self.phase_started_s[0] if self.phase_started_s else None

    def initialise(self, time_s: float) -> None:
        self._now_s = time_s
        self.phase = 0
        self.phase_started_s = []
        self.ended_s = None
        self.coupling = CouplingErrors()
        self._begin(time_s)

    def update(self, time_s: float) -> BehaviourStatus:
        self._now_s = time_s
        while True:
            for arm, step in self._steps.items():
                if step is None or step.status not in (
                    BehaviourStatus.IDLE,
                    BehaviourStatus.RUNNING,
                ):
                    continue
                if step.tick(time_s) is BehaviourStatus.FAILURE:
                    self.failure_reason = (
                        f"{self.spec.task}, phase {self.phase + 1} ({arm}): {step.failure_reason}"
                    )
                    return BehaviourStatus.FAILURE
            if self._following is not None:
                self.coupling.add(*self.plant.coupling_error(self._following))
            if any(
                step is not None and step.status is BehaviourStatus.RUNNING
                for step in self._steps.values()
            ):
                return BehaviourStatus.RUNNING
            self._end_phase()
            self.phase += 1
            if self.phase >= len(self.primitive.phases):
                return BehaviourStatus.SUCCESS
            self._begin(time_s)

    def terminate(self, status: BehaviourStatus) -> None:
        self.ended_s = self._now_s
        for step in self._steps.values():
            if step is not None:
                step.stop()
        self._end_phase()
        for arm in self.spec.arms:
            self.plant.hold_arm(arm)

    def _begin(self, time_s: float) -> None:
        """Start the steps of the current phase (a follower is coupled before its leader's
        first target is sent)."""
        phase = self.primitive.phases[self.phase]
        self.phase_started_s.append(time_s)
        pairs = (
            (self.leader, phase.leader, self.follower),
            (self.follower, phase.follower, self.leader),
        )
        self._steps = {}
        for arm, step, other in pairs:
            if step.action == "follow":
                self.plant.follow(arm, other)
                self._following = arm
                self._steps[arm] = None
            elif step.action == "stay":
                self.plant.hold_arm(arm)
                self._steps[arm] = None
        for arm, step, _ in pairs:
            if arm not in self._steps:
                self._steps[arm] = self._step_behaviour(arm, step)

    def _end_phase(self) -> None:
        """Uncouple a following hand: it holds where it is, as its leader does."""
        if self._following is not None:
            self.plant.hold_arm(self._following)
            self._following = None

    def _step_behaviour(self, arm: str, step: ArmStep) -> Behaviour:
        """The one-arm behaviour of a ``move``, ``grasp`` or ``release`` step."""
        if step.action in ("grasp", "release"):
            kind = PrimitiveKind.GRASP if step.action == "grasp" else PrimitiveKind.RELEASE
            return HandCommand(
                self._arm_spec(arm, kind, self.spec.target), self.plant, self.settings
            )
        position, orientation = step.position, step.orientation
        assert isinstance(position, LinearDS | DMP) and isinstance(orientation, EulerDMP)
        kind = PrimitiveKind.FOA if isinstance(position, LinearDS) else PrimitiveKind.NOA
        spec = self._arm_spec(arm, kind, step.frame or None)
        return PrimitiveMotion(spec, self.plant, position, orientation, self.settings)

    def _arm_spec(self, arm: str, kind: PrimitiveKind, target: str | None) -> BehaviourSpec:
        """The leaf's spec as one arm's part of it (``target``: the step's frame)."""
        return replace(self.spec, arm=arm, followers=(), kind=kind, target=target, params_ref=None)


def unplayable(primitive: PairedPrimitive, arms: tuple[str, ...]) -> str:
    """Why ``primitive`` cannot be played on ``arms`` (empty if it can): a move step whose
    primitives are not a LinearDS or DMP position and an EulerDMP orientation."""
    for number, phase in enumerate(primitive.phases, start=1):
        for arm, step in zip(arms, (phase.leader, phase.follower), strict=True):
            if step.action != "move":
                continue
            position, orientation = step.position, step.orientation
            if not isinstance(position, LinearDS | DMP) or not isinstance(orientation, EulerDMP):
                return (
                    f"phase {number} ({arm}) moves with a {type(position).__name__} position "
                    f"and a {type(orientation).__name__} orientation; the MuJoCo world plays "
                    f"a LinearDS or DMP with an EulerDMP"
                )
    return ""

"""A paired primitive: the learned motion of a two-arm leaf (a handover, a two-handed lift).

A two-arm leaf (``subtask(both(L,F),handover,O)``, :mod:`sas.ltm.arms`) is one behaviour on both
arms, so what it learns is one :class:`PairedPrimitive`: phases that run in order, each with one
:class:`ArmStep` for the leader (the arm named first in ``both(L,F)``) and one for the follower.
A phase ends when both its steps have ended:

* ``move`` — the hand follows ``position`` (a :class:`~sas.primitives.LinearDS` far from an
  object, a :class:`~sas.primitives.DMP` near one), positions relative to the position of the
  object ``frame`` as one-arm segments are (:mod:`sas.execution.frames`; an empty ``frame`` is the
  robot base frame, e.g. a handover's meeting point), and ``orientation``
  (:class:`~sas.primitives.EulerDMP`, robot base frame); it ends when the motion has;
* ``grasp`` / ``release`` — the gripper command and its wait;
* ``follow`` — the hand keeps ``grip_m`` / ``grip_quat`` (w, x, y, z), its pose in the frame of
  the object this arm holds, which the other arm moves, so the two hands keep the demonstrated
  relative pose; it ends when the other arm's step ends;
* ``stay`` — the hand keeps where it is; it ends at once (it does not hold the phase open).

The symbolic world (:mod:`sas.world.phased`) and the MuJoCo world both follow these semantics.
A learned LTM binds the leaf to one ``primitive(..., pair, both(L,F), O, "ref")``; the sidecar
keeps the steps under ``<ref>.phase<N>.<leader|follower>.position|orientation|grip``
(:mod:`sas.primitives.storage`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sas.arrays import FloatArray
from sas.errors import InputError
from sas.primitives.base import Primitive

#: What an arm does in one phase (module docstring).
ACTIONS = ("move", "grasp", "release", "follow", "stay")

#: The two roles of a phase, in the order of ``both(Leader, Follower)``.
ROLES = ("leader", "follower")


@dataclass(frozen=True, eq=False)
class ArmStep:
    """One arm's part in one phase of a paired primitive (module docstring for each action)."""

    action: str  # "move" | "grasp" | "release" | "follow" | "stay"
    position: Primitive | None = None
    orientation: Primitive | None = None
    frame: str = ""
    grip_m: FloatArray | None = None
    grip_quat: FloatArray | None = None

    def __post_init__(self) -> None:
        if self.action not in ACTIONS:
            raise InputError(f"arm step action {self.action!r} is none of {', '.join(ACTIONS)}")
        if self.action == "move" and (self.position is None or self.orientation is None):
            raise InputError("a 'move' step needs a position and an orientation primitive")
        if self.action != "move" and (self.position is not None or self.orientation is not None):
            raise InputError(f"a {self.action!r} step has no motion primitives")
        if self.action == "follow":
            if self.grip_m is None or self.grip_quat is None:
                raise InputError("a 'follow' step needs grip_m and grip_quat")
            grip = np.asarray(self.grip_m, dtype=np.float64)
            quat = np.asarray(self.grip_quat, dtype=np.float64)
            if grip.shape != (3,) or quat.shape != (4,):
                raise InputError(
                    f"a 'follow' step's grip_m must have shape (3,) and grip_quat (4,), "
                    f"got {grip.shape} and {quat.shape}"
                )
            if not (np.all(np.isfinite(grip)) and np.all(np.isfinite(quat))):
                raise InputError("a 'follow' step's grip must be finite")
            norm = float(np.linalg.norm(quat))
            if abs(norm - 1.0) > 1e-6:
                raise InputError(f"a 'follow' step's grip_quat must be a unit quaternion ({norm})")
            object.__setattr__(self, "grip_m", grip)
            object.__setattr__(self, "grip_quat", quat)
        elif self.grip_m is not None or self.grip_quat is not None:
            raise InputError(f"a {self.action!r} step has no grip")

    @property
    def ends_at_once(self) -> bool:
        """Whether the step never holds its phase open (``stay``)."""
        return self.action == "stay"


@dataclass(frozen=True)
class PairedPhase:
    """One phase: the leader's step and the follower's, run at the same time."""

    leader: ArmStep
    follower: ArmStep

    def __post_init__(self) -> None:
        if self.leader.action == "follow" and self.follower.action == "follow":
            raise InputError("in a phase at most one arm follows the other")

    def step(self, role: str) -> ArmStep:
        """The step of ``role`` (``leader`` or ``follower``)."""
        if role not in ROLES:
            raise InputError(f"no role {role!r} (roles: {', '.join(ROLES)})")
        return self.leader if role == "leader" else self.follower


@dataclass(frozen=True)
class PairedPrimitive:
    """The phases of a learned two-arm leaf, in the order they run."""

    phases: tuple[PairedPhase, ...]

    def __post_init__(self) -> None:
        if not self.phases:
            raise InputError("a paired primitive needs at least one phase")


def step_key(ref: str, phase: int, role: str, part: str) -> str:
    """``<ref>.phase<N>.<role>.<part>``: where a step's ``part`` (``position``,
    ``orientation``, ``grip``) is kept in a sidecar; phases count from 1."""
    return f"{ref}.phase{phase}.{role}.{part}"

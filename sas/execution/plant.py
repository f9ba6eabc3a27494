"""What an executing behaviour needs of the robot and its surroundings: the :class:`Plant`.

The MuJoCo world (:class:`sas.sim.mujoco_world.MujocoWorld`) implements it; the behaviours of
:mod:`sas.execution.behaviours` are written against it only, so they do not know about MuJoCo.
Positions are metres in the robot base frame, rotations (3, 3) hand-to-base.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

from sas.arrays import FloatArray
from sas.execution.clearance import Carried, Surroundings

if TYPE_CHECKING:
    from sas.world.behaviour import Behaviour


class Plant(Protocol):
    """The robot's arms, hands and the objects around them, as behaviours see them."""

    @property
    def control_period_s(self) -> float:
        """Period (s) at which behaviours are updated (the control rate's inverse)."""
        ...

    def commanded_hand_pose(self, arm: str) -> tuple[FloatArray, FloatArray]:
        """Hand position (3,) and rotation (3, 3) at the arm's current joint command."""
        ...

    def measured_hand_pose(self, arm: str) -> tuple[FloatArray, FloatArray]:
        """Hand position (3,) and rotation (3, 3) as the physics has it now."""
        ...

    def measured_hand_position(self, arm: str) -> FloatArray:
        """Hand position (3,) as the physics has it now (cheaper than the whole pose)."""
        ...

    def object_position(self, name: str) -> FloatArray:
        """Where object ``name`` is now, shape (3,), an array of the caller's own (a segment
        keeps it as its frame's origin)."""
        ...

    def holder(self, name: str) -> str | None:
        """The arm whose hand holds ``name``, ``None`` if no hand does."""
        ...

    def taken_from(self, name: str) -> FloatArray:
        """Where ``name`` was when a hand last took it (also from another hand), its place at
        the start if never, (3,), an array of the caller's own."""
        ...

    def approach_heading(self, arm: str, target: str, origin_m: FloatArray) -> float | None:
        """Horizontal heading (rad) along which ``arm`` approaches ``target`` standing at
        ``origin_m`` (3,) now; ``None`` if it has none (the target is straight above the arm)."""
        ...

    def surroundings(self, arm: str) -> Surroundings:
        """What a motion of ``arm`` must clear: every object no hand holds, its own target too
        (a reach must come down onto its bottle, not sweep into its cap from the side)."""
        ...

    def carried(self, arm: str) -> Carried | None:
        """The object ``arm`` holds as offsets from its hand, ``None`` if the hand is free."""
        ...

    def set_hand_target(self, arm: str, position_m: FloatArray, rotation: FloatArray) -> None:
        """Drive ``arm``'s hand toward a pose (whole-body IK at the control rate)."""
        ...

    def hold_arm(self, arm: str) -> None:
        """Stop driving ``arm``: its hand keeps its current commanded pose."""
        ...

    def follow(self, follower: str, leader: str) -> None:
        """Keep ``follower``'s hand at its grip on the object both hands hold while
        ``leader``'s moves it (until :meth:`hold_arm` of the follower)."""
        ...

    def coupling_error(self, follower: str) -> tuple[float, float]:
        """How far the following hand is from its pose relative to its leader's hand now:
        position (m) and angle (rad)."""
        ...

    def set_gripper(self, arm: str, closed: bool) -> str | None:
        """Close or open ``arm``'s gripper; returns what the hand now holds (``None``: nothing)."""
        ...

    def held(self, arm: str) -> str | None:
        """What ``arm``'s hand holds, read from the physics (``None`` if free)."""
        ...

    def shared_area_blocker(self, behaviour: Behaviour, target_m: FloatArray) -> str | None:
        """The arm that keeps ``behaviour``, moving towards ``target_m`` (3,), out of the
        shared area now; ``None`` if it may move on (:mod:`sas.execution.shared_area`). Asked
        every control period, the segment's clock stopped while it waits."""
        ...

"""Paired primitives for the shipped handover task fitted from straight-line demonstrations:
each move step is a LinearDS (a DMP for ``near``) fitted to a minimum-jerk straight line and an
EulerDMP fitted to a slerp between two side-grasp rotations, each hand's positions relative to
its step's frame object, as the teacher's would be (real learned primitives, not stubs)."""

from __future__ import annotations

import numpy as np

from sas.arrays import FloatArray
from sas.execution.withdrawal import minimum_jerk
from sas.primitives import DMP, EulerDMP, LinearDS
from sas.primitives.paired import ArmStep, PairedPhase, PairedPrimitive
from sas.primitives.rotations import slerp_matrices
from sas.sim.grasping import side_grasp_rotation

#: Hand rotations: the giver's and the receiver's in a handover, each hand's at a tray end.
GIVING = side_grasp_rotation(np.array([0.3, -1.0, 0.0]))
RECEIVING = side_grasp_rotation(np.array([0.3, 1.0, 0.0]))
LEFT_END = side_grasp_rotation(np.array([0.0, -1.0, 0.0]))
RIGHT_END = side_grasp_rotation(np.array([0.0, 1.0, 0.0]))
#: The handover's meeting point (robot base frame), the receiver's grip above the giver's.
MEET_M = np.array([0.45, 0.0, 1.0])
ABOVE_M = 0.05
#: The tray's half length (its hands' offsets along y) and the lift over the table (m).
TRAY_HALF_M = 0.11
LIFT_M = 0.12


def move(
    start_m: FloatArray,
    goal_m: FloatArray,
    start_rotation: FloatArray,
    goal_rotation: FloatArray,
    frame: str = "",
    duration_s: float = 1.5,
    near: bool = False,
) -> ArmStep:
    """A move step fitted to a straight minimum-jerk line (positions relative to ``frame``)."""
    times = np.linspace(0.0, duration_s, round(duration_s * 100) + 1)
    progress = minimum_jerk(times / duration_s)
    path = start_m + (goal_m - start_m) * progress[:, None]
    position = (DMP if near else LinearDS).fit(times, path)
    rotations = slerp_matrices(start_rotation, goal_rotation, progress)
    return ArmStep("move", position, EulerDMP.fit_rotations(times, rotations), frame)


STAY = ArmStep("stay")
GRASP = ArmStep("grasp")
RELEASE = ArmStep("release")
FOLLOW = ArmStep(
    "follow",
    grip_m=np.array([0.0, -2 * TRAY_HALF_M, 0.0]),
    grip_quat=np.array([1.0, 0.0, 0.0, 0.0]),
)


def handover() -> PairedPrimitive:
    """Left (holding the cup at its centre) brings it to the meeting point while right comes
    to 5 cm above the left's grip; right closes, left opens, left withdraws."""
    giver_from = MEET_M + np.array([-0.05, 0.15, -0.1])
    receiver_from = np.array([-0.05, -0.2, ABOVE_M])
    receiver_at = np.array([0.0, 0.0, ABOVE_M])
    return PairedPrimitive(
        (
            PairedPhase(
                move(giver_from, MEET_M, GIVING, GIVING),
                move(
                    receiver_from,
                    receiver_at,
                    RECEIVING,
                    RECEIVING,
                    frame="cup",
                    duration_s=2.0,
                    near=True,
                ),
            ),
            PairedPhase(STAY, GRASP),
            PairedPhase(RELEASE, STAY),
            PairedPhase(
                move(MEET_M, MEET_M + np.array([-0.1, 0.2, 0.0]), GIVING, GIVING, duration_s=1.0),
                STAY,
            ),
        )
    )


def lift_tray(off_m: FloatArray | None = None) -> PairedPrimitive:
    """Both hands come down to the tray's two ends (moved by ``off_m``) and close on them."""
    off = np.zeros(3) if off_m is None else off_m
    left_at = np.array([0.0, TRAY_HALF_M, 0.0]) + off
    right_at = np.array([0.0, -TRAY_HALF_M, 0.0]) + off
    above = np.array([-0.05, 0.0, 0.2])
    return PairedPrimitive(
        (
            PairedPhase(
                move(left_at + above, left_at, LEFT_END, LEFT_END, frame="tray", near=True),
                move(right_at + above, right_at, RIGHT_END, RIGHT_END, frame="tray", near=True),
            ),
            PairedPhase(GRASP, GRASP),
        )
    )


def carry_tray(rest_above_stand_m: float) -> PairedPrimitive:
    """Left carries the tray (right following) until it rests ``rest_above_stand_m`` above the
    stand's centre, both open, both lift their hands."""
    left_from = np.array([-0.19, TRAY_HALF_M, rest_above_stand_m])
    left_at = np.array([0.0, TRAY_HALF_M, rest_above_stand_m])
    right_at = np.array([0.0, -TRAY_HALF_M, rest_above_stand_m])
    up = np.array([0.0, 0.0, 0.12])
    return PairedPrimitive(
        (
            PairedPhase(move(left_from, left_at, LEFT_END, LEFT_END, frame="stand"), FOLLOW),
            PairedPhase(RELEASE, RELEASE),
            PairedPhase(
                move(left_at, left_at + up, LEFT_END, LEFT_END, frame="stand", duration_s=1.0),
                move(right_at, right_at + up, RIGHT_END, RIGHT_END, frame="stand", duration_s=1.0),
            ),
        )
    )

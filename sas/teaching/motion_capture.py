"""The paper's 11 upper-body parts (Sec. III-A) and a recording of them, as read from a motion
capture file (:func:`sas.teaching.mvnx.read_mvnx`, which says where each part comes from)."""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from sas.arrays import FloatArray
from sas.primitives.rotations import matrix_from_quaternion


class BodyPart(enum.Enum):
    """The 11 upper-body parts that the paper reads from the suit (Sec. III-A)."""

    STERNUM = "sternum"
    PELVIS = "pelvis"
    HEAD = "head"
    LEFT_SHOULDER = "left_shoulder"
    LEFT_ELBOW = "left_elbow"
    LEFT_WRIST = "left_wrist"
    LEFT_HAND = "left_hand"
    RIGHT_SHOULDER = "right_shoulder"
    RIGHT_ELBOW = "right_elbow"
    RIGHT_WRIST = "right_wrist"
    RIGHT_HAND = "right_hand"


#: Column order of the parts in :class:`MotionCapture` arrays.
BODY_PARTS: tuple[BodyPart, ...] = tuple(BodyPart)
#: Column of each part in those arrays.
PART_COLUMN = {part: column for column, part in enumerate(BODY_PARTS)}


@dataclass(frozen=True, eq=False)
class MotionCapture:
    """The 11 body parts of a recording, one row per normal frame, in the Xsens world frame.

    ``times_s`` shape (n,) starts at 0 at the first normal frame (``start_time_s`` is that
    frame's own time); ``positions_m`` shape (n, 11, 3) and ``orientations_wxyz`` shape
    (n, 11, 4) have their parts in :data:`BODY_PARTS` order.
    """

    source: str
    frame_rate_hz: float
    start_time_s: float
    times_s: FloatArray
    positions_m: FloatArray
    orientations_wxyz: FloatArray

    def __len__(self) -> int:
        return int(self.times_s.shape[0])

    def position(self, part: BodyPart) -> FloatArray:
        """Positions of ``part``, shape (n, 3), metres, Xsens world frame."""
        return self.positions_m[:, PART_COLUMN[part], :]

    def orientation(self, part: BodyPart) -> FloatArray:
        """Rotation matrices of ``part`` (part frame to world), shape (n, 3, 3)."""
        quaternions = self.orientations_wxyz[:, PART_COLUMN[part], :]
        return matrix_from_quaternion(
            quaternions / np.linalg.norm(quaternions, axis=-1, keepdims=True)
        )

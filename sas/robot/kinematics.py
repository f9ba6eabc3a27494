"""Pinocchio kinematic quantities at one configuration, as the IK tasks need them.

:class:`KinematicState` computes frame placements (and joint Jacobians, on first use) once per
configuration and hands out the columns of the joints the IK currently drives (``active``), so
every task sees the same, consistent linearisation: for the IK's reports and errors and the
tasks' own velocities. The IK step itself reads Pinocchio's data directly, for its compiled
kernel (:mod:`sas.robot.ik`).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pinocchio as pin

from sas.arrays import FloatArray, IntArray
from sas.robot.model import RobotModel


class KinematicState:
    """Frame placements and Jacobians of ``robot`` at configuration ``q`` (Pinocchio order).

    ``active`` (shape (n,)) are the coordinates the IK moves; Jacobians are restricted to those
    columns, expressed in the LOCAL_WORLD_ALIGNED frame (origin velocity and angular velocity
    in world axes), which matches position errors and ``log3(R_target R^T)``.
    """

    def __init__(
        self,
        robot: RobotModel,
        q: FloatArray,
        active: IntArray,
        columns: Mapping[int, int] | None = None,
    ) -> None:
        self.robot = robot
        self.q = q
        self.active = active
        self._column = (
            columns
            if columns is not None
            else {int(index): column for column, index in enumerate(active)}
        )
        self._jacobians_ready = False
        pin.framesForwardKinematics(robot.model, robot.data, q)
        #: Pinocchio's frame placements, read in place (a reference, not a copy: asking the
        #: data for them costs as much as reading one, and a period reads several).
        self._placements = robot.data.oMf

    def column(self, q_index: int) -> int | None:
        """Column of coordinate ``q_index`` among the active ones, ``None`` if it is fixed."""
        return self._column.get(q_index)

    def position(self, frame_id: int) -> FloatArray:
        """World position (3,) m of a frame."""
        return np.array(self._placements[frame_id].translation)

    def rotation(self, frame_id: int) -> FloatArray:
        """World rotation (3, 3) of a frame."""
        return np.array(self._placements[frame_id].rotation)

    def placement(self, frame_id: int) -> pin.SE3:
        """Pinocchio's own world placement of a frame, not a copy: it changes with the next
        state, so read it at once (the IK's hand errors, asked every control period)."""
        return self._placements[frame_id]

    def point(self, frame_id: int, offset_m: FloatArray) -> FloatArray:
        """World position (3,) m of a point given in a frame's coordinates."""
        return np.asarray(self._placements[frame_id].act(offset_m))  # a new array already

    def point_jacobian(self, frame_id: int, offset_m: FloatArray) -> FloatArray:
        """Linear Jacobian (3, n_active) of a point fixed in a frame (``offset_m`` in its axes)."""
        jacobian = self.jacobian(frame_id)
        x, y, z = self._placements[frame_id].rotation.dot(offset_m)
        lever_cross = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
        return np.asarray(jacobian[:3] - lever_cross.dot(jacobian[3:]))

    def jacobian(self, frame_id: int) -> FloatArray:
        """Jacobian (6, n_active) of a frame: linear rows first, then angular."""
        columns: FloatArray = self.full_jacobian(frame_id)[:, self.active]  # a copy: fancy indexing
        return columns

    def full_jacobian(self, frame_id: int) -> FloatArray:
        """Jacobian (6, nv) of a frame over every coordinate, active or not (a new array)."""
        if not self._jacobians_ready:  # only the tasks' velocities need them, not a report
            pin.computeJointJacobians(self.robot.model, self.robot.data, self.q)
            self._jacobians_ready = True
        full: FloatArray = pin.getFrameJacobian(
            self.robot.model, self.robot.data, frame_id, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        )
        return full

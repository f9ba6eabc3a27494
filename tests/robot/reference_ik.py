"""The whole-body IK step written plainly in numpy: the reference the compiled kernel is held to.

The same iteration as :meth:`sas.robot.ik.WholeBodyIK.step` (see its module docstring), built
from the tasks' own ``velocity`` methods, Pinocchio's Jacobians through :class:`KinematicState`,
explicit projectors and ``np.linalg.solve``: slow, and easy to check against the docstring.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pinocchio as pin

from sas.arrays import FloatArray
from sas.robot.ik import HandTarget, WholeBodyIK
from sas.robot.kinematics import KinematicState

PROJECTOR_DAMPING = 1e-4


def clipped(vector: FloatArray, limit: float) -> FloatArray:
    """``vector`` shortened to length ``limit`` if it is longer."""
    length = float(np.linalg.norm(vector))
    return vector if length <= limit else vector * (limit / length)


def hand_task(
    ik: WholeBodyIK, state: KinematicState, targets: Mapping[str, HandTarget], arms: tuple[str, ...]
) -> tuple[FloatArray, FloatArray]:
    """The active hands' Jacobian rows and clipped errors, stacked."""
    rows, errors = [], []
    for arm in arms:
        target = targets[arm]
        frame = ik.robot.frame_id(ik.robot.description.arm(arm).hand_body)
        jacobian = state.jacobian(frame)
        placement = state.placement(frame)
        errors.append(
            clipped(np.asarray(target.position_m) - placement.translation, ik.settings.max_step_m)
        )
        rows.append(jacobian[:3])
        if target.rotation is not None:
            angular = pin.log3(np.asarray(target.rotation) @ placement.rotation.T)
            errors.append(clipped(angular, ik.settings.max_step_rad))
            rows.append(jacobian[3:])
    return np.concatenate(rows), np.concatenate(errors)


def dls(
    jacobian: FloatArray,
    error: FloatArray,
    constraints: FloatArray,
    preferences: FloatArray,
    locked: FloatArray,
    damping: float,
) -> FloatArray:
    """``J# e + N1 (v_c + v_p) + (N2 - N1) v_p`` with the projectors formed explicitly."""
    n = jacobian.shape[1]

    def projector(matrix: FloatArray) -> FloatArray:
        gram = matrix @ matrix.T + PROJECTOR_DAMPING**2 * np.eye(len(matrix))
        return np.eye(n) - matrix.T @ np.linalg.solve(gram, matrix)

    gram = jacobian @ jacobian.T + damping**2 * np.eye(len(jacobian))
    first = projector(jacobian)
    step = jacobian.T @ np.linalg.solve(gram, error) + first @ (constraints + preferences)
    if len(locked) and preferences.any():
        second = projector(np.vstack([jacobian, locked]))
        step = step + (second - first) @ preferences
    return step


def reference_step(ik: WholeBodyIK, q: FloatArray, targets: Mapping[str, HandTarget]) -> FloatArray:
    """One DLS iteration with saturation in the null space, as the module docstring has it."""
    arms = tuple(arm for arm in (a.name for a in ik.robot.description.arms) if arm in targets)
    if not arms:
        return q.copy()
    active = ik.active_indices(arms)
    state = KinematicState(ik.robot, q, active)
    jacobian, error = hand_task(ik, state, targets, arms)
    velocities = {task.name: task.velocity(state, arms) for task in ik.tasks}
    preferences = velocities["shoulder_posture"] + velocities["joint_range"]
    constraints = velocities["torso_bounds"] + velocities["elbow_sphere"]
    locked = np.eye(len(active))[velocities["torso_bounds"].nonzero()[0]]
    q_active, low, high = q[active], ik.robot.lower_rad[active], ik.robot.upper_rad[active]
    step = dls(jacobian, error, constraints, preferences, locked, ik.settings.damping)
    unclipped = q_active + step
    reached = np.clip(unclipped, low, high)
    saturated = beyond = reached != unclipped
    while beyond.any():  # a joint carried past a limit goes to it; the others solve again
        held = np.where(saturated, reached - q_active, 0.0)
        free = ~saturated
        step = dls(
            jacobian * free,
            error - jacobian @ held,
            constraints * free,
            preferences * free,
            locked * free,
            ik.settings.damping,
        )
        step = np.where(saturated, held, step)
        unclipped = q_active + step
        reached = np.clip(unclipped, low, high)
        beyond = free & (reached != unclipped)
        saturated = saturated | beyond
    q_next = q.copy()
    q_next[active] = reached
    return q_next

"""The simulated robot following the human during teaching (paper Sec. III-A).

As the teacher watches the robot in simulation, the retargeted hand poses (Eq. (1), from
:mod:`sas.teaching.retarget`) drive the MuJoCo robot through its whole-body IK controller, one
control step per suit frame, and the teacher's ``close``/``open`` commands close and open the
robot's gripper, so the robot really grasps, carries and pours the bottles and the kitchen's
physics reports what happened (taken, used). Objects start where the teaching scene puts them.
The poses and commands come in as arrays and booleans, so the simulator needs nothing of the
teaching package.

The controller's ramp limits are raised for following (a human reaches faster than the 0.4 m/s
the executor uses near bottles), and it runs a few IK iterations per frame.
"""

from __future__ import annotations

import contextlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sas.arrays import FloatArray

FOLLOW_SPEED_M_S = 1.5
FOLLOW_ANGULAR_SPEED_RAD_S = 6.0
FOLLOW_IK_ITERATIONS = 3


@dataclass(frozen=True)
class FollowReport:
    """How well the robot followed: hand tracking error (m), grasps, the physics' facts."""

    arm: str
    samples: int
    median_error_m: float
    p95_error_m: float
    grasped: tuple[str | None, ...]
    facts: frozenset[str]
    video: Path | None


def follow_in_mujoco(
    arm: str,
    times_s: FloatArray,
    positions_m: FloatArray,
    rotations: FloatArray,
    grips: Mapping[int, Sequence[bool]],
    objects_m: Mapping[str, Sequence[float]],
    video: str | Path | None = None,
    fps: float = 10.0,
) -> FollowReport:
    """Drive the MuJoCo robot's ``arm`` through the hand poses ``positions_m`` (n, 3) and
    ``rotations`` (n, 3, 3) at ``times_s``; ``grips`` by sample index closes (True) or opens
    (False) its gripper, in order; ``objects_m`` are the objects' starting positions."""
    from sas.robot.controller import ControllerSettings, WholeBodyController
    from sas.sim.kitchen import KitchenSim
    from sas.sim.render import VideoWriter

    positions = {name: np.array(p) for name, p in objects_m.items()}
    sim = KitchenSim.build(object_positions=positions)
    settings = ControllerSettings(
        control_period_s=float(np.median(np.diff(times_s))) if len(times_s) > 1 else 0.01,
        max_speed_m_s=FOLLOW_SPEED_M_S,
        max_angular_speed_rad_s=FOLLOW_ANGULAR_SPEED_RAD_S,
        iterations_per_update=FOLLOW_IK_ITERATIONS,
    )
    controller = WholeBodyController(sim, settings)
    every = max(1, round(1.0 / (fps * settings.control_period_s)))
    errors = np.empty(len(times_s))
    grasped: list[str | None] = []
    with contextlib.ExitStack() as stack:
        stack.callback(sim.close)
        writer = stack.enter_context(VideoWriter(video, fps)) if video is not None else None
        for k in range(len(times_s)):
            controller.set_target(arm, positions_m[k], rotations[k])
            controller.step()
            sim.step(controller.substeps)
            for closed in grips.get(k, ()):
                if closed:
                    grasped.append(sim.set_gripper(arm, closed=True))
                else:
                    sim.set_gripper(arm, closed=False)
            reached = sim.hand_pose(arm).position_m
            errors[k] = float(np.linalg.norm(reached - positions_m[k]))
            if writer is not None and k % every == 0:
                writer.append(sim.render())
        facts = sim.facts()
    return FollowReport(
        arm=arm,
        samples=len(errors),
        median_error_m=float(np.median(errors)),
        p95_error_m=float(np.percentile(errors, 95)),
        grasped=tuple(grasped),
        facts=facts,
        video=Path(video) if video is not None else None,
    )

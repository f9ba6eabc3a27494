"""Rates and limits of the MuJoCo world (:class:`~sas.sim.mujoco_world.MujocoWorld`)."""

from __future__ import annotations

from dataclasses import dataclass, field

from sas.execution.behaviours import MotionSettings
from sas.robot.controller import ControllerSettings


@dataclass(frozen=True)
class MujocoWorldSettings:
    """Rates and limits of the MuJoCo world.

    ``control_period_s`` (0.01 s: the suit's 100 Hz) is the behaviours' and the IK's period;
    the physics steps at the model's 2 ms under it. An arm that does not take part in the run
    rests with its hand at ``rest_m`` (y mirrored to its side: beside the body, below the
    shoulder, off the table), out of the working arm's way (held there in the world: resting in
    the torso's frame instead makes the IK lose both arms on far reaches). The hand rests at
    table height: 10 cm higher, the working forearm touched its fingers when it reached over
    it for a bottle at the far side (docs/execution.md, *Where the settings come from*). The
    controller's
    ramp limits are raised above the teacher's hand speeds (the primitives are smooth: the ramp
    only guards against jumps), and one DLS iteration per control step is enough to track
    targets that move at most a centimetre a step (two give the same runs, 20 % slower).
    """

    control_period_s: float = 0.01
    position_tolerance_m: float = 1e-3
    rest_m: tuple[float, float, float] = (0.10, 0.40, 0.80)
    motion: MotionSettings = field(default_factory=MotionSettings)
    controller: ControllerSettings = field(
        default_factory=lambda: ControllerSettings(
            control_period_s=0.01,
            max_speed_m_s=1.5,
            max_angular_speed_rad_s=4.0,
            iterations_per_update=1,
        )
    )

"""The whole-body Cartesian controller drives the MuJoCo robot: ramps, tracking, idle arms."""

from __future__ import annotations

import itertools

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from sas.arrays import length, length3
from sas.errors import InputError
from sas.robot.controller import ControllerSettings, WholeBodyController
from sas.robot.model import JointMap, RobotModel, norm
from sas.sim.grasping import side_grasp_rotation
from sas.sim.kitchen import KitchenSim


def _run(kitchen: KitchenSim, controller: WholeBodyController, seconds: float) -> None:
    for _ in range(round(seconds / controller.settings.control_period_s)):
        controller.update()
        kitchen.step(controller.substeps)


def test_substeps_cover_the_control_period() -> None:
    kitchen = KitchenSim.build(seed=0)
    controller = WholeBodyController(kitchen)
    assert controller.substeps * kitchen.dt_s == pytest.approx(0.01)


def test_hand_reaches_a_target_in_the_physics_to_a_millimetre() -> None:
    kitchen = KitchenSim.build(seed=0)
    controller = WholeBodyController(kitchen)
    target = np.array([0.45, 0.10, 1.05])
    rotation = side_grasp_rotation(np.array([1.0, 0.0, 0.0]))
    controller.set_target("left", target, rotation)
    _run(kitchen, controller, 2.0)
    report = controller.update()
    assert report.converged, report.describe()
    pose = kitchen.hand_pose("left")
    assert np.linalg.norm(pose.position_m - target) < 1e-3
    assert np.allclose(pose.rotation(), rotation, atol=0.02)


def test_commanded_pose_is_ramped_not_jumped() -> None:
    kitchen = KitchenSim.build(seed=0)
    settings = ControllerSettings()
    controller = WholeBodyController(kitchen, settings)
    start = kitchen.hand_pose("right").position_m
    controller.set_target("right", start + np.array([0.2, 0.0, 0.0]), None)
    step_limit = settings.max_speed_m_s * settings.control_period_s
    previous = start
    for _ in range(20):
        controller.update()
        kitchen.step(controller.substeps)
        position, _ = controller.robot.frame_pose(controller.q_command, "right_hand_tcp")
        assert np.linalg.norm(position - previous) <= step_limit + 1e-4
        previous = position
    assert np.linalg.norm(previous - start) > 10 * step_limit


def test_idle_arm_holds_its_hand_while_the_other_uses_the_torso() -> None:
    kitchen = KitchenSim.build(seed=0)
    controller = WholeBodyController(kitchen)
    idle_start = kitchen.hand_pose("right").position_m
    controller.set_target("left", np.array([0.5, -0.35, 0.95]), None)  # across: torso turns
    _run(kitchen, controller, 2.5)
    torso_yaw = kitchen.data.qpos[kitchen.model.jnt_qposadr[kitchen.model.joint("torso_yaw").id]]
    assert abs(torso_yaw) > 0.05
    assert np.linalg.norm(kitchen.hand_pose("right").position_m - idle_start) < 5e-3


def test_clear_target_stops_the_arm_where_it_is() -> None:
    kitchen = KitchenSim.build(seed=0)
    controller = WholeBodyController(kitchen)
    controller.set_target("left", np.array([0.45, 0.25, 1.1]), None)
    _run(kitchen, controller, 0.3)
    controller.clear_target("left")
    stopped, _ = controller.robot.frame_pose(controller.q_command, "left_hand_tcp")
    assert np.linalg.norm(stopped - np.array([0.45, 0.25, 1.1])) > 0.05  # stopped on the way
    _run(kitchen, controller, 0.5)
    assert "left" not in controller.targets()
    assert np.linalg.norm(kitchen.hand_pose("left").position_m - stopped) < 2e-3


def test_unreachable_target_is_reported_not_converged() -> None:
    kitchen = KitchenSim.build(seed=0)
    controller = WholeBodyController(kitchen)
    controller.set_target("left", np.array([1.5, 0.3, 1.0]), None)
    _run(kitchen, controller, 3.0)
    report = controller.update()
    assert not report.converged
    assert report.errors["left"].position_m > 0.3


@pytest.mark.parametrize(
    ("position", "rotation"),
    [
        (np.zeros(2), None),
        (np.array([0.4, np.nan, 1.0]), None),
        (np.zeros(3), np.ones((3, 3))),
        (np.zeros(3), np.diag([1.0, np.nan, 1.0])),
    ],
)
def test_bad_targets_are_refused(position: np.ndarray, rotation: np.ndarray | None) -> None:
    kitchen = KitchenSim.build(seed=0)
    controller = WholeBodyController(kitchen)
    with pytest.raises(InputError):
        controller.set_target("left", position, rotation)


def test_a_rotation_is_checked_as_numpy_would() -> None:
    """set_target's rotation check (Python floats) accepts and refuses what ``max |RᵀR − I|
    <= 1e-6`` does: rotations, rotations off by amounts either side of the tolerance, a
    scaled one, and ones with an infinity or a NaN."""
    kitchen = KitchenSim.build(seed=0)
    controller = WholeBodyController(kitchen)
    generator = np.random.default_rng(0)
    position = np.array([0.4, 0.2, 1.0])
    accepted = 0
    for scale in (0.0, 1e-8, 1e-7, 3e-7, 2e-6, 1e-5, 1e-3):
        for _ in range(40):
            rotation = pin.exp3(generator.normal(size=3))
            rotation = rotation + scale * generator.normal(size=(3, 3))
            deviation = float(np.abs(rotation.T @ rotation - np.eye(3)).max())
            if abs(deviation - 1e-6) < 1e-9:
                continue  # where the two products' last bits could decide
            if deviation <= 1e-6:
                controller.set_target("left", position, rotation)
                accepted += 1
            else:
                with pytest.raises(InputError):
                    controller.set_target("left", position, rotation)
    assert 0 < accepted < 7 * 40
    for bad in (np.inf, -np.inf, np.nan):
        rotation = np.eye(3)
        rotation[2, 1] = bad
        with pytest.raises(InputError):
            controller.set_target("left", position, rotation)
    with pytest.raises(InputError):
        controller.set_target("left", position, 1.001 * np.eye(3))
    for first, second in itertools.combinations(range(3), 2):
        sheared = np.eye(3)  # unit columns, but these two 1e-3 rad off square to each other
        sheared[:, second] = np.sin(1e-3) * sheared[:, first] + np.cos(1e-3) * sheared[:, second]
        with pytest.raises(InputError):
            controller.set_target("left", position, sheared)


def test_the_lengths_in_floats_are_those_of_the_vectors() -> None:
    """length3 of a vector's three floats (the ramp's and the segments' per-period lengths) is
    length of the vector (its BLAS dot) and the controller's norm, bit for bit, from
    micrometres to metres and for offsets of nearly equal points."""
    generator = np.random.default_rng(1)
    for scale in (1e-6, 1e-3, 1.0, 30.0):
        for _ in range(5_000):
            first = generator.normal(size=3) * scale
            vector = first - (first + generator.normal(size=3) * scale * 1e-3)
            assert length3(*vector.tolist()) == length(vector) == norm(vector)


#: Single-arm seed 51 (right arm alone, learned LTM of teacher seed 2): the pose (Pinocchio q)
#: the right arm was trapped in after carrying its hand from the far right to the oil bottle at
#: the far left, wrist roll, wrist pitch and torso pitch at their limits, 15 cm short of the goal.
_TRAPPED_Q = (
    1.032, 0.800, 0.000, 0.550, -0.495, 1.167, -0.067, -2.600, 1.067, -0.169, -0.085, 0.000,
    0.000, -1.564, -0.373, -0.421, -2.342, 2.415, 1.500, -2.800, 0.000, 0.000,
)  # fmt: skip
_TRAPPED_GOAL = ((0.51, 0.369, 0.941), (0.0, 0.0, 1.551))  # position m, rotation vector rad


def test_a_stalled_goal_is_replanned_and_reached() -> None:
    """From a posture with joints at their limits no local step reaches the goal (the hand
    stays 15 cm off); the re-plan (a full solve, then a joint-space move) gets there."""
    position, rotation_vector = (np.array(v) for v in _TRAPPED_GOAL)
    outcomes = {}
    for stall_updates in (10**9, 20):  # never re-plan, then the default
        kitchen = KitchenSim.build(seed=0)
        robot = RobotModel(kitchen.robot)
        JointMap.build(robot, kitchen.model).set_qpos(kitchen.data, np.array(_TRAPPED_Q))
        mujoco.mj_forward(kitchen.model, kitchen.data)
        controller = WholeBodyController(kitchen, ControllerSettings(stall_updates=stall_updates))
        controller.set_target("right", position, pin.exp3(rotation_vector))
        _run(kitchen, controller, 4.0)
        outcomes[stall_updates] = controller.update().converged
    assert outcomes == {10**9: False, 20: True}


#: A carry of the right hand like the one of single-arm scene 17 (learned LTM of teacher seed 2):
#: (time s, position m, rotation vector rad) of the goal, played every control period.
_CARRY_KEYS = (
    (0.0, (0.462, -0.073, 0.833), (-1.93, -0.145, 0.12)),  # at the bottle, side grasp
    (3.0, (0.462, -0.073, 1.013), (-0.25, 0.68, 0.86)),  # lifted and turned
    (5.1, (0.393, 0.298, 1.071), (-0.04, 0.126, 0.584)),  # across the chest
    (6.6, (0.393, 0.298, 0.837), (-0.02, 0.08, 0.66)),  # lowered on the far side
)


def _carry_goal(time_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Goal of the carry at ``time_s``: minimum-jerk between the keys, rotations on geodesics."""
    for (t0, p0, r0), (t1, p1, r1) in itertools.pairwise(_CARRY_KEYS):
        if time_s <= t1:
            s = float(np.clip((time_s - t0) / (t1 - t0), 0.0, 1.0))
            s = s**3 * (10.0 - 15.0 * s + 6.0 * s**2)
            start, end = pin.exp3(np.array(r0)), pin.exp3(np.array(r1))
            position = np.array(p0) + s * (np.array(p1) - np.array(p0))
            return position, start @ pin.exp3(s * pin.log3(start.T @ end))
    _, position, rotation = _CARRY_KEYS[-1]
    return np.array(position), pin.exp3(np.array(rotation))


def test_a_goal_moving_every_period_is_tracked_not_replanned() -> None:
    """The carry's goal lags by a few degrees while it moves: that is no stall. Re-planning it
    (a joint-space move to a solution of a goal already left behind) took the hand 23 cm off
    its path for 1.7 s, the loss behind the single-arm "cannot follow" failures."""
    kitchen = KitchenSim.build(seed=0)
    controller = WholeBodyController(kitchen)
    controller.set_target("right", *_carry_goal(0.0))
    _run(kitchen, controller, 3.0)
    period = controller.settings.control_period_s
    errors_m = []
    for step in range(round(7.5 / period)):
        position, rotation = _carry_goal(step * period)
        controller.set_target("right", position, rotation)
        controller.update()
        kitchen.step(controller.substeps)
        errors_m.append(float(np.linalg.norm(kitchen.hand_pose("right").position_m - position)))
    off_path = np.array(errors_m) > 0.04  # the behaviours' tracking limit
    longest_s, run = 0.0, 0
    for off in off_path:
        run = run + 1 if off else 0
        longest_s = max(longest_s, run * period)
    assert longest_s < 0.5, f"{longest_s:.2f} s more than 4 cm off, worst {max(errors_m):.3f} m"
    assert errors_m[-1] < 5e-3


def test_the_stall_watch_works_out_errors_only_for_a_goal_that_holds() -> None:
    """A goal sent anew every period cannot stall, so the watch leaves its hand errors alone;
    once the goal holds, every update's error (and the one before it) is worked out."""
    kitchen = KitchenSim.build(seed=0)
    controller = WholeBodyController(kitchen)
    asked: list[int] = []
    errors = controller.ik.errors
    controller.ik.errors = lambda q, targets: asked.append(1) or errors(q, targets)  # type: ignore[method-assign]
    period = controller.settings.control_period_s
    for step in range(50):
        controller.set_target("right", *_carry_goal(3.0 + step * period))
        controller.step()
        kitchen.step(controller.substeps)
    assert asked == []
    counts = []
    for _ in range(300):  # the goal holds: the ramp catches up, then every update counts
        controller.step()
        kitchen.step(controller.substeps)
        counts.append(len(asked))
    added = np.diff([0, *counts]).tolist()
    first = added.index(2)  # the first update that counts also works out the one before it
    assert set(added[:first]) == {0} and set(added[first + 1 :]) == {1}, added


def test_a_goal_sent_anew_with_the_same_numbers_holds() -> None:
    """The stall watch compares goals by their numbers, not by the arrays that carry them:
    a goal sent every period as fresh arrays of one pose holds (its errors are worked out),
    while the slightest change of one number is a goal that moves."""
    kitchen = KitchenSim.build(seed=0)
    controller = WholeBodyController(kitchen)
    asked: list[int] = []
    errors = controller.ik.errors
    controller.ik.errors = lambda q, targets: asked.append(1) or errors(q, targets)  # type: ignore[method-assign]
    position, rotation = _carry_goal(3.0)
    for _ in range(200):  # the ramp arrives, then the same pose sent anew holds
        controller.set_target("right", position.copy(), rotation.copy())
        controller.step()
        kitchen.step(controller.substeps)
    held = len(asked)
    assert held > 0
    for step in range(20):  # one rotation number off by one ulp each period: moving
        turned = rotation.copy()
        if step % 2 == 0:  # off, back, off, ...: every period differs from the one before
            turned[0, 0] = np.nextafter(turned[0, 0], 2.0)
        controller.set_target("right", position.copy(), turned)
        controller.step()
        kitchen.step(controller.substeps)
    assert len(asked) == held

"""Speed of the robot stack: IK tracking steps per second, and simulated time per wall second.

Run: ``python benchmarks/bench_robot.py [--seconds 10]``

1. IK tracking: one whole-body DLS iteration per step, both hands following targets that move
   on circles over the table (the controller's inner loop, without physics).
2. Closed loop: both arms tracking moving targets through :class:`WholeBodyController` at the
   control rate (100 Hz) over MuJoCo physics (2 ms), no rendering; the target is >= 10x real
   time. The peer measured in the same run is the bare physics (``mj_step`` with the arms
   holding still), which bounds what the controller can reach.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np

from sas.robot.controller import WholeBodyController
from sas.robot.ik import HandTarget, WholeBodyIK
from sas.robot.model import RobotModel
from sas.sim.grasping import side_grasp_rotation
from sas.sim.kitchen import KitchenSim

#: Centres (m) of the circles the hands follow, radius (m) and angular speed (rad/s).
CENTRES_M = {"left": np.array([0.42, 0.22, 1.00]), "right": np.array([0.42, -0.22, 1.00])}
RADIUS_M = 0.08
OMEGA_RAD_S = 1.5
FACING_FORWARD = side_grasp_rotation(np.array([1.0, 0.0, 0.0]))


def moving_targets(t_s: float) -> dict[str, HandTarget]:
    """Hand targets at time ``t_s``: circles in vertical planes, hands facing forward."""
    offset = RADIUS_M * np.array([0.0, np.cos(OMEGA_RAD_S * t_s), np.sin(OMEGA_RAD_S * t_s)])
    return {arm: HandTarget(centre + offset, FACING_FORWARD) for arm, centre in CENTRES_M.items()}


def bench_ik(seconds: float) -> tuple[float, float]:
    """IK iterations per second while tracking, and the largest error (m) after warm-up."""
    kitchen = KitchenSim.build(seed=0)
    robot = RobotModel(kitchen.robot)
    ik = WholeBodyIK(robot)
    q = robot.home_q()
    q = ik.solve(q, moving_targets(0.0)).q
    steps, worst_m = 0, 0.0
    start = time.perf_counter()
    while time.perf_counter() - start < seconds:
        targets = moving_targets(steps * 0.01)
        q = ik.step(q, targets)
        steps += 1
        if steps % 50 == 0:
            report = ik.report(q, targets, 1)
            worst_m = max(worst_m, *(e.position_m for e in report.errors.values()))
    return steps / (time.perf_counter() - start), worst_m


def bench_closed_loop(seconds: float) -> tuple[float, float]:
    """Simulated seconds per wall second through the controller, and the hands' worst lag (m)."""
    kitchen = KitchenSim.build(seed=0)
    controller = WholeBodyController(kitchen)
    for arm, target in moving_targets(0.0).items():
        controller.set_target(arm, target.position_m, target.rotation)
    for _ in range(200):  # reach the circles first
        controller.update()
        kitchen.step(controller.substeps)
    worst_m = 0.0
    sim_start, wall_start = kitchen.time_s, time.perf_counter()
    while time.perf_counter() - wall_start < seconds:
        for arm, target in moving_targets(kitchen.time_s - sim_start).items():
            controller.set_target(arm, target.position_m, target.rotation)
        controller.update()
        kitchen.step(controller.substeps)
        for arm, target in controller.targets().items():
            lag = float(np.linalg.norm(kitchen.hand_pose(arm).position_m - target.position_m))
            worst_m = max(worst_m, lag)
    return (kitchen.time_s - sim_start) / (time.perf_counter() - wall_start), worst_m


def bench_physics(seconds: float) -> float:
    """Bare physics: simulated seconds per wall second with the robot holding still."""
    kitchen = KitchenSim.build(seed=0)
    wall_start = time.perf_counter()
    while time.perf_counter() - wall_start < seconds:
        kitchen.step(5)
    return kitchen.time_s / (time.perf_counter() - wall_start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=5.0, help="wall time per measurement")
    args = parser.parse_args()
    ik_rate, ik_error = bench_ik(args.seconds)
    print(f"IK tracking, both hands:     {ik_rate:8.0f} iterations/s", end=" ")
    print(f"(worst error {ik_error * 1e3:.2f} mm)")
    loop_rate, lag = bench_closed_loop(args.seconds)
    print(f"controller + physics:        {loop_rate:8.1f} x real time", end=" ")
    print(f"(worst hand lag {lag * 1e3:.1f} mm)")
    physics_rate = bench_physics(args.seconds)
    print(
        f"bare physics (peer):         {physics_rate:8.1f} x real time "
        f"({physics_rate / 0.002:.0f} steps/s)"
    )
    print(f"controller / bare physics:   {loop_rate / physics_rate:8.2f}")
    print(f"target >= 10x real time:     {'met' if loop_rate >= 10 else 'NOT met'}")


if __name__ == "__main__":
    main()

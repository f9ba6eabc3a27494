"""Speed of the robot stack: IK tracking steps per second, and simulated time per wall second.

Run: ``python benchmarks/bench_robot.py [--seconds 10]``

1. IK tracking: one whole-body DLS iteration per step, both hands following targets that move
   on circles over the table (the controller's inner loop, without physics).
2. Closed loop: both arms tracking moving targets through :class:`WholeBodyController` at the
   control rate (100 Hz) over MuJoCo physics (2 ms), no rendering; the target is >= 10x real
   time. The peer measured in the same run is the bare physics (``mj_step`` with the arms
   holding still), which bounds what the controller can reach.

Each figure is given per wall second and per CPU second of this process: on a quiet machine
they agree; when other jobs share the two cores the wall figure drops and the CPU one does not.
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


def bench_ik(seconds: float) -> tuple[float, float, float]:
    """IK iterations per wall and per CPU second while tracking, and the worst error (m)."""
    kitchen = KitchenSim.build(seed=0)
    robot = RobotModel(kitchen.robot)
    ik = WholeBodyIK(robot)
    q = robot.home_q()
    q = ik.solve(q, moving_targets(0.0)).q
    steps, worst_m = 0, 0.0
    start, cpu_start = time.perf_counter(), time.process_time()
    while time.perf_counter() - start < seconds:
        targets = moving_targets(steps * 0.01)
        q = ik.step(q, targets)
        steps += 1
        if steps % 50 == 0:
            report = ik.report(q, targets, 1)
            worst_m = max(worst_m, *(e.position_m for e in report.errors.values()))
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu_start
    return steps / wall, steps / cpu, worst_m


def bench_closed_loop(seconds: float) -> tuple[float, float, float]:
    """Simulated seconds per wall and per CPU second through the controller, and worst lag (m)."""
    kitchen = KitchenSim.build(seed=0)
    controller = WholeBodyController(kitchen)

    def control_step() -> None:
        for arm, target in moving_targets(kitchen.time_s).items():
            controller.set_target(arm, target.position_m, target.rotation)
        controller.update()
        kitchen.step(controller.substeps)

    for _ in range(300):  # reach the circles and settle first
        control_step()
    worst_m = 0.0
    sim_start, wall_start, cpu_start = kitchen.time_s, time.perf_counter(), time.process_time()
    while time.perf_counter() - wall_start < seconds:
        control_step()
        for arm, target in controller.targets().items():
            lag = float(np.linalg.norm(kitchen.hand_pose(arm).position_m - target.position_m))
            worst_m = max(worst_m, lag)
    simulated = kitchen.time_s - sim_start
    wall, cpu = time.perf_counter() - wall_start, time.process_time() - cpu_start
    return simulated / wall, simulated / cpu, worst_m


def bench_physics(seconds: float) -> tuple[float, float]:
    """Bare physics: simulated seconds per wall and per CPU second, the robot holding still."""
    kitchen = KitchenSim.build(seed=0)
    wall_start, cpu_start = time.perf_counter(), time.process_time()
    while time.perf_counter() - wall_start < seconds:
        kitchen.step(5)
    wall, cpu = time.perf_counter() - wall_start, time.process_time() - cpu_start
    return kitchen.time_s / wall, kitchen.time_s / cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=5.0, help="wall time per measurement")
    args = parser.parse_args()
    ik_wall, ik_cpu, ik_error = bench_ik(args.seconds)
    print(
        f"IK tracking, both hands: {ik_wall:8.0f} iterations/s wall, {ik_cpu:8.0f} per CPU s",
        end="",
    )
    print(f" (worst error {ik_error * 1e3:.2f} mm)")
    loop_wall, loop_cpu, lag = bench_closed_loop(args.seconds)
    print(
        f"controller + physics:    {loop_wall:8.1f} x real time wall, {loop_cpu:8.1f} x per CPU s",
        end="",
    )
    print(f" (worst hand lag {lag * 1e3:.1f} mm at {RADIUS_M * OMEGA_RAD_S:.2f} m/s)")
    physics_wall, physics_cpu = bench_physics(args.seconds)
    print(f"bare physics (peer):     {physics_wall:8.1f} x real time wall,", end=" ")
    print(f"{physics_cpu:8.1f} x per CPU s")
    print(f"controller / physics:    {loop_cpu / physics_cpu:8.2f} (CPU)")
    verdict = (
        "met" if loop_wall >= 10 else ("met in CPU time only" if loop_cpu >= 10 else "NOT met")
    )
    print(f"target >= 10x real time: {verdict}")


if __name__ == "__main__":
    main()

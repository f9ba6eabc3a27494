"""Online segmentation throughput of one arm manager (target >= 100,000 samples/s).

The stream is the shipped synthetic teacher's whole pizza demonstration for the left arm
(retargeted with Eq. (1), five objects, the teacher's commands), fed sample by sample as it
would arrive live, repeated to about half a million samples. Printed: samples/s of the bare
arm manager, and of a whole session (retargeting, teaching world, arm manager), and the ratio
to the suit's 100 Hz.
"""

from __future__ import annotations

import tempfile
import time

from sas.teaching.arm_manager import ArmManager
from sas.teaching.events import read_events
from sas.teaching.mvnx import read_mvnx
from sas.teaching.retarget import RobotGeometry, retarget_arm
from sas.teaching.session import command_samples, run_session
from sas.teaching.synthetic import teach_synthetic
from sas.teaching.world import TeachingWorld

REPEATS = 100


def main() -> None:
    with tempfile.TemporaryDirectory() as folder:
        demo = teach_synthetic("left", folder, seed=0)
        capture = read_mvnx(demo.mvnx_path)
        commands = read_events(demo.events_path)
    hand = retarget_arm(capture, RobotGeometry.paper_rodyman(), "left")
    positions = hand.positions_m.tolist()
    rotations = list(hand.rotations)
    times = hand.times_s.tolist()
    by_sample = command_samples(commands, hand.times_s, "left", capture.frame_rate_hz)
    world = TeachingWorld(demo.scene.objects, arms=("left",))
    objects = world.object_rows()
    count = len(times)

    manager = ArmManager("left", world.objects)
    emitted = 0
    started = time.perf_counter()
    for _ in range(REPEATS):
        for k in range(count):
            emitted += len(
                manager.step(times[k], positions[k], rotations[k], objects, by_sample.get(k, ()))
            )
    elapsed = time.perf_counter() - started
    rate = REPEATS * count / elapsed
    print(
        f"arm manager alone: {REPEATS * count} samples, {emitted} emitted, {rate:,.0f} samples/s "
        f"({rate / 100:,.0f}x the suit's 100 Hz; target 100,000)"
    )

    started = time.perf_counter()
    sessions = 10
    for _ in range(sessions):
        run_session("left", capture, commands, demo.scene.objects)
    elapsed = time.perf_counter() - started
    rate = sessions * count / elapsed
    print(f"whole session (Eq. 1 + world + arm manager): {rate:,.0f} samples/s")


if __name__ == "__main__":
    main()

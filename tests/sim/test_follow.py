"""The MuJoCo robot follows a synthetic demonstration: it really grasps and pours the bottle."""

from __future__ import annotations

from pathlib import Path

from sas.sim.follow import follow_in_mujoco
from sas.teaching.events import read_events
from sas.teaching.mvnx import read_mvnx
from sas.teaching.retarget import RobotGeometry, retarget_arm
from sas.teaching.session import command_samples, grip_samples
from sas.teaching.synthetic import teach_synthetic


def test_robot_follows_take_pour_put_back(tmp_path: Path) -> None:
    demo = teach_synthetic("right", tmp_path, seed=2, script="take oil, pour on pizza, put it back")
    capture = read_mvnx(demo.mvnx_path)
    hand = retarget_arm(capture, RobotGeometry.paper_rodyman(), "right")
    commands = command_samples(read_events(demo.events_path), hand.times_s, "right", 100.0)
    report = follow_in_mujoco(
        "right",
        hand.times_s,
        hand.positions_m,
        hand.rotations,
        grip_samples(commands),
        demo.scene.objects,
    )
    assert report.samples == len(capture)
    assert report.median_error_m < 0.005 and report.p95_error_m < 0.03
    assert report.grasped == ("oil",)
    # Read from the physics: the bottle was poured, then released.
    assert {"oil.used", "right.hand.free"} <= report.facts

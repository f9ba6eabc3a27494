"""``sas run --pace``: the run held to a multiple of real time, and the same run as unpaced."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import pytest

from sas.executive.pacing import Pacer
from sas.resources import shipped_ltm


class FakeTime:
    """A wall clock that moves only when slept on, and a world clock set by the test."""

    def __init__(self) -> None:
        self.wall_s = 100.0
        self.world_s = 0.0
        self.slept: list[float] = []

    def sleep(self, seconds: float) -> None:
        self.slept.append(seconds)
        self.wall_s += seconds


def test_a_run_ahead_of_its_pace_waits_until_it_is_not() -> None:
    fake = FakeTime()
    pacer = Pacer(2.0, lambda: fake.world_s, clock=lambda: fake.wall_s, sleep=fake.sleep)
    pacer()  # the first cycle starts both clocks
    fake.world_s = 1.0  # 1 s of world time at no wall time: 0.5 s ahead of 2x
    pacer()
    assert fake.slept == [pytest.approx(0.5)]
    fake.wall_s += 2.0  # a slow stretch: behind the pace, no wait
    fake.world_s = 2.0
    pacer()
    assert len(fake.slept) == 1
    fake.world_s = 8.0  # 4 s of wall time allowed, 2.5 s passed
    pacer()
    assert fake.slept[1] == pytest.approx(1.5)


@pytest.mark.parametrize("factor", [0.0, -1.0, float("nan"), float("inf")])
def test_a_pace_must_be_a_positive_number(factor: float) -> None:
    with pytest.raises(ValueError, match="positive"):
        Pacer(factor, lambda: 0.0)


def _run(*extra: str) -> subprocess.CompletedProcess[str]:
    command = [sys.executable, "-m", "sas.cli.main", "run", str(shipped_ltm("pizza.schema"))]
    return subprocess.run(
        [*command, "--quiet", *extra], capture_output=True, text=True, timeout=120
    )


def test_sas_run_refuses_a_pace_that_is_not_positive() -> None:
    refused = _run("--pace", "0")
    assert refused.returncode == 2, refused.stderr
    assert "argument --pace: must be a finite number in (0, 1e+06], not '0'" in refused.stderr
    assert "Traceback" not in refused.stderr


def test_a_paced_run_takes_its_time_and_leaves_the_run_as_it_was(tmp_path: Path) -> None:
    """The symbolic pizza (31.8 s of world time) at 10x real time takes 3.2 s more than at full
    speed (under a second, most of it the start) and traces the same cycles."""
    fast, paced = tmp_path / "fast.jsonl", tmp_path / "paced.jsonl"
    start = time.monotonic()
    assert _run("--trace", str(fast)).returncode == 0
    full_speed_s = time.monotonic() - start
    start = time.monotonic()
    done = _run("--trace", str(paced), "--pace", "10")
    assert done.returncode == 0, done.stderr
    assert time.monotonic() - start - full_speed_s >= 2.5
    assert fast.read_text().splitlines()[1:] == paced.read_text().splitlines()[1:]

"""A real run to look at: the shipped pizza in the symbolic world, traced once per session.

MuJoCo renders offscreen through EGL here: select it before anything imports mujoco.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from pathlib import Path

import pytest

from sas.cli.main import main
from sas.resources import shipped_ltm
from sas.trace import load_trace
from sas.viz.trace_frames import TraceFrame, trace_frames

PIZZA = str(shipped_ltm("pizza.schema"))


@pytest.fixture(scope="session")
def pizza_trace(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Trace of the pizza (seed 2, both arms) in the symbolic world."""
    path = tmp_path_factory.mktemp("viz") / "pizza.jsonl"
    assert main(["run", PIZZA, "--seed", "2", "--trace", str(path), "--quiet"]) == 0
    return path


@pytest.fixture(scope="session")
def pizza_frames(pizza_trace: Path) -> list[TraceFrame]:
    """Every replayed cycle of :func:`pizza_trace`."""
    return list(trace_frames(load_trace(pizza_trace)))


@pytest.fixture(scope="session")
def contended(pizza_frames: list[TraceFrame]) -> TraceFrame:
    """The first frame whose cycle logged a winner and a waiting loser."""
    for frame in pizza_frames:
        if frame.marks.cycle == frame.cycle and frame.marks.winners and frame.marks.losers:
            return frame
    raise AssertionError("the pizza run has no cycle with both a winner and a loser")

"""A MuJoCo run watched in a real browser: its camera frames come while it goes, then it ends;
a recorded one shows the frame of the scrubbed cycle.

The learned task is taught in the test (one topping, one arm), as in ``tests/sim``.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from sas.web.frames import FrameFile, frames_path
from tests.experiment.learned_task import seed_with, teach_topping
from tests.web.conftest import environment
from tests.web.pages import trace_lines, wait_for_cycle
from tests.web.runs import interrupted, sas_process


@pytest.fixture(scope="module")
def learned_tomato(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return teach_topping(tmp_path_factory.mktemp("learned"), seed=3)


def test_a_mujoco_run_shows_its_camera_while_it_goes(page: Any, learned_tomato: Path) -> None:
    arguments = ["run", str(learned_tomato), "--world", "mujoco", "--arms", "left"]
    arguments += ["--seed", str(seed_with("tomato", "left")), "--task", "add(left,tomato)"]
    # at twice real time, a few seconds: at full speed the run can end before the page's first
    # frame, and then no frame comes after it
    served = [*arguments, "--quiet", "--serve", "--port", "0", "--pace", "2"]
    with sas_process(served) as (process, url):
        page.goto(url)
        page.wait_for_selector("#camera-panel:not([hidden])", timeout=120_000)
        page.wait_for_function("() => document.getElementById('camera').naturalWidth === 480")
        first = page.get_attribute("#camera", "src")
        page.wait_for_function(  # frames keep coming while it runs
            "s => document.getElementById('camera').getAttribute('src') !== s", arg=first
        )
        page.wait_for_selector('#status[data-state="done"]', timeout=240_000)
        assert page.locator("#gantt rect.bar").count() > 0
        status, _, err = interrupted(process)
    assert status == 0, err
    assert "Traceback" not in err


def test_a_recorded_mujoco_run_shows_the_frame_of_the_scrubbed_cycle(
    page: Any, learned_tomato: Path, tmp_path: Path
) -> None:
    """``sas run --trace --frames 2`` keeps frames next to the trace; ``sas serve`` shows the
    last one at or before the time of the cycle on the slider."""
    trace = tmp_path / "tomato.jsonl"
    arguments = ["run", str(learned_tomato), "--world", "mujoco", "--arms", "left", "--quiet"]
    arguments += ["--seed", str(seed_with("tomato", "left")), "--task", "add(left,tomato)"]
    recorded = subprocess.run(
        [sys.executable, "-m", "sas.cli.main", *arguments, "--trace", str(trace), "--frames", "2"],
        capture_output=True,
        text=True,
        timeout=600,
        env=environment(),
    )
    assert recorded.returncode == 0, recorded.stderr
    lines = trace_lines(trace)[1:-1]
    frames = FrameFile(frames_path(trace), trace_lines(trace)[0])
    end_s = lines[-1]["t"]
    assert abs(len(frames) - (2 * end_s + 1)) <= 2  # 2 a simulated second, from t = 0
    with sas_process(["serve", str(trace), "--port", "0"]) as (process, url):
        page.goto(url)
        wait_for_cycle(page, 0)
        page.wait_for_function("() => document.getElementById('camera').naturalWidth === 480")
        assert page.get_attribute("#camera", "src") == "/frame.jpg?number=0"
        middle = len(lines) // 2
        page.locator("#cycle").fill(str(middle))
        wait_for_cycle(page, middle)
        expected = frames.number_at(lines[middle]["t"])
        assert expected is not None and expected > 0
        page.wait_for_function(
            "n => document.getElementById('camera').getAttribute('src') === "
            "`/frame.jpg?number=${n}`",
            arg=expected,
        )
        page.wait_for_function("() => document.getElementById('camera').naturalWidth === 480")
        status, _, err = interrupted(process)
    assert status == 0, err
    assert f"{len(frames)} camera frames from" in err

"""A MuJoCo run watched in a real browser: its camera frames come while it goes, then it ends.

The learned task is taught in the test (one topping, one arm), as in ``tests/sim``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from tests.experiment.learned_task import seed_with, teach_topping
from tests.web.runs import interrupted, sas_process


@pytest.fixture(scope="module")
def learned_tomato(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return teach_topping(tmp_path_factory.mktemp("learned"), seed=3)


def test_a_mujoco_run_shows_its_camera_while_it_goes(page: Any, learned_tomato: Path) -> None:
    arguments = ["run", str(learned_tomato), "--world", "mujoco", "--arms", "left"]
    arguments += ["--seed", str(seed_with("tomato", "left")), "--task", "add(left,tomato)"]
    with sas_process([*arguments, "--quiet", "--serve", "--port", "0"]) as (process, url):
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

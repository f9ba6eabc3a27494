"""``sas run`` on scenes where the arms reach only part of the table, or where no action is
described: a scene with objects that no arm reaches is refused before the run (exit 2), a run
that cannot do a step ends failed with the reason (exit 1), never a traceback."""

from __future__ import annotations

from pathlib import Path

import pytest

from sas.cli.main import main
from sas.resources import shipped_ltm

PIZZA = str(shipped_ltm("pizza.schema"))
SHIPPED = shipped_ltm("pizza.scene.toml").read_text(encoding="utf-8")
EVERYWHERE = 'reaches = ["left", "central", "right"]'


def scene(tmp_path: Path, text: str) -> str:
    path = tmp_path / "that.toml"
    path.write_text(text, encoding="utf-8")
    return str(path)


def test_both_arms_missing_the_right_area_is_refused_before_the_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    that = scene(tmp_path, SHIPPED.replace(EVERYWHERE, 'reaches = ["left", "central"]'))
    status = main(["run", PIZZA, "--scene", that, "--seed", "0", "--quiet"])
    captured = capsys.readouterr()
    assert status == 2
    assert "object tomato may stand in area right, which no arm reaches" in captured.err
    assert "Traceback" not in captured.err + captured.out


def test_a_scene_without_actions_fails_saying_so(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    that = scene(tmp_path, SHIPPED[: SHIPPED.index("[actions.take]")])
    status = main(["run", PIZZA, "--scene", that, "--seed", "3", "--quiet"])
    out = capsys.readouterr().out.replace("\n", " ")
    assert status == 1
    assert "the scene does not say what 'take' does" in out


@pytest.mark.parametrize("seed", range(4))
def test_a_lone_arm_missing_the_right_area_fails_naming_the_object(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], seed: int
) -> None:
    that = scene(tmp_path, SHIPPED.replace(EVERYWHERE, 'reaches = ["left", "central"]', 1))
    status = main(["run", PIZZA, "--scene", that, "--seed", str(seed), "--arms", "left", "--quiet"])
    out = " ".join(capsys.readouterr().out.split())
    assert status == 1
    assert "failed in" in out and "cannot reach" in out and "in the right area" in out

"""``sas timeline TRACE --out gantt.png`` as a user runs it."""

from __future__ import annotations

from pathlib import Path

import imageio.v3 as iio
import pytest

from sas.cli.main import main
from sas.resources import shipped_ltm

PIZZA = str(shipped_ltm("pizza.schema"))


def test_gantt_png_of_a_run(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    trace, out = tmp_path / "run.jsonl", tmp_path / "gantt.png"
    assert main(["run", PIZZA, "--seed", "5", "--trace", str(trace), "--quiet"]) == 0
    assert main(["timeline", str(trace), "--out", str(out), "--width", "8", "--dpi", "50"]) == 0
    image = iio.imread(out)
    assert image.shape[1] == 400 and image.shape[0] > 100
    assert "behaviours on 2 arms" in capsys.readouterr().out


def test_single_arm_run_has_one_row(tmp_path: Path) -> None:
    trace, out = tmp_path / "run.jsonl", tmp_path / "gantt.svg"
    assert main(["run", PIZZA, "--arms", "left", "--trace", str(trace), "--quiet"]) == 0
    assert main(["timeline", str(trace), "--out", str(out)]) == 0
    svg = out.read_text()
    assert "left arm" in svg and "right arm" not in svg


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["/nonexistent.jsonl", "--out", "g.png"], "cannot read trace"),
        (["TRACE", "--out", "g.bmp"], "must end in .png"),
        (["TRACE", "--out", "g.png", "--dpi", "0"], "--dpi: must be a finite number in [10, 600]"),
        (["TRACE", "--out", "/nonexistent/g.png"], "cannot write /nonexistent/g.png"),
    ],
)
def test_user_mistakes_exit_2(
    arguments: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    trace = tmp_path / "run.jsonl"
    assert main(["run", PIZZA, "--trace", str(trace), "--quiet"]) == 0
    arguments = [str(trace) if a == "TRACE" else a for a in arguments]
    capsys.readouterr()
    try:
        status = main(["timeline", *arguments])
    except SystemExit as usage:  # argparse's usage errors
        status = int(usage.code or 0)
    assert status == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err

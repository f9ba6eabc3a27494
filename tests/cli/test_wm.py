"""``sas wm`` as a user runs it: from a trace or a symbolic run, to DOT, SVG, PNG, GIF, HTML."""

from __future__ import annotations

from pathlib import Path

import imageio.v3 as iio
import pytest

from sas.cli.main import main
from sas.resources import shipped_ltm
from sas.trace import load_trace

PIZZA = str(shipped_ltm("pizza.schema"))


@pytest.fixture(scope="module")
def trace(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("wm") / "pizza.jsonl"
    assert main(["run", PIZZA, "--seed", "4", "--trace", str(path), "--quiet"]) == 0
    return path


def test_dot_from_a_trace_at_a_cycle(tmp_path: Path, trace: Path) -> None:
    out = tmp_path / "wm.dot"
    assert main(["wm", PIZZA, "pizza", "--at", "2", "--trace", str(trace), "--out", str(out)]) == 0
    dot = out.read_text()
    for info in load_trace(trace).wm_at(2):
        assert f"#{info.id} {info.task}" in dot
    assert "cycle 2" in dot


def test_svg_and_png_of_a_symbolic_run(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    svg, png = tmp_path / "wm.svg", tmp_path / "wm.png"
    assert main(["wm", PIZZA, "--at", "1", "--seed", "4", "--out", str(svg)]) == 0
    assert main(["wm", PIZZA, "--at", "1", "--seed", "4", "--out", str(png), "--dpi", "50"]) == 0
    assert "subtask(" in svg.read_text() and "cycle 1" in svg.read_text()
    image = iio.imread(png)
    assert image.ndim == 3 and image.shape[0] > 200 and image.shape[1] > 200
    assert "wrote" in capsys.readouterr().out


def test_the_same_wm_from_a_run_and_from_its_trace(tmp_path: Path, trace: Path) -> None:
    from_run, from_trace = tmp_path / "run.dot", tmp_path / "trace.dot"
    assert main(["wm", PIZZA, "--at", "3", "--seed", "4", "--out", str(from_run)]) == 0
    assert main(["wm", PIZZA, "--at", "3", "--trace", str(trace), "--out", str(from_trace)]) == 0
    assert from_run.read_text() == from_trace.read_text()


def test_animation_needs_a_trace(tmp_path: Path, trace: Path) -> None:
    gif = tmp_path / "wm.gif"
    args = ["wm", PIZZA, "--out", str(gif), "--max-frames", "3", "--dpi", "30"]
    assert main([*args, "--trace", str(trace)]) == 0
    assert iio.imread(gif, index=None).shape[0] == 3
    assert main(args) == 2


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["--out", "wm.jpg"], "must end in .dot"),
        (["--out", "wm.dot", "--at", "-1"], "--at must not be negative"),
        (["--out", "wm.dot", "--at", "999"], "before cycle 999"),
        (["--out", "wm.dot", "--trace", "TRACE", "--at", "999"], "not 999"),
        (["oil", "--out", "wm.dot", "--trace", "TRACE"], "ran task pizza, not oil"),
        (["--out", "wm.dot", "--trace", "/nonexistent.jsonl"], "cannot read trace"),
        (["--out", "/nonexistent/wm.png"], "cannot write /nonexistent/wm.png"),
    ],
)
def test_user_mistakes_exit_2_without_traceback(
    arguments: list[str],
    message: str,
    tmp_path: Path,
    trace: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.chdir(tmp_path)
    arguments = [str(trace) if a == "TRACE" else a for a in arguments]
    assert main(["wm", PIZZA, *arguments]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_a_trace_of_another_ltm_is_refused(
    tmp_path: Path, trace: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    other = tmp_path / "tea.schema"
    other.write_text("arms left.\nobjects cup.\nschema(tea, <>, cup.full).\n")
    assert main(["wm", str(other), "--trace", str(trace), "--out", str(tmp_path / "x.dot")]) == 2
    assert "was not recorded from" in capsys.readouterr().err

"""Interactive ``sas replay TRACE``: commands piped through stdin, as a script would."""

from __future__ import annotations

import io
import re
from pathlib import Path

import pytest

from sas.cli.main import main
from sas.resources import shipped_ltm

PIZZA = str(shipped_ltm("pizza.schema"))


@pytest.fixture(scope="module")
def trace(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("replay") / "pizza.jsonl"
    assert main(["run", PIZZA, "--seed", "1", "--trace", str(path), "--quiet"]) == 0
    return path


def session(
    trace: Path, commands: str, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> str:
    monkeypatch.setattr("sys.stdin", io.StringIO(commands))
    assert main(["replay", str(trace)]) == 0
    return capsys.readouterr().out


def shown_cycles(out: str) -> list[int]:
    return [int(c) for c in re.findall(r"─ cycle (\d+)  t=", out)]


def test_next_back_jump(
    trace: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    out = session(trace, "n\n\nn 3\nb\nb 2\nj 4\nj end\nn\nq\nn\n", monkeypatch, capsys)
    cycles = shown_cycles(out)
    last = cycles[-1]
    assert cycles == [0, 1, 2, 5, 4, 2, 4, last]
    assert f"cycle {last} is the last one" in out
    assert "#0 alive" in out and "arms: left:" in out and "decision:" in out


def test_history_and_help(
    trace: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    out = session(trace, "h subtask(left,take,tomato)\n?\nbogus\nj x\nh\n", monkeypatch, capsys)
    assert "history of #" in out and "allocated (" in out
    assert "retired (postcondition held)" in out or "deallocated" in out
    assert "history NODE" in out
    assert "unknown command 'bogus'" in out
    assert "jump needs a cycle number" in out and "history needs a node" in out


def test_cycle_flag_stays_non_interactive(
    trace: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr("sys.stdin", io.StringIO("n\nn\n"))
    assert main(["replay", str(trace), "--cycle", "1"]) == 0
    out = capsys.readouterr().out
    assert "cycle 1" in out and shown_cycles(out) == []

"""``sas run`` and ``sas replay`` as a user runs them."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from sas.cli.main import main
from sas.resources import shipped_ltm

PIZZA = str(shipped_ltm("pizza.schema"))


def test_run_prints_timelines_and_decisions(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", PIZZA, "--world", "symbolic", "--seed", "3"]) == 0
    out = capsys.readouterr().out
    assert "left arm" in out and "right arm" in out
    assert "subtask(left,take," in out and "subtask(right,pour," in out
    assert "decisions" in out and " won " in out
    assert "done in" in out


def test_single_arm_run_never_uses_the_other(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", PIZZA, "--arms", "right", "--seed", "1"]) == 0
    out = capsys.readouterr().out
    assert "subtask(right,pour," in out and "subtask(left," not in out


def test_trace_then_replay(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    trace = tmp_path / "run.jsonl"
    assert main(["run", PIZZA, "--seed", "2", "--trace", str(trace), "--quiet"]) == 0
    lines = trace.read_text().splitlines()
    assert json.loads(lines[-1])["type"] == "end"
    capsys.readouterr()
    assert main(["replay", str(trace), "--cycle", "2"]) == 0
    out = capsys.readouterr().out
    assert "cycle 2" in out and "#0 alive" in out and "pizza" in out and "[running]" in out


def test_same_seed_same_trace_file(tmp_path: Path) -> None:
    first, second = tmp_path / "a.jsonl", tmp_path / "b.jsonl"
    for path in (first, second):
        assert main(["run", PIZZA, "--seed", "7", "--trace", str(path), "--quiet"]) == 0
    assert first.read_bytes().replace(b"a.jsonl", b"") == second.read_bytes().replace(
        b"b.jsonl", b""
    )


def test_own_task_with_its_own_scene(tmp_path: Path) -> None:
    schema = tmp_path / "tea.schema"
    schema.write_text(
        "arms left, right.\nobjects cup.\n"
        "schema(tea, <(subtask(A,fill,cup), true)>, cup.full).\n"
        "schema(subtask(A,fill,O), <>, O.full).\n"
    )
    (tmp_path / "tea.scene.toml").write_text(
        "[areas.table]\nmin_m=[0.3,-0.3]\nmax_m=[0.5,0.3]\n"
        "[arms.left]\nhome_m=[0.2,0.3,0.9]\n[arms.right]\nhome_m=[0.2,-0.3,0.9]\n"
        "[objects.cup]\nareas=['table']\n[actions.fill]\nadds=['{O}.full']\n"
    )
    assert main(["run", str(schema), "--quiet"]) == 0


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["--arms", "middle"], "unknown arm 'middle'"),
        (["--task", "bake"], "names bake"),
        (["--seed", "-3"], "--seed: must be between 0 and 4294967295, not -3"),
        (["--scene", "/nonexistent.toml"], "cannot read scene file"),
    ],
)
def test_user_mistakes_exit_2_without_traceback(
    arguments: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    try:
        status = main(["run", PIZZA, *arguments])
    except SystemExit as usage:  # argparse's usage errors
        status = int(usage.code or 0)
    assert status == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_replay_of_a_missing_trace_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["replay", "/nonexistent.jsonl"]) == 2
    assert "cannot read trace" in capsys.readouterr().err

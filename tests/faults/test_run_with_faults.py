"""``sas run --fault``: faults by name and time on the command line, traced and replayable."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from sas.cli.main import main
from sas.resources import shipped_ltm

PIZZA = str(shipped_ltm("pizza.schema"))


def test_a_recovered_fault_ends_done_and_its_trace_replays(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    trace = tmp_path / "moved.jsonl"
    argv = ["run", PIZZA, "--fault", "object_moved(tomato, 0.5, 0.5, 0.3, 0.75)"]
    assert main([*argv, "--trace", str(trace), "--quiet"]) == 0
    assert "done in" in capsys.readouterr().out
    lines = [json.loads(line) for line in trace.read_text().splitlines()]
    assert lines[0]["config"]["keep_going"] is True
    assert lines[-1]["type"] == "end" and lines[-1]["status"] == "done"
    assert main(["replay", str(trace), "--cycle", "3"]) == 0


def test_an_impossible_part_is_reported_and_the_rest_done(
    capsys: pytest.CaptureFixture[str],
) -> None:
    status = main(["run", PIZZA, "--fault", "unreachable(oil)", "--fault", "arm_disabled(left, 2)"])
    out = " ".join(capsys.readouterr().out.split())  # rich wraps long lines
    assert status == 1
    assert "failed in" in out
    assert re.search(r"add\(A_\d+,oil\) failed: every alternative failed", out), out
    assert "subtask(right,pour,tomato)" in out  # the right arm did the tomato


@pytest.mark.parametrize(
    ("fault", "message"),
    [
        ("arm_disabled(left 3)", "arm_disabled takes 2 argument"),
        ("object_dropped(salt, 1)", "no object salt"),
        ("arm_disabled(middle, 1)", "no arm middle"),
        ("melt(pizza, 1)", "unknown fault 'melt'"),
    ],
)
def test_a_bad_fault_is_bad_input(
    fault: str, message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["run", PIZZA, "--fault", fault]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err

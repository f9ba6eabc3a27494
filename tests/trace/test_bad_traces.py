"""Traces that are not what they claim: wrong JSON types, bytes that are not UTF-8, symlink
loops and special files are one clear error from every command that reads a trace."""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from sas.cli.main import main
from sas.resources import shipped_ltm

PIZZA = str(shipped_ltm("pizza.schema"))
Lines = list[dict[str, Any]]


def _header(lines: Lines, key: str, value: object) -> None:
    lines[0][key] = value


def _cycle(lines: Lines, key: str, value: object) -> None:
    lines[2][key] = value


EDITS: list[tuple[str, Callable[[Lines], None], str]] = [
    ("ltm_text a number", lambda ls: _header(ls, "ltm_text", 3), "'ltm_text' is a int"),
    ("no ltm_text", lambda ls: ls[0].pop("ltm_text"), "no 'ltm_text'"),
    ("world_arms a string", lambda ls: _header(ls, "world_arms", "left"), "'world_arms' is a str"),
    ("world_arms numbers", lambda ls: _header(ls, "world_arms", [1, 2]), "'world_arms' must be"),
    ("config a list", lambda ls: _header(ls, "config", []), "'config' is a list"),
    ("config wrong", lambda ls: _header(ls, "config", {"x": 1}), "malformed trace header"),
    ("task a list", lambda ls: _header(ls, "task", ["pizza"]), "'task' is a list"),
    ("facts a number", lambda ls: _cycle(ls, "facts_added", 5), "malformed cycle line"),
    ("moved a list", lambda ls: _cycle(ls, "moved", [1]), "malformed cycle line"),
    ("ended wrong", lambda ls: _cycle(ls, "ended", [["left"]]), "malformed cycle line"),
    ("type a number", lambda ls: _cycle(ls, "type", 1), "not a trace line"),
]


#: Edits of fields the timeline does not read: it draws the trace regardless.
TIMELINE_IGNORES = {"ltm_text a number", "no ltm_text", "config wrong", "task a list"}
TIMELINE_IGNORES |= {"facts a number", "moved a list", "ended wrong"}


@pytest.fixture(scope="module")
def good_trace(tmp_path_factory: pytest.TempPathFactory) -> Lines:
    path = tmp_path_factory.mktemp("trace") / "run.jsonl"
    assert main(["run", PIZZA, "--seed", "1", "--trace", str(path), "--quiet"]) == 0
    return [json.loads(line) for line in path.read_text().splitlines()]


@pytest.mark.parametrize(("what", "edit", "message"), EDITS, ids=[e[0] for e in EDITS])
@pytest.mark.parametrize("command", ["replay", "wm", "timeline"])
def test_wrong_json_types_are_one_clear_error(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    good_trace: Lines,
    what: str,
    edit: Callable[[Lines], None],
    message: str,
    command: str,
) -> None:
    lines = json.loads(json.dumps(good_trace))
    edit(lines)
    path = tmp_path / "bad.jsonl"
    path.write_text("".join(json.dumps(line) + "\n" for line in lines))
    argv = {
        "replay": ["replay", str(path), "--cycle", "5"],
        "wm": ["wm", PIZZA, "--trace", str(path), "--at", "5", "--out", str(tmp_path / "w.dot")],
        "timeline": ["timeline", str(path), "--out", str(tmp_path / "t.svg")],
    }[command]
    status = main(argv)
    err = capsys.readouterr().err
    assert "Traceback" not in err
    if command == "timeline" and status == 0:  # it reads only the behaviours and waits
        assert what in TIMELINE_IGNORES
        return
    assert status == 2, err
    assert message in err, err


@pytest.mark.parametrize("special", ["latin", "loop", "fifo", "long line"])
def test_files_that_are_no_trace_are_one_clear_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], special: str
) -> None:
    path = tmp_path / "t.jsonl"
    expected = {
        "latin": "t.jsonl:1: not valid UTF-8 (byte 0xe9)",
        "loop": "Too many levels of symbolic links",
        "fifo": "not a regular file",
        "long line": "t.jsonl:1: a line longer than the limit of 16.0 MiB",
    }[special]
    if special == "latin":
        path.write_bytes(b'{"type": "header", "task": "caf\xe9"}\n')
    elif special == "loop":
        path.symlink_to("t.jsonl")
    elif special == "fifo":
        os.mkfifo(path)
    else:
        path.write_bytes(b'{"type": "' + b"x" * (17 << 20) + b'"}\n')
    timeline = ["timeline", str(path), "--out", str(tmp_path / "t.svg")]
    for argv in (["replay", str(path), "--cycle", "0"], timeline):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert expected in err and "Traceback" not in err

"""What the CLI writes: through symbolic links (kept), never over special files, several files
formatted past a bad one, and an interrupted run's trace kept up to its last complete cycle."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

import sas.executive
from sas.cli.main import main
from sas.executive import Executive, RunResult
from sas.executive.report import CycleReport
from sas.resources import shipped_ltm
from sas.trace import load_trace

PIZZA = str(shipped_ltm("pizza.schema"))
UNFORMATTED = "arms left.\nobjects a.\nschema(t,<>,   a.ok).\n"


def test_fmt_through_a_symlink_formats_the_target_and_keeps_the_link(tmp_path: Path) -> None:
    target = tmp_path / "real.schema"
    target.write_text(UNFORMATTED)
    link = tmp_path / "link.schema"
    link.symlink_to("real.schema")
    assert main(["fmt", str(link)]) == 0
    assert link.is_symlink() and os.readlink(link) == "real.schema"
    assert target.read_text() != UNFORMATTED and "schema(t, <>, a.ok)." in target.read_text()


def test_fmt_formats_every_readable_file_and_exits_2_for_the_bad_one(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    first, bad, last = (tmp_path / n for n in ("a.schema", "bad.schema", "c.schema"))
    first.write_text(UNFORMATTED)
    bad.write_bytes(b"arms left.\n% caf\xe9\n")
    last.write_text(UNFORMATTED)
    assert main(["fmt", str(first), str(bad), str(last)]) == 2
    err = capsys.readouterr().err
    assert "bad.schema:2:6: error: file is not valid UTF-8" in err
    assert first.read_text() == last.read_text() != UNFORMATTED
    assert bad.read_bytes() == b"arms left.\n% caf\xe9\n"


@pytest.mark.parametrize("special", ["fifo", "device"])
def test_run_refuses_a_trace_over_a_special_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], special: str
) -> None:
    if special == "fifo":
        path = tmp_path / "pipe.jsonl"
        os.mkfifo(path)
        kind = "a FIFO"
    else:
        path = tmp_path / "null.jsonl"
        path.symlink_to(os.devnull)
        kind = "a character device"
    assert main(["run", PIZZA, "--trace", str(path), "--quiet"]) == 2
    assert f"it is {kind}, not a regular file" in capsys.readouterr().err
    assert stat.S_ISFIFO(path.stat().st_mode) or path.is_symlink()
    assert stat.S_ISCHR(os.stat(os.devnull).st_mode)


def test_an_interrupted_run_keeps_its_trace_up_to_the_last_complete_cycle(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    real = sas.executive.run_until_done

    def interrupted(executive: Executive, *args: object) -> RunResult:
        record = args[2]
        assert callable(record)

        def then_interrupt(report: CycleReport) -> None:
            record(report)
            if report.cycle == 3:
                raise KeyboardInterrupt

        return real(executive, args[0], args[1], then_interrupt)  # type: ignore[arg-type]

    monkeypatch.setattr(sas.executive, "run_until_done", interrupted)
    path = tmp_path / "run.jsonl"
    assert main(["run", PIZZA, "--trace", str(path), "--quiet"]) == 130
    err = capsys.readouterr().err
    assert f"the trace of the 4 complete cycles before the interrupt is kept in {path}" in err
    trace = load_trace(path)
    assert [report.cycle for report, _ in trace.replay()] == [0, 1, 2, 3]
    end = trace.end()
    assert end is not None and end["status"] == "interrupted" and end["cycles"] == 4
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.jsonl"]


TITLE = "\x1b]0;pwned\x07"


@pytest.mark.parametrize("command", ["check", "fmt", "run"])
def test_escape_sequences_in_a_schema_never_reach_the_terminal(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], command: str
) -> None:
    path = tmp_path / f"t{TITLE}.schema"
    path.write_text(f"arms left.\n% {TITLE}\nobjects a.\nschema(t, <>, a.ok{TITLE}).\n")
    main([command, str(path)])
    captured = capsys.readouterr()
    shown = captured.out + captured.err
    assert "\x1b" not in shown and "\x07" not in shown
    assert "\\x1b]0;pwned\\x07" in shown
    if command == "check":  # the caret stays under the escaped character
        line, caret = (row for row in shown.splitlines() if row.startswith("  "))
        assert line[caret.index("^")] == "\\"

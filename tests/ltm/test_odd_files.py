"""Schema files that are not what they claim: loops of links, endless devices, FIFOs and files
past the size limit are one located error, read in bounded memory and time."""

from __future__ import annotations

import os
import re
import time
from pathlib import Path

import pytest

from sas.cli.main import main
from sas.io.reading import MAX_SCHEMA_BYTES

TASK = "arms left.\nobjects a.\nschema(t, <>, a.ok).\n"


def check(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    status = main(argv)
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err + captured.out
    return status, captured.err + captured.out


def test_a_symlink_loop_is_an_input_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    loop = tmp_path / "loop.schema"
    loop.symlink_to("loop.schema")
    for argv in (["check", loop], ["show", loop, "t"], ["run", loop], ["fmt", loop]):
        status, out = check([str(a) for a in argv], capsys)
        command = argv[0]
        assert status == 2 and re.search("[Ss]ymbolic links|[Ss]ymlink loop", out), (command, out)


@pytest.mark.parametrize("target", ["/dev/zero", "fifo"])
def test_including_an_endless_or_blocking_file_is_refused_at_once(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], target: str
) -> None:
    if target == "fifo":
        target = str(tmp_path / "pipe")
        os.mkfifo(target)
    main_file = tmp_path / "main.schema"
    main_file.write_text(f'include "{target}".\n' + TASK)
    started = time.perf_counter()
    status, out = check(["check", str(main_file)], capsys)
    assert time.perf_counter() - started < 10.0
    assert status == 1 and "main.schema:1:1" in out and "not a regular file" in out, out


def test_a_file_past_the_limit_is_refused_before_it_is_parsed(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    big = tmp_path / "big.schema"
    big.write_text(TASK + "% padding\n" * (MAX_SCHEMA_BYTES // 10 + 1))
    started = time.perf_counter()
    status, out = check(["check", str(big)], capsys)
    assert time.perf_counter() - started < 10.0
    assert status == 2 and "is larger than the limit of 2.0 MiB" in out, out

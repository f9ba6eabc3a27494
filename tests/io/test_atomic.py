"""Atomic writes: an interrupted write leaves the previous file intact and no partial file."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from sas.errors import InputError
from sas.io.atomic import atomic_open, write_atomic


def test_write_atomic_replaces_content(tmp_path: Path) -> None:
    target = tmp_path / "learned.schema"
    write_atomic(target, "old\n")
    write_atomic(target, b"new\n")
    assert target.read_bytes() == b"new\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["learned.schema"]


def test_exception_mid_write_keeps_previous_file(tmp_path: Path) -> None:
    target = tmp_path / "trace.jsonl"
    write_atomic(target, "previous\n")
    with pytest.raises(RuntimeError), atomic_open(target) as handle:
        handle.write("half of the new ")
        raise RuntimeError("interrupted")
    assert target.read_text() == "previous\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["trace.jsonl"]


def test_killed_writer_keeps_previous_file(tmp_path: Path) -> None:
    target = tmp_path / "results.json"
    write_atomic(target, "previous\n")
    script = textwrap.dedent(
        f"""
        import os, signal
        from sas.io.atomic import atomic_open
        with atomic_open({str(target)!r}) as handle:
            handle.write("partial")
            handle.flush()
            os.kill(os.getpid(), signal.SIGKILL)
        """
    )
    result = subprocess.run([sys.executable, "-c", script], check=False)
    assert result.returncode == -signal.SIGKILL
    assert target.read_text() == "previous\n"
    leftovers = [p.name for p in tmp_path.iterdir() if p.name != "results.json"]
    # A killed process cannot clean up: its temporary file is hidden (dot-prefixed) and never
    # mistaken for the target.
    assert all(name.startswith(".results.json.") and name.endswith(".tmp") for name in leftovers)


def test_missing_folder_is_a_clear_input_error(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="cannot write"):
        write_atomic(tmp_path / "absent" / "x.txt", "data")


def test_new_file_gets_ordinary_permissions_and_old_file_keeps_its_own(tmp_path: Path) -> None:
    fresh = tmp_path / "fresh.txt"
    write_atomic(fresh, "x")
    umask = os.umask(0)
    os.umask(umask)
    assert fresh.stat().st_mode & 0o777 == 0o666 & ~umask
    fresh.chmod(0o640)
    write_atomic(fresh, "y")
    assert fresh.stat().st_mode & 0o777 == 0o640

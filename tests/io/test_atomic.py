"""Atomic writes: an interrupted write leaves the previous file intact and no partial file."""

from __future__ import annotations

import os
import signal
import stat
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from sas.errors import InputError
from sas.io.atomic import atomic_open, check_writable, write_atomic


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


def test_a_write_through_a_symlink_writes_its_target_and_keeps_the_link(tmp_path: Path) -> None:
    (tmp_path / "real").mkdir()
    target = tmp_path / "real" / "a.schema"
    target.write_text("old\n")
    link = tmp_path / "link.schema"
    link.symlink_to(Path("real") / "a.schema")
    write_atomic(link, "new\n")
    assert link.is_symlink() and target.read_text() == "new\n"
    assert sorted(p.name for p in (tmp_path / "real").iterdir()) == ["a.schema"]


def test_a_dangling_symlink_creates_the_file_it_names(tmp_path: Path) -> None:
    link = tmp_path / "link.jsonl"
    link.symlink_to("made.jsonl")
    write_atomic(link, "data\n")
    assert link.is_symlink() and (tmp_path / "made.jsonl").read_text() == "data\n"


def test_a_symlink_loop_is_an_input_error(tmp_path: Path) -> None:
    (tmp_path / "a").symlink_to("b")
    (tmp_path / "b").symlink_to("a")
    for path in (tmp_path / "a", tmp_path / "a" / "x.txt"):
        with pytest.raises(InputError, match="symbolic links"):
            write_atomic(path, "data")
        with pytest.raises(InputError, match="symbolic links"):
            check_writable(path)
    assert (tmp_path / "a").is_symlink() and (tmp_path / "b").is_symlink()


def test_a_fifo_and_a_device_are_refused_and_left_as_they_are(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    link = tmp_path / "to_null"
    link.symlink_to(os.devnull)
    for path, kind in ((fifo, "a FIFO"), (Path(os.devnull), "a character device"), (link, "a ch")):
        with pytest.raises(InputError, match=f"it is {kind}"):
            write_atomic(path, "data")
        with pytest.raises(InputError, match=f"it is {kind}"):
            check_writable(path)
    assert stat.S_ISFIFO(fifo.stat().st_mode) and stat.S_ISCHR(os.stat(os.devnull).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pipe", "to_null"]


def test_sigterm_mid_write_leaves_no_temporary_file(tmp_path: Path) -> None:
    """SIGTERM is handled like Ctrl-C by the ``sas`` command: the write in progress is rolled
    back (a hidden temporary file beside the target before)."""
    target = tmp_path / "a.schema"
    target.write_text("arms left.\n")
    script = textwrap.dedent(
        f"""
        import os, signal, sys, time
        import sas.cli.fmt
        from sas.io.atomic import atomic_open
        def slow_write(args):
            with atomic_open({str(target)!r}) as handle:
                handle.write("partial")
                handle.flush()
                os.kill(os.getpid(), signal.SIGTERM)
                time.sleep(30)
            return 0
        sas.cli.fmt.run = slow_write
        from sas.cli.main import main
        sys.exit(main(["fmt", {str(target)!r}]))
        """
    )
    result = subprocess.run(
        [sys.executable, "-c", script], check=False, capture_output=True, text=True, timeout=60
    )
    assert result.returncode == 128 + signal.SIGTERM, result.stderr
    assert "sas fmt: terminated" in result.stderr and "Traceback" not in result.stderr
    assert target.read_text() == "arms left.\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.schema"]

"""Atomic file writes: a reader sees the old file or the new one, never a partial one.

The data goes to a temporary file in the target's folder (same file system), is flushed and
fsync'ed, then renamed over the target with :func:`os.replace`, which is atomic on POSIX.
If anything fails before the rename, the temporary file is removed and the old file is intact.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

from sas.errors import InputError


@contextlib.contextmanager
def atomic_open(path: str | os.PathLike[str], mode: str = "w") -> Iterator[IO[Any]]:
    """Open ``path`` for writing (``"w"`` text or ``"wb"`` bytes) so that it appears atomically."""
    if mode not in ("w", "wb"):
        raise ValueError(f"atomic_open writes only, with mode 'w' or 'wb', not {mode!r}")
    target = Path(path)
    if target.is_dir():
        raise InputError(f"cannot write {target}: it is a folder")
    folder = target.parent if str(target.parent) else Path(".")
    try:
        fd, tmp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=folder)
    except OSError as error:
        raise InputError(f"cannot write {target}: {error.strerror}") from error
    try:
        os.chmod(tmp_name, plain_file_mode(target))
        encoding = None if "b" in mode else "utf-8"
        with os.fdopen(fd, mode, encoding=encoding) as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        try:
            os.replace(tmp_name, target)
        except OSError as error:
            raise InputError(f"cannot write {target}: {error.strerror}") from error
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp_name)
        raise


def plain_file_mode(target: Path) -> int:
    """The permissions a plain ``open(target, "w")`` would give: the old file's, else umask's."""
    try:
        return target.stat().st_mode & 0o7777
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def write_atomic(path: str | os.PathLike[str], data: bytes | str) -> None:
    """Write ``data`` to ``path`` atomically (text is written as UTF-8)."""
    payload = data.encode("utf-8") if isinstance(data, str) else data
    with atomic_open(path, "wb") as handle:
        handle.write(payload)


def check_writable(path: str | os.PathLike[str]) -> None:
    """:class:`InputError` unless a file can be written at ``path`` atomically: its folder
    exists and takes new files, and ``path`` is no folder. For commands that work a long time
    before they write, so that a bad output path fails at once."""
    target = Path(path)
    if target.is_dir():
        raise InputError(f"cannot write {target}: it is a folder")
    folder = target.parent if str(target.parent) else Path(".")
    try:
        fd, probe = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".probe", dir=folder)
    except OSError as error:
        raise InputError(f"cannot write {target}: {error.strerror}") from error
    os.close(fd)
    os.unlink(probe)

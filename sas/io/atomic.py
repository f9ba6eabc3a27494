"""Atomic file writes: a reader sees the old file or the new one, never a partial one.

The data goes to a temporary file in the target's folder (same file system), is flushed and
fsync'ed, then renamed over the target with :func:`os.replace`, which is atomic on POSIX.
If anything fails before the rename, the temporary file is removed and the old file is intact.

A path through symbolic links writes the file the links lead to, and the links stay
(:func:`write_target`). Anything at the path that is not a regular file (a folder, a FIFO, a
device such as ``/dev/stdout``, a socket) is refused with an :class:`~sas.errors.InputError`
rather than replaced by a new file.
"""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from collections.abc import Iterator
from contextlib import AbstractContextManager
from pathlib import Path
from typing import IO, Any

from sas.errors import InputError


@contextlib.contextmanager
def atomic_open(path: str | os.PathLike[str], mode: str = "w") -> Iterator[IO[Any]]:
    """Open ``path`` for writing (``"w"`` text or ``"wb"`` bytes) so that it appears atomically."""
    if mode not in ("w", "wb"):
        raise ValueError(f"atomic_open writes only, with mode 'w' or 'wb', not {mode!r}")
    given = Path(path)
    target = write_target(given)
    try:
        fd, tmp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    except OSError as error:
        raise InputError(f"cannot write {given}: {error.strerror}") from error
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
            raise InputError(f"cannot write {given}: {error.strerror}") from error
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp_name)
        raise


class AtomicFile:
    """A file written over a long time (a trace, a run's frames) that appears at its path only
    when :meth:`commit` is called, and never if :meth:`discard` is: :func:`atomic_open` held
    open across calls instead of one ``with`` block."""

    def __init__(self, path: str | os.PathLike[str], mode: str = "w") -> None:
        self._context: AbstractContextManager[IO[Any]] = atomic_open(path, mode)
        #: The open temporary file.
        self.handle: IO[Any] = self._context.__enter__()
        self.closed = False

    def commit(self) -> None:
        """Flush the file and rename it over its path (once; later calls do nothing)."""
        if not self.closed:
            self.closed = True
            self._context.__exit__(None, None, None)

    def discard(self, error: BaseException) -> None:
        """Remove the temporary file because of ``error``; the path keeps what it had."""
        if self.closed:
            return
        self.closed = True
        try:
            self._context.__exit__(type(error), error, error.__traceback__)
        except BaseException as raised:
            if raised is not error:
                raise


#: What a file that is not a regular one is, for error messages, by its mode's test.
_KINDS = (
    (stat.S_ISDIR, "a folder"),
    (stat.S_ISFIFO, "a FIFO"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


def write_target(path: str | os.PathLike[str]) -> Path:
    """The regular file a write to ``path`` replaces: symbolic links followed (a dangling
    link leads to the file it names, which is created). :class:`InputError` for a loop of
    links or a path whose existing target is not a regular file."""
    given = Path(path)
    real = Path(os.path.realpath(given))
    if real.is_symlink():  # realpath stops at a link it cannot follow: a loop
        raise InputError(f"cannot write {given}: a loop of symbolic links")
    try:
        mode = os.stat(real).st_mode
    except FileNotFoundError:
        return real
    except OSError as error:
        raise InputError(f"cannot write {given}: {error.strerror}") from error
    for test, kind in _KINDS:
        if test(mode):
            raise InputError(f"cannot write {given}: it is {kind}, not a regular file")
    return real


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
    given = Path(path)
    target = write_target(given)
    try:
        fd, probe = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".probe", dir=target.parent)
    except OSError as error:
        raise InputError(f"cannot write {given}: {error.strerror}") from error
    os.close(fd)
    os.unlink(probe)

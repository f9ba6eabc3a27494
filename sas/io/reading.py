"""Bounded reads of the files a user gives: only regular files, and no more than a limit.

A FIFO would block a read and ``/dev/zero`` never ends, so a file is read only if it is a
regular file (symbolic links followed); a file larger than its kind's limit is refused before
it is read, with the limit in the message. The limits are far above what sas writes or a
person types, and keep the memory of a read (and of what is built from it) bounded:

* ``.schema`` files: :data:`MAX_SCHEMA_BYTES` (each file, includes counted separately):
  parsing and checking take about 95 times a file's size in memory (90 MiB for 1 MB, measured
  with ``ru_maxrss``; linear in the size), so a file at the limit needs about 200 MiB;
* scene files: :data:`MAX_SCENE_BYTES`;
* one line of a trace: :data:`MAX_TRACE_LINE_BYTES` (a trace is streamed, so its length is free).
"""

from __future__ import annotations

import os
import stat
from collections.abc import Iterator
from pathlib import Path

from sas.errors import InputError

MIB = 1 << 20
MAX_SCHEMA_BYTES = 2 * MIB
MAX_SCENE_BYTES = 1 * MIB
MAX_TRACE_LINE_BYTES = 16 * MIB


def _size_str(size: int) -> str:
    return f"{size / MIB:.1f} MiB" if size >= MIB else f"{size} bytes"


def regular_size(path: str | os.PathLike[str], what: str) -> int:
    """The size of the regular file at ``path``; :class:`InputError` naming ``what`` (a prefix
    such as ``"scene file "``, or empty) if it is missing, unreadable, a loop of links or not a
    regular file."""
    try:
        status = os.stat(path)
    except (OSError, ValueError) as error:
        reason = getattr(error, "strerror", None) or str(error)
        raise InputError(f"cannot read {what}{os.fspath(path)}: {reason}") from None
    if stat.S_ISDIR(status.st_mode):
        raise InputError(f"cannot read {what}{os.fspath(path)}: Is a directory")
    if not stat.S_ISREG(status.st_mode):
        raise InputError(f"cannot read {what}{os.fspath(path)}: not a regular file")
    return status.st_size


def read_bounded(path: str | os.PathLike[str], limit: int, what: str) -> bytes:
    """The bytes of the regular file at ``path``, at most ``limit`` of them (else an
    :class:`InputError` giving the limit)."""
    regular_size(path, what)
    try:
        with open(path, "rb") as handle:
            data = handle.read(limit + 1)
    except OSError as error:
        raise InputError(f"cannot read {what}{os.fspath(path)}: {error.strerror}") from None
    if len(data) > limit:
        raise InputError(f"{what}{os.fspath(path)} is larger than the limit of {_size_str(limit)}")
    return data


def bounded_lines(path: str | Path, limit: int, what: str) -> Iterator[tuple[int, str]]:
    """The numbered UTF-8 lines of the regular file at ``path``, streamed; each at most
    ``limit`` bytes. :class:`InputError` with the line number for a longer line or bytes that
    are not UTF-8."""
    regular_size(path, what)
    try:
        handle = open(path, "rb")  # noqa: SIM115 (a generator: closed by the with below)
    except OSError as error:
        raise InputError(f"cannot read {what}{os.fspath(path)}: {error.strerror}") from None
    with handle:
        number = 0
        while True:
            raw = handle.readline(limit + 1)
            if not raw:
                return
            number += 1
            if len(raw) > limit:
                raise InputError(
                    f"{os.fspath(path)}:{number}: a line longer than the limit of "
                    f"{_size_str(limit)}"
                )
            try:
                yield number, raw.decode("utf-8")
            except UnicodeDecodeError as error:
                raise InputError(
                    f"{os.fspath(path)}:{number}: not valid UTF-8 (byte 0x{raw[error.start]:02x})"
                ) from None

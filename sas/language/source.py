"""Reading ``.schema`` source: a bounded file read and UTF-8 decoding with located errors."""

from __future__ import annotations

from pathlib import Path

from sas.io.reading import MAX_SCHEMA_BYTES, read_bounded
from sas.language.errors import SchemaSyntaxError


def decode_source(data: bytes, file: str) -> str:
    """UTF-8 text of a file's bytes (a leading BOM dropped); a located error if not UTF-8."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        before = data[: error.start]
        line = before.count(b"\n") + 1
        line_start = before.rfind(b"\n") + 1
        column = len(before[line_start:].decode("utf-8", errors="replace")) + 1
        line_end = data.find(b"\n", error.start)
        raw_line = data[line_start : line_end if line_end >= 0 else len(data)]
        raise SchemaSyntaxError(
            f"file is not valid UTF-8 (byte 0x{data[error.start]:02x})",
            file,
            line,
            column,
            raw_line.decode("utf-8", errors="replace").rstrip("\r"),
        ) from None
    return text.removeprefix("\ufeff")


def read_source(path: str | Path) -> str:
    """Text of a ``.schema`` file; InputError if it cannot be read, is no regular file or is
    larger than :data:`~sas.io.reading.MAX_SCHEMA_BYTES`; a located error if not UTF-8."""
    return decode_source(read_bounded(path, MAX_SCHEMA_BYTES, ""), str(path))

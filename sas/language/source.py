"""``.schema`` source: a bounded file read, UTF-8 decoding with located errors, and positions in
the text (a statement's end at its final ``.``, a line, the end of the text)."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

from sas.io.reading import MAX_SCHEMA_BYTES, read_bounded
from sas.language.ast import Span, Statement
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


def through_final_dot(statements: tuple[Statement, ...], text: str) -> tuple[Statement, ...]:
    """The statements with their spans extended to their final ``.`` (the grammar drops it), so
    that a comment written before the ``.`` is known to lie inside its statement."""
    line_starts = [0]
    line_starts += [match.end() for match in re.finditer("\n", text)]
    extended: list[Statement] = []
    for statement in statements:
        span = statement.span
        if span is None:
            extended.append(statement)
            continue
        index = line_starts[span.end_line - 1] + span.end_column
        line = span.end_line
        while index < len(text) and text[index] != ".":
            if text[index] == "%":
                index = text.find("\n", index)
                index = len(text) if index < 0 else index
                continue
            if text[index] == "\n":
                line += 1
            index += 1
        if index < len(text):
            column = index - line_starts[line - 1] + 1
            span = Span(span.file, span.line, span.column, line, column)
            statement = dataclasses.replace(statement, span=span)
        extended.append(statement)
    return tuple(extended)


def source_line(text: str, line: int) -> str:
    lines = text.split("\n")
    return lines[line - 1].rstrip("\r") if 1 <= line <= len(lines) else ""


def end_position(text: str) -> tuple[int, int]:
    """1-based line and column just after the last character of ``text``."""
    last_newline = text.rfind("\n")
    return text.count("\n") + 1, len(text) - last_newline

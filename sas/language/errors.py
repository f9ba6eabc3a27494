"""Syntax errors of the schema language, located and shown like a compiler shows them.

Every error prints as ``FILE:LINE:COL: error: message`` followed by the offending source line and
a caret under the column, so that editors can jump to it and a reader sees it at once.
"""

from __future__ import annotations

from sas.errors import InputError, escape_controls


def caret_block(source_line: str, column: int) -> str:
    """The source line and a caret under 1-based ``column`` (tabs kept so the caret lines up;
    control characters shown escaped, the caret under the escape)."""
    shown = [escape_controls(ch, keep="\t") for ch in source_line]
    before = shown[: max(column - 1, 0)]
    prefix = "".join(ch if ch == "\t" else " " * len(ch) for ch in before)
    return f"  {''.join(shown)}\n  {prefix}^"


def located_message(
    file: str, line: int, column: int, severity: str, message: str, source_line: str
) -> str:
    """``FILE:LINE:COL: severity: message`` with the source line and a caret."""
    head = escape_controls(f"{file}:{line}:{column}: {severity}: {message}", keep="")
    return f"{head}\n{caret_block(source_line, column)}"


class SchemaSyntaxError(InputError):
    """A ``.schema`` file that is not in the language: where, what was expected, and the line."""

    def __init__(
        self,
        message: str,
        file: str,
        line: int,
        column: int,
        source_line: str = "",
        expected: tuple[str, ...] = (),
    ) -> None:
        self.message = message
        self.file = file
        self.line = line
        self.column = column
        self.source_line = source_line
        self.expected = expected
        super().__init__(located_message(file, line, column, "error", message, source_line))

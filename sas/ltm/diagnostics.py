"""Diagnostics of the static checks: severity, location, message, shown with a caret.

A diagnostic prints as ``FILE:LINE:COL: error|warning: message``, then the source line and a caret
under the column, the same shape as a syntax error.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from sas.errors import InputError
from sas.language.ast import Span
from sas.language.errors import SchemaSyntaxError, located_message


class Severity(enum.Enum):
    """Errors make a file unusable (``sas check`` exit 1); warnings only inform."""

    ERROR = "error"
    WARNING = "warning"


@dataclass(frozen=True)
class Diagnostic:
    """One finding of a check, at a 1-based line and column of a file."""

    severity: Severity
    message: str
    file: str
    line: int
    column: int
    source_line: str = ""

    def __str__(self) -> str:
        return located_message(
            self.file, self.line, self.column, self.severity.value, self.message, self.source_line
        )

    @property
    def is_error(self) -> bool:
        return self.severity is Severity.ERROR


class SourceLines:
    """The lines of every loaded file, to quote them under a diagnostic."""

    def __init__(self, sources: Mapping[str, str]) -> None:
        self._sources = sources
        self._lines: dict[str, list[str]] = {}

    def line(self, file: str, line: int) -> str:
        if file not in self._lines:
            self._lines[file] = self._sources.get(file, "").split("\n")
        lines = self._lines[file]
        return lines[line - 1].rstrip("\r") if 1 <= line <= len(lines) else ""

    def at(self, span: Span | None, severity: Severity, message: str) -> Diagnostic:
        """A diagnostic at the start of ``span`` (``<unknown>:1:1`` for a node without one)."""
        if span is None:
            return Diagnostic(severity, message, "<unknown>", 1, 1)
        return Diagnostic(
            severity, message, span.file, span.line, span.column, self.line(span.file, span.line)
        )


def from_syntax_error(error: SchemaSyntaxError) -> Diagnostic:
    """A syntax error as a diagnostic, so that ``sas check`` lists it with the others."""
    return Diagnostic(
        Severity.ERROR, error.message, error.file, error.line, error.column, error.source_line
    )


class SchemaCheckError(InputError):
    """Loading an LTM found errors; ``diagnostics`` has all findings (errors and warnings)."""

    def __init__(self, diagnostics: Sequence[Diagnostic]) -> None:
        self.diagnostics = tuple(diagnostics)
        errors = [str(d) for d in self.diagnostics if d.is_error]
        super().__init__("\n".join(errors) if errors else "schema check failed")

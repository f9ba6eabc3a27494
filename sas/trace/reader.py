"""Reading a trace back, line by line (a long trace is never loaded whole)."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from sas.errors import InputError
from sas.trace.format import TRACE_VERSION


def read_lines(path: str | Path) -> Iterator[dict[str, Any]]:
    """Each JSON line of a trace in turn; :class:`InputError` for a missing or malformed file."""
    trace_path = Path(path)
    try:
        handle = trace_path.open(encoding="utf-8")
    except OSError as error:
        raise InputError(f"cannot read trace {trace_path}: {error.strerror}") from error
    with handle:
        for number, text in enumerate(handle, start=1):
            try:
                line = json.loads(text)
            except json.JSONDecodeError as error:
                raise InputError(f"{trace_path}:{number}: not a JSON line: {error.msg}") from error
            if not isinstance(line, dict) or "type" not in line:
                raise InputError(f"{trace_path}:{number}: not a trace line")
            yield line


def read_header(path: str | Path) -> dict[str, Any]:
    """The header line of a trace, checked for a version this sas reads."""
    for line in read_lines(path):
        if line["type"] != "header":
            break
        if line.get("version") != TRACE_VERSION:
            raise InputError(
                f"{path}: trace version {line.get('version')} (this sas reads {TRACE_VERSION})"
            )
        return line
    raise InputError(f"{path}: a trace starts with a header line")

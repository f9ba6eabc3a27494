"""Reading a trace back, line by line (a long trace is never loaded whole).

Each line is at most :data:`~sas.io.reading.MAX_TRACE_LINE_BYTES`, UTF-8 and a JSON object; the
header's fields that replay needs are checked for their types (:func:`read_header`).
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from sas.errors import InputError
from sas.io.reading import MAX_TRACE_LINE_BYTES, bounded_lines
from sas.trace.format import TRACE_VERSION


def read_lines(path: str | Path) -> Iterator[dict[str, Any]]:
    """Each JSON line of a trace in turn; :class:`InputError` for a missing or malformed file."""
    trace_path = Path(path)
    for number, text in bounded_lines(trace_path, MAX_TRACE_LINE_BYTES, "trace "):
        try:
            line = json.loads(text)
        except json.JSONDecodeError as error:
            raise InputError(f"{trace_path}:{number}: not a JSON line: {error.msg}") from error
        except RecursionError:
            raise InputError(f"{trace_path}:{number}: JSON nested too deeply") from None
        if not isinstance(line, dict) or not isinstance(line.get("type"), str):
            raise InputError(f"{trace_path}:{number}: not a trace line")
        yield line


#: The header fields replay reads, with the type each must have.
_HEADER_TYPES: dict[str, tuple[type, ...]] = {
    "task": (str,),
    "ltm_text": (str,),
    "world": (str,),
    "world_arms": (list,),
    "config": (dict,),
    "scene": (dict, type(None)),
}


def read_header(path: str | Path) -> dict[str, Any]:
    """The header line of a trace, checked for a version this sas reads and for the types of
    the fields replay needs."""
    for line in read_lines(path):
        if line["type"] != "header":
            break
        if line.get("version") != TRACE_VERSION:
            raise InputError(
                f"{path}: trace version {line.get('version')} (this sas reads {TRACE_VERSION})"
            )
        for key, types in _HEADER_TYPES.items():
            if key not in line:
                raise InputError(f"{path}: malformed trace header: no {key!r}")
            if not isinstance(line[key], types):
                kind = type(line[key]).__name__
                raise InputError(f"{path}: malformed trace header: {key!r} is a {kind}")
        arms = line["world_arms"]
        if not all(isinstance(arm, str) for arm in arms):
            raise InputError(f"{path}: malformed trace header: 'world_arms' must be names")
        return line
    raise InputError(f"{path}: a trace starts with a header line")

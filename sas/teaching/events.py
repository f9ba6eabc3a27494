"""The teacher's commands during a demonstration, as a small timestamped JSON Lines file.

The paper's segmentation cuts a demonstration at every human command (Sec. III-B): opening or
closing a hand, and the attention manipulation of Sec. I (a verbal cue naming an object or a
task, pointing at an object). One command per line, the first line a header::

    {"format": "sas-teaching-events", "version": 1}
    {"time_s": 0.00, "kind": "cue", "object": "tomato"}
    {"time_s": 2.31, "kind": "close", "arm": "left"}
    {"time_s": 9.80, "kind": "open", "arm": "left"}
    {"time_s": 10.5, "kind": "point", "object": "oil"}
    {"time_s": 11.0, "kind": "cue", "task": "pour"}

``time_s`` is in seconds since the first normal frame of the demonstration's MVNX file, and the
lines are in time order. ``open`` and ``close`` need the ``arm``; cues and pointing may name it
(else they concern every arm). Blank lines and lines starting with ``#`` are ignored.
"""

from __future__ import annotations

import enum
import json
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from sas.errors import InputError
from sas.io.atomic import write_atomic

EVENTS_FORMAT = "sas-teaching-events"
EVENTS_VERSION = 1


class CommandKind(enum.Enum):
    """What the teacher did: a hand command or an attention cue."""

    OPEN = "open"
    CLOSE = "close"
    CUE = "cue"
    POINT = "point"

    @property
    def is_hand(self) -> bool:
        """Whether this command opens or closes a hand (a grasp or release action)."""
        return self in (CommandKind.OPEN, CommandKind.CLOSE)


@dataclass(frozen=True)
class Command:
    """One command of the teacher at ``time_s`` (s since the demonstration's first frame).

    ``arm`` is None for a cue or a pointing gesture meant for every arm; ``object`` and ``task``
    are what a cue names (a pointing gesture names an ``object``).
    """

    time_s: float
    kind: CommandKind
    arm: str | None = None
    object: str | None = None
    task: str | None = None

    def concerns(self, arm: str) -> bool:
        """Whether this command is addressed to ``arm`` (commands without an arm concern all)."""
        return self.arm is None or self.arm == arm


_KEYS = frozenset({"time_s", "kind", "arm", "object", "task"})


def _parse_line(record: Any, where: str, arms: Sequence[str]) -> Command:
    if not isinstance(record, dict):
        raise InputError(f"{where}: a command must be a JSON object")
    unknown = sorted(set(record) - _KEYS)
    if unknown:
        raise InputError(f"{where}: unknown field(s) {', '.join(unknown)}")
    time_s = record.get("time_s")
    if isinstance(time_s, bool) or not isinstance(time_s, int | float) or not math.isfinite(time_s):
        raise InputError(f"{where}: time_s must be a finite number of seconds, not {time_s!r}")
    if time_s < 0:
        raise InputError(f"{where}: time_s {time_s} is before the demonstration starts")
    try:
        kind = CommandKind(record.get("kind"))
    except ValueError:
        kinds = ", ".join(k.value for k in CommandKind)
        raise InputError(f"{where}: unknown kind {record.get('kind')!r} (kinds: {kinds})") from None
    arm = record.get("arm")
    if arm is not None and arm not in arms:
        raise InputError(f"{where}: unknown arm {arm!r} (arms: {', '.join(arms)})")
    if kind.is_hand and arm is None:
        raise InputError(f"{where}: a {kind.value} command needs an arm")
    for name in ("object", "task"):
        value = record.get(name)
        if value is not None and (not isinstance(value, str) or not value):
            raise InputError(f"{where}: {name} must be a name, not {value!r}")
    if kind is CommandKind.CUE and record.get("object") is None and record.get("task") is None:
        raise InputError(f"{where}: a cue names an object or a task")
    if kind is CommandKind.POINT and record.get("object") is None:
        raise InputError(f"{where}: pointing needs the object pointed at")
    return Command(float(time_s), kind, arm, record.get("object"), record.get("task"))


def read_events(path: str | Path, arms: Sequence[str] = ("left", "right")) -> tuple[Command, ...]:
    """The commands of an events file, in time order; :class:`InputError` names file and line."""
    source = Path(path)
    try:
        lines = source.read_text(encoding="utf-8").splitlines()
    except OSError as error:
        raise InputError(f"{source}: cannot read ({error.strerror})") from error
    except UnicodeDecodeError as error:
        raise InputError(f"{source}: not UTF-8 text ({error.reason})") from error
    commands: list[Command] = []
    header_seen = False
    for number, text in enumerate(lines, start=1):
        stripped = text.strip()
        if not stripped or stripped.startswith("#"):
            continue
        where = f"{source}:{number}"
        try:
            record = json.loads(stripped)
        except json.JSONDecodeError as error:
            raise InputError(f"{where}: not JSON ({error.msg})") from error
        if not header_seen:
            _check_header(record, where)
            header_seen = True
            continue
        command = _parse_line(record, where, arms)
        if commands and command.time_s < commands[-1].time_s:
            raise InputError(
                f"{where}: time {command.time_s} s is before the previous command's "
                f"{commands[-1].time_s} s (commands must be in time order)"
            )
        commands.append(command)
    if not header_seen:
        raise InputError(f"{source}: empty events file (no {EVENTS_FORMAT} header)")
    return tuple(commands)


def check_cue_names(
    commands: Iterable[Command], objects: Iterable[str], names: Iterable[str], source: str
) -> None:
    """:class:`InputError` for a cue or a pointing gesture naming an object that is not one of
    ``objects``, or a task that is none of ``names`` (the LTM's task names and constants): it
    would raise nothing."""
    known_objects, known_names = sorted(set(objects)), set(names) | set(objects)
    for command in commands:
        if command.object is not None and command.object not in known_objects:
            raise InputError(
                f"{source}: the {command.kind.value} at {command.time_s:.2f} s names "
                f"{command.object!r}, which is no object (objects: {', '.join(known_objects)})"
            )
        if command.task is not None and command.task not in known_names:
            raise InputError(
                f"{source}: the {command.kind.value} at {command.time_s:.2f} s names the task "
                f"{command.task!r}, which no schema of the LTM names"
            )


def _check_header(record: Any, where: str) -> None:
    if not isinstance(record, dict) or record.get("format") != EVENTS_FORMAT:
        raise InputError(
            f"{where}: not a sas events file (first line must be the header "
            f'{{"format": "{EVENTS_FORMAT}", "version": {EVENTS_VERSION}}})'
        )
    if record.get("version") != EVENTS_VERSION:
        raise InputError(
            f"{where}: events format version {record.get('version')!r} is not supported "
            f"(this sas reads version {EVENTS_VERSION})"
        )


def events_text(commands: Iterable[Command]) -> str:
    """The JSON Lines text of ``commands`` (header first)."""
    lines = [json.dumps({"format": EVENTS_FORMAT, "version": EVENTS_VERSION})]
    for command in commands:
        record: dict[str, Any] = {"time_s": round(command.time_s, 6), "kind": command.kind.value}
        for name in ("arm", "object", "task"):
            value = getattr(command, name)
            if value is not None:
                record[name] = value
        lines.append(json.dumps(record))
    return "\n".join(lines) + "\n"


def write_events(path: str | Path, commands: Iterable[Command]) -> None:
    """Write ``commands`` as an events file, atomically."""
    write_atomic(path, events_text(commands))

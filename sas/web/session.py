"""What a page shows of one run, shared by the run (or the trace) and the web server.

A :class:`Session` holds the run's trace header and cycle lines (a trace file's, read once; or
a live run's, appended as it goes), how it ended or failed, the latest rows of a live WM and
the latest camera frame. The run's thread writes, the server's reads: lines are only appended
and everything else is replaced whole under a lock, never changed in place.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from sas.errors import InputError
from sas.trace.format import cycle_line
from sas.trace.reader import read_header, read_lines
from sas.web.history import WMIndex
from sas.web.rows import Rows, wm_rows


@dataclass(frozen=True)
class LiveRows:
    """The rows of a live WM right after ``cycle`` at world time ``time_s``."""

    cycle: int
    time_s: float
    rows: Rows


@dataclass(frozen=True)
class Status:
    """Where the run is: ``running``, an end status (``done``, ``failed``, ...) or ``error``
    (the run or the trace broke; ``message`` says how)."""

    state: str
    message: str = ""


class Session:
    """One run seen by the page; ``live`` when it is still being made."""

    def __init__(self, header: Mapping[str, Any], source: str, live: bool) -> None:
        self.header = header
        self.source = source
        self.live = live
        self.lines: list[dict[str, Any]] = []
        self.index = WMIndex(header, self.lines, source)
        self._lock = threading.Lock()
        self._status = Status("running" if live else "done")
        self._live_rows: LiveRows | None = None
        self._frame: tuple[int, bytes] | None = None
        self.version = 0
        #: How many pages watch (set by the server): a live WM is sampled only while one does.
        self.watching = 0

    @property
    def arms(self) -> tuple[str, ...]:
        return tuple(self.header["config"]["arms"])

    @property
    def status(self) -> Status:
        return self._status

    @property
    def live_rows(self) -> LiveRows | None:
        return self._live_rows

    @property
    def frame(self) -> tuple[int, bytes] | None:
        """(number, JPEG bytes) of the latest camera frame, if the world has a camera."""
        return self._frame

    def add_line(self, line: dict[str, Any]) -> None:
        """Take in the next cycle line."""
        self.lines.append(line)
        self._bump()

    def publish_rows(self, cycle: int, time_s: float, rows: Rows) -> None:
        """Show ``rows`` as the live WM."""
        with self._lock:
            self._live_rows = LiveRows(cycle, time_s, rows)
        self._bump()

    def publish_frame(self, jpeg: bytes) -> None:
        with self._lock:
            number = 0 if self._frame is None else self._frame[0] + 1
            self._frame = (number, jpeg)
        self._bump()

    def finish(self, status: str, reason: str = "") -> None:
        """The run ended with ``status`` (``done``, ``failed``, ...)."""
        with self._lock:
            self._status = Status(status, reason)
        self._bump()

    def fail(self, message: str) -> None:
        """The run or the trace broke: the page says ``message``."""
        with self._lock:
            self._status = Status("error", message)
        self._bump()

    def _bump(self) -> None:
        with self._lock:
            self.version += 1


def trace_session(path: str | Path) -> Session:
    """A session of the trace at ``path``: :class:`InputError` if it is not a trace at all; a
    trace that breaks off (a bad or cut line) shows the cycles before the break and says why."""
    header = read_header(path)
    if not isinstance(header.get("config"), dict) or "arms" not in header["config"]:
        raise InputError(f"{path}: malformed trace header: no arms")
    session = Session(header, str(path), live=False)
    status = "no end line: the run was cut short"
    try:
        for line in read_lines(path):
            if line["type"] == "cycle":
                session.lines.append(line)
            elif line["type"] == "end":
                status = ""
                session.finish(str(line.get("status", "done")), str(line.get("reason") or ""))
    except InputError as error:
        session.fail(f"{error}; showing the {len(session.lines)} cycles before it")
        return session
    if status:
        session.finish("unfinished", status)
    if not session.lines:
        raise InputError(f"{path}: the trace has no cycles")
    return session


class LiveFeed:
    """The run's ``on_report`` feeding a session: every cycle's line, and while a page watches
    the WM's rows at most ``rows_hz`` times a second of wall time, less often when reading them
    takes long (a large WM: at most a fifth of the run's time); the rows of the last cycle
    always."""

    def __init__(
        self,
        session: Session,
        executive: Any,
        rows_hz: float = 10.0,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        if rows_hz <= 0:
            raise ValueError("rows_hz must be positive")
        self.session = session
        self.executive = executive
        self.period_s = 1.0 / rows_hz
        self.clock = clock
        self.samples = 0
        self._sampled_at = -float("inf")
        self._gap_s = self.period_s

    def __call__(self, report: Any) -> None:
        self.session.add_line(cycle_line(report))
        now = self.clock()
        ended = report.outcome.value != "running"
        if not ended and (not self.session.watching or now - self._sampled_at < self._gap_s):
            return
        self._sampled_at = now
        self.samples += 1
        rows = wm_rows(self.executive.wm)
        self._gap_s = max(self.period_s, 4 * (self.clock() - now))
        self.session.publish_rows(report.cycle, report.time_s, rows)

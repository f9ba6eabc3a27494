"""What a page shows of one run, shared by the run (or the trace) and the web server.

A :class:`Session` holds the run's trace header and cycle lines (a trace file's, read once; or
a live run's, appended as it goes; on disk, :mod:`sas.web.lines`), the Gantt chart so far, how
it ended or failed, the latest sample of a live WM and the latest camera frame. The run's
thread writes, the server's reads: lines are only appended and everything else is replaced
whole or changed under a lock.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from sas.errors import InputError
from sas.executive.report import CycleReport
from sas.trace.reader import read_header, read_lines
from sas.viz.run_timeline import GrowingTimeline, RunTimeline
from sas.web.frames import FrameFile, trace_frames
from sas.web.history import WMIndex
from sas.web.lines import CycleLines
from sas.web.sample import WMSample, sample_wm


@dataclass(frozen=True)
class LiveSample:
    """A live WM right after ``cycle`` at world time ``time_s``."""

    cycle: int
    time_s: float
    sample: WMSample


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
        self.lines = CycleLines()
        self.index = WMIndex(header, self.lines, source)
        self._lock = threading.Lock()
        self._timeline = GrowingTimeline(self.arms)
        self._status = Status("running" if live else "done")
        self._live: LiveSample | None = None
        self._frame: tuple[int, bytes] | None = None
        #: A recorded MuJoCo run's camera frames (:mod:`sas.web.frames`), if kept.
        self.frames: FrameFile | None = None
        #: What the terminal should be told about the session (a broken frames file).
        self.notes: list[str] = []
        self.version = 0
        #: How many pages watch (set by the server): a live WM is sampled only while one does.
        self.watching = 0
        #: A page has been sent the latest sample (or none was taken yet): take the next one.
        #: A sample no page will be sent in time is not taken (a slow page, a page scrubbing).
        self.sample_wanted = True

    @property
    def arms(self) -> tuple[str, ...]:
        return tuple(self.header["config"]["arms"])

    @property
    def status(self) -> Status:
        return self._status

    @property
    def live_sample(self) -> LiveSample | None:
        return self._live

    @property
    def frame(self) -> tuple[int, bytes] | None:
        """(number, JPEG bytes) of the latest camera frame, if the world has a camera."""
        return self._frame

    def add_line(self, line: dict[str, Any]) -> None:
        """Take in the next cycle line."""
        self.lines.append(line)
        self._took(line)

    def add_report(self, report: CycleReport) -> None:
        """Take in the next cycle of a live run."""
        self.lines.add_report(report)
        last = self.lines.last
        assert last is not None
        self._took(last)

    def _took(self, line: dict[str, Any]) -> None:
        with self._lock:
            self._timeline.line(line)
        self._bump()

    def timeline(self) -> tuple[int, RunTimeline]:
        """How many lines have changed the Gantt chart so far, and the chart."""
        with self._lock:
            return self._timeline.changes, self._timeline.so_far()

    def publish_sample(self, cycle: int, time_s: float, sample: WMSample) -> None:
        """Show ``sample`` as the live WM."""
        with self._lock:
            self._live = LiveSample(cycle, time_s, sample)
            self.sample_wanted = False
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


def trace_session(path: str | Path, source: str | None = None) -> Session:
    """A session of the trace at ``path`` (called ``source`` on the page, default: the path):
    :class:`InputError` if it is not a trace at all; a trace that breaks off (a bad or cut
    line) shows the cycles before the break and says why. Camera frames kept next to it
    (``sas run --frames``) come with it."""
    header = read_header(path)
    if not isinstance(header.get("config"), dict) or "arms" not in header["config"]:
        raise InputError(f"{path}: malformed trace header: no arms")
    session = Session(header, str(path) if source is None else source, live=False)
    status = "no end line: the run was cut short"
    try:
        for line in read_lines(path):
            if line["type"] == "cycle":
                session.add_line(line)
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
    try:
        session.frames = trace_frames(path, header)
    except InputError as error:
        session.notes.append(f"{error}; showing no camera frames")
    return session


class LiveFeed:
    """The run's ``on_report`` feeding a session: every cycle's line, and while a page watches
    a sample of the WM at most ``rows_hz`` times a second of wall time, and only once a page
    was sent the last one; less often when taking it takes long (a large WM: at most a fifth
    of the run thread's processor time); a sample of the last cycle always."""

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
        self.session.add_report(report)
        now = self.clock()
        ended = report.outcome.value != "running"
        session = self.session
        wanted = session.watching and session.sample_wanted
        if not ended and (not wanted or now - self._sampled_at < self._gap_s):
            return
        self._sampled_at = now
        self.samples += 1
        cpu = time.thread_time()  # the sample's own cost, not its waits for the GIL
        sample = sample_wm(self.executive.wm)
        self._gap_s = max(self.period_s, 4 * (time.thread_time() - cpu))
        self.session.publish_sample(report.cycle, report.time_s, sample)

"""Camera frames of a recorded MuJoCo run, kept in a file next to its trace.

``sas run --world mujoco --trace RUN.jsonl --frames FPS`` renders the camera ``FPS`` times a
second of simulated time and keeps the JPEGs in ``RUN.frames.zip`` (:func:`frames_path`): a
zip (stored, not compressed: JPEGs do not shrink) of ``000000.jpg``, ``000001.jpg``, ... and
``frames.json``, which gives each frame's world time and the trace's task, world and seed, so
that a frames file is not shown with another run's trace. It appears atomically when the run
ends, like the trace (:mod:`sas.io.atomic`); an interrupted run keeps both. ``sas serve
RUN.jsonl`` finds it and shows, for the scrubbed cycle, the last frame at or before its time;
frames are read from the zip when asked, never all held.
"""

from __future__ import annotations

import bisect
import json
import threading
import zipfile
from pathlib import Path
from types import TracebackType
from typing import IO, Any, cast

from sas.errors import InputError
from sas.io.atomic import AtomicFile

#: Version of the frames file written by this sas.
FRAMES_VERSION = 1

_INDEX = "frames.json"


def frames_path(trace: str | Path) -> Path:
    """Where the frames of the trace at ``trace`` are: ``RUN.jsonl`` -> ``RUN.frames.zip``."""
    path = Path(trace)
    return path.with_name(f"{path.stem}.frames.zip")


def _run_of(header: dict[str, Any]) -> dict[str, Any]:
    return {key: header.get(key) for key in ("task", "world", "seed")}


class FrameWriter:
    """Writes frames (:meth:`add`) to ``path``, which appears at :meth:`close`.

    As a context manager: closed when the block ends or is interrupted (Ctrl-C), discarded
    (the file at ``path`` left as it was) when it raises anything else."""

    def __init__(self, path: str | Path, header: dict[str, Any], fps: float) -> None:
        self.path = Path(path)
        self._file = AtomicFile(self.path, "wb")
        self._zip = zipfile.ZipFile(cast(IO[bytes], self._file.handle), "w", zipfile.ZIP_STORED)
        self._index = {"version": FRAMES_VERSION, **_run_of(header), "fps": fps}
        self.times: list[float] = []

    def add(self, time_s: float, jpeg: bytes) -> None:
        """Keep one frame of world time ``time_s`` (not before the last one's)."""
        self._zip.writestr(f"{len(self.times):06d}.jpg", jpeg)
        self.times.append(time_s)

    def close(self) -> None:
        if self._file.closed:
            return
        self._zip.writestr(_INDEX, json.dumps({**self._index, "times": self.times}))
        self._zip.close()
        self._file.commit()

    def discard(self, error: BaseException) -> None:
        if self._file.closed:
            return
        self._zip.close()
        self._file.discard(error)

    def __enter__(self) -> FrameWriter:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        if error is None or isinstance(error, KeyboardInterrupt):
            self.close()
        else:
            self.discard(error)


class FrameFile:
    """The frames of a trace, read from their file as they are asked for."""

    def __init__(self, path: str | Path, header: dict[str, Any]) -> None:
        self.path = Path(path)
        try:
            self._zip = zipfile.ZipFile(self.path)
            index = json.loads(self._zip.read(_INDEX))
        except (OSError, zipfile.BadZipFile, KeyError, ValueError) as error:
            raise InputError(f"{self.path}: not a frames file ({error})") from error
        if not isinstance(index, dict) or index.get("version") != FRAMES_VERSION:
            raise InputError(f"{self.path}: not a frames file of version {FRAMES_VERSION}")
        if _run_of(index) != _run_of(header):
            raise InputError(f"{self.path}: the frames of another run than the trace's")
        times = index.get("times")
        if not isinstance(times, list) or not all(isinstance(t, int | float) for t in times):
            raise InputError(f"{self.path}: malformed frame times")
        self.times: list[float] = [float(t) for t in times]
        self._lock = threading.Lock()

    def __len__(self) -> int:
        return len(self.times)

    def number_at(self, time_s: float) -> int | None:
        """The last frame at or before world time ``time_s``, if any."""
        at = bisect.bisect_right(self.times, time_s + 1e-9)
        return at - 1 if at else None

    def jpeg(self, number: int) -> bytes:
        """Frame ``number``; :class:`InputError` if there is none such or it is unreadable."""
        if not 0 <= number < len(self.times):
            raise InputError(f"{self.path}: frames 0..{len(self.times) - 1}, not {number}")
        try:
            with self._lock:
                return self._zip.read(f"{number:06d}.jpg")
        except (OSError, zipfile.BadZipFile, KeyError) as error:
            raise InputError(f"{self.path}: frame {number} unreadable ({error})") from error


def trace_frames(trace: str | Path, header: dict[str, Any]) -> FrameFile | None:
    """The frames next to ``trace``, if it has any; :class:`InputError` if they are broken."""
    path = frames_path(trace)
    if not path.exists():
        return None
    return FrameFile(path, header)

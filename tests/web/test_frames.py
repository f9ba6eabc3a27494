"""A recorded run's camera frames file: written atomically, read frame by frame, checked."""

from __future__ import annotations

import zipfile
from pathlib import Path

import pytest

from sas.errors import InputError
from sas.web.frames import FrameFile, FrameWriter, frames_path, trace_frames
from sas.web.session import trace_session

HEADER = {"task": "pizza", "world": "mujoco", "seed": 7}


def write_frames(path: Path, times: list[float], header: dict = HEADER) -> None:
    with FrameWriter(path, header, 2.0) as writer:
        for number, t in enumerate(times):
            writer.add(t, f"jpeg {number}".encode())


def test_frames_read_back_by_time(tmp_path: Path) -> None:
    path = tmp_path / "run.frames.zip"
    write_frames(path, [0.0, 0.5, 1.0, 1.5])
    frames = FrameFile(path, HEADER)
    assert len(frames) == 4
    assert frames.number_at(0.0) == 0
    assert frames.number_at(0.49) == 0
    assert frames.number_at(0.5) == 1
    assert frames.number_at(99.0) == 3
    assert frames.number_at(-1.0) is None
    assert frames.jpeg(2) == b"jpeg 2"
    with pytest.raises(InputError, match=r"frames 0\.\.3, not 4"):
        frames.jpeg(4)


def test_the_file_appears_only_when_complete(tmp_path: Path) -> None:
    path = tmp_path / "run.frames.zip"
    write_frames(path, [0.0])
    with pytest.raises(RuntimeError), FrameWriter(path, HEADER, 2.0) as writer:
        writer.add(0.0, b"new")
        assert FrameFile(path, HEADER).jpeg(0) == b"jpeg 0"  # the old one, while writing
        raise RuntimeError("the run broke")
    assert FrameFile(path, HEADER).jpeg(0) == b"jpeg 0"  # discarded: the old one is intact
    assert [p.name for p in tmp_path.iterdir()] == ["run.frames.zip"]
    with pytest.raises(KeyboardInterrupt), FrameWriter(path, HEADER, 2.0) as writer:
        writer.add(0.0, b"kept")
        raise KeyboardInterrupt
    assert FrameFile(path, HEADER).jpeg(0) == b"kept"  # an interrupted run keeps its frames


def test_broken_or_foreign_frames_are_refused(tmp_path: Path) -> None:
    path = tmp_path / "run.frames.zip"
    path.write_text("not a zip")
    with pytest.raises(InputError, match="not a frames file"):
        FrameFile(path, HEADER)
    with zipfile.ZipFile(path, "w") as archive:
        archive.writestr("000000.jpg", b"x")
    with pytest.raises(InputError, match="not a frames file"):
        FrameFile(path, HEADER)
    write_frames(path, [0.0], {**HEADER, "seed": 8})
    with pytest.raises(InputError, match="another run"):
        FrameFile(path, HEADER)


def test_a_trace_session_finds_its_frames(pizza_trace: Path, tmp_path: Path) -> None:
    trace = tmp_path / "pizza.jsonl"
    trace.write_bytes(pizza_trace.read_bytes())
    assert frames_path(trace) == tmp_path / "pizza.frames.zip"
    assert trace_frames(trace, {}) is None
    session = trace_session(trace)
    assert session.frames is None and session.notes == []
    frames_path(trace).write_text("junk")
    session = trace_session(trace)
    assert session.frames is None
    assert len(session.notes) == 1 and "not a frames file" in session.notes[0]
    write_frames(frames_path(trace), [0.0, 1.0], session.header)
    session = trace_session(trace)
    assert session.frames is not None and len(session.frames) == 2

"""The MVNX reader converts all frames at once: the same numbers as frame by frame, and the same
first error as a reader that stops at the first bad frame."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from sas.errors import InputError
from sas.teaching.mvnx import _frame_parts, _raw_frame, _segment_layout, read_mvnx
from sas.teaching.mvnx_writer import SegmentTrack, write_mvnx

FIXTURE = Path(__file__).parent / "data" / "xsens_23_segments_60hz.mvnx"
_LABELS = [
    "Pelvis", "T8", "Head", "LeftUpperArm", "LeftForeArm", "LeftHand",
    "RightUpperArm", "RightForeArm", "RightHand", "L5", "Neck",
]  # fmt: skip


def _frame_by_frame(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Positions and orientations of every normal frame, one frame at a time."""
    root = ET.parse(path).getroot()
    segments = next(e for e in root.iter() if e.tag.endswith("segments"))
    layout = _segment_layout(segments, path)
    frames = [e for e in root.iter() if e.tag.endswith("frame") and e.get("type") == "normal"]
    parts = [_frame_parts(_raw_frame(f, k), layout, "here") for k, f in enumerate(frames)]
    return np.stack([p for p, _ in parts]), np.stack([o for _, o in parts])


def test_all_frames_at_once_equal_frame_by_frame_bit_for_bit(tmp_path: Path) -> None:
    rng = np.random.default_rng(11)
    count = 400
    tracks = []
    for label in _LABELS:
        q = rng.normal(size=(count, 4)) * rng.uniform(0.5, 2.0, size=(count, 1))  # not unit
        points = {f"p{label[:-4]}TopOfHand": rng.uniform(-0.1, 0.1, 3)} if "Hand" in label else {}
        tracks.append(SegmentTrack(label, rng.uniform(-1, 1, (count, 3)), q, points))
    path = tmp_path / "random.mvnx"
    write_mvnx(path, 120.0, tracks)
    capture = read_mvnx(path)
    positions, orientations = _frame_by_frame(path)
    assert capture.positions_m.shape == positions.shape == (count, 11, 3)
    assert capture.positions_m.tobytes() == positions.tobytes()
    assert capture.orientations_wxyz.tobytes() == orientations.tobytes()


def _variant(tmp_path: Path, *edits: tuple[str, str]) -> Path:
    text = FIXTURE.read_text(encoding="utf-8")
    for old, new in edits:
        assert old in text
        text = text.replace(old, new, 1)
    path = tmp_path / "variant.mvnx"
    path.write_text(text, encoding="utf-8")
    return path


_NAN_IN_FRAME_2 = ("0.300000 0.180000 1.150000", "nan 0.180000 1.150000")


@pytest.mark.parametrize(
    ("edits", "message"),
    [
        # A bad frame comes before a later error in the file: the bad frame is named.
        (
            (_NAN_IN_FRAME_2, ("</frames>", '<frame time="50" type="mystery"></frame></frames>')),
            "frame 2 (index 2): <position> of segment LeftForeArm",
        ),
        ((_NAN_IN_FRAME_2, ("</frames>", "")), "frame 2 (index 2): <position>"),
        # In one frame: its position, then its orientation, then its time.
        (
            (('time="17" index="1"', 'time="soon" index="1"'), _NAN_IN_FRAME_2),
            "frame 1 (index 1): missing or invalid time 'soon'",
        ),
        (
            (('time="33" index="2"', 'time="soon" index="2"'), _NAN_IN_FRAME_2),
            "frame 2 (index 2): <position>",
        ),
    ],
)
def test_the_first_bad_frame_is_the_error(
    tmp_path: Path, edits: tuple[tuple[str, str], ...], message: str
) -> None:
    with pytest.raises(InputError) as error:
        read_mvnx(_variant(tmp_path, *edits))
    assert message in str(error.value)


@pytest.mark.parametrize(
    ("replacement", "message"),
    [
        ("", "frame 1 (index 1): no <orientation> element"),
        ("<orientation></orientation>", "frame 1 (index 1): <orientation> has 0 values"),
        ("<orientation>1 0 0 x</orientation>", "frame 1 (index 1): <orientation>: not a list"),
    ],
)
def test_a_missing_empty_or_wordy_element_is_named(
    tmp_path: Path, replacement: str, message: str
) -> None:
    text = FIXTURE.read_text(encoding="utf-8")
    start = text.index("<orientation>", text.index('<frame time="17" index="1"'))
    end = text.index("</orientation>", start) + len("</orientation>")
    path = tmp_path / "variant.mvnx"
    path.write_text(text[:start] + replacement + text[end:], encoding="utf-8")
    with pytest.raises(InputError) as error:
        read_mvnx(path)
    assert message in str(error.value)

"""The MVNX reader on a hand-written 23-segment export, its errors, and the writer round trip."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.errors import InputError
from sas.teaching.mvnx import BodyPart, read_mvnx
from sas.teaching.mvnx_writer import SegmentTrack, write_mvnx

DATA = Path(__file__).parent / "data"
FIXTURE = DATA / "xsens_23_segments_60hz.mvnx"


def test_reads_normal_frames_at_the_recordings_rate_skipping_calibration() -> None:
    capture = read_mvnx(FIXTURE)
    assert capture.frame_rate_hz == 60.0
    assert len(capture) == 3
    np.testing.assert_allclose(capture.times_s, [0.0, 0.017, 0.033])
    # The tpose frames hold 9s and 8s everywhere: none of them may leak into the recording.
    assert np.all(np.abs(capture.positions_m) < 2.0)


def test_parts_come_from_the_segments_picked_by_label() -> None:
    capture = read_mvnx(FIXTURE)
    np.testing.assert_allclose(capture.position(BodyPart.STERNUM)[0], [0.10, 0.0, 1.30])
    np.testing.assert_allclose(capture.position(BodyPart.PELVIS)[0], [0.0, 0.0, 0.95])
    np.testing.assert_allclose(capture.position(BodyPart.HEAD)[0], [0.0, 0.0, 1.60])
    np.testing.assert_allclose(capture.position(BodyPart.LEFT_SHOULDER)[0], [0.0, 0.18, 1.45])
    np.testing.assert_allclose(capture.position(BodyPart.RIGHT_ELBOW)[0], [0.0, -0.18, 1.15])
    np.testing.assert_allclose(capture.position(BodyPart.LEFT_WRIST)[0], [0.0, 0.18, 0.90])
    # Frame 2 moves only the LeftForeArm origin, which is the left elbow.
    np.testing.assert_allclose(capture.position(BodyPart.LEFT_ELBOW)[2], [0.30, 0.18, 1.15])
    np.testing.assert_allclose(capture.position(BodyPart.LEFT_WRIST)[2], [0.0, 0.18, 0.90])


def test_quaternions_are_w_first_and_the_palm_follows_the_hand() -> None:
    capture = read_mvnx(FIXTURE)
    sternum = capture.orientation(BodyPart.STERNUM)[1]
    # +90 degrees about z: the sternum's x axis points along world +y.
    np.testing.assert_allclose(sternum @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], atol=1e-6)
    # Palm = wrist + R_hand (pLeftTopOfHand / 2); unrotated it lies +y, turned about x it is +z.
    np.testing.assert_allclose(capture.position(BodyPart.LEFT_HAND)[0], [0.0, 0.27, 0.90])
    np.testing.assert_allclose(
        capture.position(BodyPart.LEFT_HAND)[1], [0.0, 0.18, 0.99], atol=1e-6
    )
    np.testing.assert_allclose(capture.position(BodyPart.RIGHT_HAND)[0], [0.0, -0.27, 0.90])


def _variant(tmp_path: Path, old: str, new: str, count: int = 1) -> Path:
    text = FIXTURE.read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / "variant.mvnx"
    path.write_text(text.replace(old, new, count), encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ('time="33" index="2"', 'time="60" index="2"', "gap of 43 ms before frame 2 (index 2)"),
        ('time="33" index="2"', 'time="10" index="2"', "time does not increase at frame 2"),
        ("0.300000 0.180000 1.150000", "nan 0.180000 1.150000", "frame 2 (index 2)"),
        ("0.300000 0.180000 1.150000", "inf 0.180000 1.150000", "NaN or infinite"),
        ("0.300000 0.180000 1.150000", "nan 0.180000 1.150000", "segment LeftForeArm"),
        ("0.300000 0.180000 1.150000", "0.300000 0.180000", "expected 69"),
        ('frameRate="60"', 'frameRate="fast"', "no valid frameRate"),
        ('<segment label="T8" id="5">', '<segment label="Chest" id="5">', "T8 or Sternum"),
        ('type="tpose-isb"', 'type="mystery"', "unknown type 'mystery'"),
    ],
)
def test_bad_input_names_the_file_and_the_frame(
    tmp_path: Path, old: str, new: str, message: str
) -> None:
    path = _variant(tmp_path, old, new)
    with pytest.raises(InputError) as error:
        read_mvnx(path)
    assert str(path) in str(error.value)
    assert message in str(error.value)


def test_truncated_file_is_an_input_error(tmp_path: Path) -> None:
    text = FIXTURE.read_text(encoding="utf-8")
    path = tmp_path / "cut.mvnx"
    path.write_text(text[: len(text) // 2], encoding="utf-8")
    with pytest.raises(InputError, match="not well-formed MVNX XML at line"):
        read_mvnx(path)


def test_foreign_xml_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "other.mvnx"
    path.write_text('<?xml version="1.0"?><svg><rect/></svg>', encoding="utf-8")
    with pytest.raises(InputError, match=r"not an MVNX file \(root element <svg>\)"):
        read_mvnx(path)


def test_only_calibration_frames_is_an_input_error(tmp_path: Path) -> None:
    text = FIXTURE.read_text(encoding="utf-8")
    start = text.index('<frame time="0" index="0"')
    end = text.index("</frames>")
    path = tmp_path / "calibration_only.mvnx"
    path.write_text(text[:start] + text[end:], encoding="utf-8")
    with pytest.raises(InputError, match="no normal frames"):
        read_mvnx(path)


def test_writer_round_trip_through_the_reader(tmp_path: Path) -> None:
    rng = np.random.default_rng(3)
    count = 25
    labels = [
        "Pelvis", "T8", "Head", "LeftUpperArm", "LeftForeArm", "LeftHand",
        "RightUpperArm", "RightForeArm", "RightHand",
    ]  # fmt: skip
    quaternions = rng.normal(size=(len(labels), count, 4))
    quaternions /= np.linalg.norm(quaternions, axis=2, keepdims=True)
    quaternions[quaternions[..., 0] < 0] *= -1
    positions = rng.uniform(-1, 1, size=(len(labels), count, 3))
    tracks = [
        SegmentTrack(label, positions[k], quaternions[k], {}) for k, label in enumerate(labels)
    ]
    path = tmp_path / "round.mvnx"
    write_mvnx(path, 100.0, tracks)
    capture = read_mvnx(path)
    assert capture.frame_rate_hz == 100.0
    np.testing.assert_allclose(capture.times_s, np.arange(count) / 100.0, atol=1e-9)
    np.testing.assert_allclose(capture.position(BodyPart.LEFT_ELBOW), positions[4], atol=1e-6)
    np.testing.assert_allclose(
        capture.orientations_wxyz[:, 0, :], quaternions[1], atol=2e-6
    )  # sternum = T8


_LABELS = [
    "Pelvis", "T8", "Head", "LeftUpperArm", "LeftForeArm", "LeftHand",
    "RightUpperArm", "RightForeArm", "RightHand",
]  # fmt: skip


@settings(max_examples=40, deadline=None)
@given(
    order=st.permutations(list(range(len(_LABELS) + 3))),
    rate=st.sampled_from([60.0, 100.0, 120.0, 240.0]),
    seed=st.integers(0, 2**31),
)
def test_segments_are_found_by_label_in_any_order(
    tmp_path_factory: pytest.TempPathFactory, order: list[int], rate: float, seed: int
) -> None:
    """Shuffled segments, and extra ones (L5, Neck, LeftToe), read as the same 11 parts."""
    rng = np.random.default_rng(seed)
    count = 6
    labels = [*_LABELS, "L5", "Neck", "LeftToe"]
    tracks = []
    for label in labels:
        q = rng.normal(size=(count, 4))
        q /= np.linalg.norm(q, axis=1, keepdims=True)
        points = {f"p{label[:-4]}TopOfHand": np.array([0.0, 0.18, 0.0])} if "Hand" in label else {}
        tracks.append(SegmentTrack(label, rng.uniform(-1, 1, (count, 3)), q, points))
    folder = tmp_path_factory.mktemp("order")
    write_mvnx(folder / "a.mvnx", rate, tracks)
    write_mvnx(folder / "b.mvnx", rate, [tracks[k] for k in order])
    a, b = read_mvnx(folder / "a.mvnx"), read_mvnx(folder / "b.mvnx")
    assert a.frame_rate_hz == b.frame_rate_hz == rate
    np.testing.assert_array_equal(a.positions_m, b.positions_m)
    np.testing.assert_array_equal(a.orientations_wxyz, b.orientations_wxyz)
    np.testing.assert_allclose(a.position(BodyPart.RIGHT_ELBOW), tracks[7].positions_m, atol=1e-6)


@settings(max_examples=60, deadline=None)
@given(values=st.lists(st.floats(allow_nan=True, allow_infinity=True, width=64), max_size=30))
def test_the_writer_formats_each_number_with_six_decimals(values: list[float]) -> None:
    from sas.teaching.mvnx_writer import _numbers_text

    assert _numbers_text(np.array(values)) == " ".join(format(v, ".6f") for v in values)

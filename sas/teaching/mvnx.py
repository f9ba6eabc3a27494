"""Read Xsens MVNX motion capture files (and write them, for the synthetic teacher).

MVNX is the XML export of Xsens MVN. The reader looks every element up by its name, never by its
position among its siblings, so exports with extra elements (sensors, joints, ergonomic angles,
velocities, comments) or another element order read the same. What it relies on:

* the root element ``mvnx`` (any XML namespace), and in it ``subject`` with the attribute
  ``frameRate`` (the recording's own rate: 60, 100, 240 Hz ...);
* ``subject/segments/segment`` with ``label`` (and optional ``points/point`` with a ``pos_b``
  body-frame offset); the order of these segments is the order of the per-frame data;
* ``subject/frames/frame`` with ``type`` and ``time`` (ms since the start of the recording):
  frames of type ``identity``, ``tpose`` and ``tpose-isb`` are calibration poses and are skipped,
  frames of type ``normal`` are the recording; each has ``orientation`` (4 numbers per segment,
  quaternion w first, segment frame to world) and ``position`` (3 numbers per segment, metres).

The Xsens world frame is Z up (X the heading at calibration), distances in metres.

The paper's 11 body parts (Sec. III-A) come from the segments of a real 23-segment export by
label, and from the segment *origins*, which in MVN sit at the joints:

=============  ==========================================================================
part           source
=============  ==========================================================================
pelvis         segment ``Pelvis`` (origin at the hip origin)
sternum        segment ``T8`` (older exports: ``Sternum``)
head           segment ``Head``
shoulder       origin of ``<Side>UpperArm`` = the glenohumeral joint ``j<Side>Shoulder``
elbow          origin of ``<Side>ForeArm`` = the elbow joint ``j<Side>Elbow``
wrist          origin of ``<Side>Hand`` = the wrist joint ``j<Side>Wrist``
hand           the palm centre: half-way from the wrist to the segment point
               ``p<Side>TopOfHand`` (the wrist itself when the export has no such point)
=============  ==========================================================================

Each part's orientation is that of its segment (shoulder: upper arm, elbow: forearm, wrist and
hand: hand).  Bad input raises :class:`~sas.errors.InputError` naming the file and the frame.
The parts and the recording read (:class:`BodyPart`, :class:`MotionCapture`) are defined in
:mod:`sas.teaching.motion_capture`.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sas.arrays import FloatArray
from sas.errors import InputError
from sas.primitives.rotations import matrix_from_quaternion
from sas.teaching.motion_capture import BODY_PARTS, PART_COLUMN, BodyPart, MotionCapture

#: Frame types that MVN writes before the recording (calibration poses), skipped by the reader.
CALIBRATION_FRAME_TYPES = frozenset({"identity", "tpose", "tpose-isb"})
#: A step between frames longer than this many frame periods is a gap in the recording.
MAX_STEP_IN_PERIODS = 1.5
MVNX_NAMESPACE = "http://www.xsens.com/mvn/mvnx"


#: Accepted segment labels per role, first match wins.
_STERNUM_LABELS = ("T8", "Sternum")
_FOREARM_SUFFIXES = ("ForeArm", "LowerArm")


# ----------------------------------------------------------------------------------- reading


def _local(tag: str) -> str:
    """Element name without its XML namespace."""
    return tag.rsplit("}", 1)[-1]


def _child(element: ET.Element, name: str) -> ET.Element | None:
    for child in element:
        if _local(child.tag) == name:
            return child
    return None


def _numbers(text: str | None, where: str) -> FloatArray:
    try:
        values = np.array((text or "").split(), dtype=float)
    except ValueError as error:
        raise InputError(f"{where}: not a list of numbers ({error})") from error
    return values


@dataclass(frozen=True)
class _SegmentLayout:
    """Where each needed segment sits in the per-frame data, and the hands' palm offsets."""

    columns: dict[BodyPart, int]
    palm_offsets_m: dict[BodyPart, FloatArray]
    labels: tuple[str, ...]

    @property
    def segment_count(self) -> int:
        return len(self.labels)


def _segment_layout(segments: ET.Element, source: Path) -> _SegmentLayout:
    labels: list[str] = []
    points: dict[str, dict[str, FloatArray]] = {}
    for segment in segments:
        if _local(segment.tag) != "segment":
            continue
        label = segment.get("label")
        if not label:
            raise InputError(f"{source}: a <segment> has no label")
        labels.append(label)
        points[label] = {}
        point_list = _child(segment, "points")
        for point in point_list if point_list is not None else ():
            offset = _child(point, "pos_b")
            if _local(point.tag) == "point" and offset is not None and point.get("label"):
                value = _numbers(offset.text, f"{source}: segment {label} point")
                if value.shape != (3,) or not np.all(np.isfinite(value)):
                    raise InputError(f"{source}: segment {label}: bad point {point.get('label')}")
                points[label][str(point.get("label"))] = value

    def find(*candidates: str) -> int:
        for candidate in candidates:
            if candidate in labels:
                return labels.index(candidate)
        raise InputError(
            f"{source}: no segment labelled {' or '.join(candidates)} "
            f"(segments: {', '.join(labels) or 'none'})"
        )

    columns = {
        BodyPart.PELVIS: find("Pelvis"),
        BodyPart.STERNUM: find(*_STERNUM_LABELS),
        BodyPart.HEAD: find("Head"),
    }
    palm_offsets: dict[BodyPart, FloatArray] = {}
    for side, shoulder, elbow, wrist, hand in (
        (
            "Left",
            BodyPart.LEFT_SHOULDER,
            BodyPart.LEFT_ELBOW,
            BodyPart.LEFT_WRIST,
            BodyPart.LEFT_HAND,
        ),
        (
            "Right",
            BodyPart.RIGHT_SHOULDER,
            BodyPart.RIGHT_ELBOW,
            BodyPart.RIGHT_WRIST,
            BodyPart.RIGHT_HAND,
        ),
    ):
        columns[shoulder] = find(f"{side}UpperArm")
        columns[elbow] = find(*(f"{side}{suffix}" for suffix in _FOREARM_SUFFIXES))
        columns[wrist] = find(f"{side}Hand")
        columns[hand] = columns[wrist]
        top = points[f"{side}Hand"].get(f"p{side}TopOfHand")
        palm_offsets[hand] = np.zeros(3) if top is None else 0.5 * top
    return _SegmentLayout(columns, palm_offsets, tuple(labels))


def _iter_events(path: Path) -> Iterator[tuple[str, ET.Element]]:
    try:
        yield from ET.iterparse(path, events=("start", "end"))
    except ET.ParseError as error:
        line, column = error.position
        raise InputError(
            f"{path}: not well-formed MVNX XML at line {line}, column {column} "
            f"(truncated or damaged file?)"
        ) from error
    except OSError as error:
        raise InputError(f"{path}: cannot read ({error.strerror})") from error


def read_mvnx(path: str | Path) -> MotionCapture:
    """Read the normal frames of an MVNX file into the paper's 11 body parts.

    Raises :class:`InputError` for foreign or truncated XML, missing segments, a missing frame
    rate, a frame with the wrong number of values, NaN or infinite values, time stamps that do
    not increase, and gaps longer than :data:`MAX_STEP_IN_PERIODS` frame periods.
    """
    source = Path(path)
    layout: _SegmentLayout | None = None
    frame_rate_hz: float | None = None
    frames: list[_RawFrame] = []
    depth = 0
    try:
        for event, element in _iter_events(source):
            name = _local(element.tag)
            if event == "start":
                if depth == 0 and name != "mvnx":
                    raise InputError(f"{source}: not an MVNX file (root element <{name}>)")
                depth += 1
                if name == "subject":
                    frame_rate_hz = _frame_rate(element, source)
                continue
            depth -= 1
            if name == "segments":
                layout = _segment_layout(element, source)
            elif name == "frame":
                kind = element.get("type", "normal")
                if kind not in CALIBRATION_FRAME_TYPES:
                    if kind != "normal":
                        raise InputError(f"{source}: frame of unknown type {kind!r}")
                    if layout is None or frame_rate_hz is None:
                        raise InputError(f"{source}: frames before the <subject>/<segments> header")
                    frames.append(_raw_frame(element, len(frames)))
                element.clear()
        if depth != 0:
            raise InputError(f"{source}: the MVNX file ends before its root element closes")
    except InputError:
        if layout is not None:  # a bad frame before this error is the file's first error
            _frame_arrays(frames, layout, source)
        raise
    if frame_rate_hz is None:
        raise InputError(f"{source}: no <subject> element with a frame rate")
    if layout is None or not frames:
        raise InputError(f"{source}: no normal frames (only calibration frames, or none)")
    times_ms, positions, orientations = _frame_arrays(frames, layout, source)
    indices = [frame.index for frame in frames]
    times = _checked_times_s(np.array(times_ms), indices, frame_rate_hz, source)
    return MotionCapture(
        source=str(source),
        frame_rate_hz=frame_rate_hz,
        start_time_s=times_ms[0] / 1000.0,
        times_s=times,
        positions_m=positions,
        orientations_wxyz=orientations,
    )


@dataclass(frozen=True)
class _RawFrame:
    """A normal frame's text as read (its element is cleared at once to keep memory flat);
    ``None`` for an element the frame does not have."""

    index: str
    time: str | None
    position: str | None
    orientation: str | None


def _raw_frame(frame: ET.Element, count: int) -> _RawFrame:
    position, orientation = _child(frame, "position"), _child(frame, "orientation")
    return _RawFrame(
        frame.get("index", str(count)),
        frame.get("time"),
        None if position is None else position.text or "",
        None if orientation is None else orientation.text or "",
    )


def _frame_arrays(
    frames: list[_RawFrame], layout: _SegmentLayout, source: Path
) -> tuple[list[float], FloatArray, FloatArray]:
    """The frames' times (ms), positions (n, 11, 3) and orientations (n, 11, 4), or the first
    bad frame's error.

    All frames are converted at once (a recording has thousands; one frame's arithmetic is a
    few microseconds of work under tens of numpy calls); any doubt sends them through the
    frame-by-frame reader, :func:`_frame_parts`, which finds and names the first bad one. Both
    do the same float operations on each value, so they give the same numbers bit for bit.
    """
    segments = layout.segment_count
    texts = [(f.position, f.orientation) for f in frames]
    try:
        times_ms = [float(f.time) for f in frames]  # type: ignore[arg-type]
        split = [(p.split(), o.split()) for p, o in texts]  # type: ignore[union-attr]
        if all(math.isfinite(t) for t in times_ms) and all(
            len(p) == 3 * segments and len(o) == 4 * segments for p, o in split
        ):
            values_p = np.array([v for p, _ in split for v in p], dtype=float)
            values_o = np.array([v for _, o in split for v in o], dtype=float)
            if np.isfinite(values_p).all() and np.isfinite(values_o).all():
                columns = [layout.columns[part] for part in BODY_PARTS]
                positions = values_p.reshape(len(frames), segments, 3)[:, columns]
                orientations = values_o.reshape(len(frames), segments, 4)[:, columns]
                norms = np.linalg.norm(orientations, axis=2)
                if not np.any(norms < 1e-6):
                    orientations /= norms[:, :, None]
                    _add_palm_offsets(positions, orientations, layout)
                    return times_ms, positions, orientations
    except (TypeError, AttributeError, ValueError):
        pass  # a missing time or element, or a word that is not a number: named below
    times: list[float] = []
    rows_position: list[FloatArray] = []
    rows_orientation: list[FloatArray] = []
    for k, frame in enumerate(frames):
        where = f"{source}: frame {k} (index {frame.index})"
        position, orientation = _frame_parts(frame, layout, where)
        times.append(_frame_time_ms(frame.time, where))
        rows_position.append(position)
        rows_orientation.append(orientation)
    return times, np.stack(rows_position), np.stack(rows_orientation)


def _frame_rate(subject: ET.Element, source: Path) -> float:
    text = subject.get("frameRate")
    try:
        rate = float(text) if text is not None else math.nan
    except ValueError:
        rate = math.nan
    if not (math.isfinite(rate) and rate > 0):
        raise InputError(f"{source}: <subject> has no valid frameRate (got {text!r})")
    return rate


def _frame_time_ms(text: str | None, where: str) -> float:
    try:
        value = float(text) if text is not None else math.nan
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise InputError(f"{where}: missing or invalid time {text!r}")
    return value


def _frame_parts(
    frame: _RawFrame, layout: _SegmentLayout, where: str
) -> tuple[FloatArray, FloatArray]:
    """One frame's positions (11, 3) and orientations (11, 4), checked value by value."""
    arrays = {}
    for name, text, width in (
        ("position", frame.position, 3),
        ("orientation", frame.orientation, 4),
    ):
        if text is None:
            raise InputError(f"{where}: no <{name}> element")
        values = _numbers(text, f"{where}: <{name}>")
        if values.shape[0] != width * layout.segment_count:
            raise InputError(
                f"{where}: <{name}> has {values.shape[0]} values, expected "
                f"{width * layout.segment_count} ({width} per segment)"
            )
        if not np.all(np.isfinite(values)):
            bad = int(np.flatnonzero(~np.isfinite(values))[0]) // width
            raise InputError(
                f"{where}: <{name}> of segment {layout.labels[bad]} (number {bad + 1}) "
                "is NaN or infinite"
            )
        arrays[name] = values.reshape(layout.segment_count, width)
    columns = [layout.columns[part] for part in BODY_PARTS]
    positions = arrays["position"][columns].copy()
    orientations = arrays["orientation"][columns].copy()
    norms = np.linalg.norm(orientations, axis=1)
    if np.any(norms < 1e-6):
        raise InputError(f"{where}: a zero orientation quaternion")
    orientations /= norms[:, None]
    _add_palm_offsets(positions, orientations, layout)
    return positions, orientations


def _add_palm_offsets(
    positions: FloatArray, orientations: FloatArray, layout: _SegmentLayout
) -> None:
    """Move each hand's position (wrist) to its palm centre: its offset turned by the hand's
    orientation, in one frame (arrays (11, ...)) or many at once (arrays (n, 11, ...))."""
    for part, offset in layout.palm_offsets_m.items():
        column = PART_COLUMN[part]
        quaternion = orientations[..., column, :]
        unit = quaternion / np.linalg.norm(quaternion, axis=-1, keepdims=True)
        positions[..., column, :] += matrix_from_quaternion(unit) @ offset


def _checked_times_s(
    times_ms: FloatArray, indices: list[str], frame_rate_hz: float, source: Path
) -> FloatArray:
    steps_s = np.diff(times_ms) / 1000.0
    period_s = 1.0 / frame_rate_hz
    for k in np.flatnonzero(steps_s <= 0.0)[:1]:
        raise InputError(
            f"{source}: time does not increase at frame {k + 1} (index {indices[k + 1]}): "
            f"{times_ms[k + 1]:g} ms after {times_ms[k]:g} ms"
        )
    for k in np.flatnonzero(steps_s > MAX_STEP_IN_PERIODS * period_s)[:1]:
        raise InputError(
            f"{source}: gap of {steps_s[k] * 1000:g} ms before frame {k + 1} "
            f"(index {indices[k + 1]}) in a {frame_rate_hz:g} Hz recording"
        )
    return (times_ms - times_ms[0]) / 1000.0

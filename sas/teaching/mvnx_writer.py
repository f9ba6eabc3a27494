"""Write Xsens MVNX files, as the synthetic teacher does (read them with :mod:`sas.teaching.mvnx`).

The layout is MVN's (MVNX 4): the ``mvnx`` namespace, a ``subject`` with its ``frameRate``, the
``segments`` with their body-frame ``points``, MVN's three calibration frames (``identity``,
``tpose``, ``tpose-isb``) and then one ``normal`` frame per sample with ``orientation``
(w-first quaternions) and ``position`` (metres, Z up).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sas.arrays import FloatArray
from sas.io.atomic import write_atomic
from sas.teaching.mvnx import MVNX_NAMESPACE


@dataclass(frozen=True, eq=False)
class SegmentTrack:
    """One MVNX segment over a recording, as the writer takes it.

    ``positions_m`` shape (n, 3) and ``orientations_wxyz`` shape (n, 4) are in the world frame;
    ``points_m`` maps point labels to body-frame offsets, shape (3,), written as ``pos_b``.
    """

    label: str
    positions_m: FloatArray
    orientations_wxyz: FloatArray
    points_m: dict[str, FloatArray] = field(default_factory=dict)


def _numbers_text(values: FloatArray) -> str:
    """The numbers with six decimals, spaced. Python floats, not numpy's scalars, are formatted:
    the same text at a third of the cost (a pizza demonstration writes ~700,000 numbers)."""
    numbers = values.ravel().tolist()
    return ("%.6f " * len(numbers) % tuple(numbers))[:-1]


def write_mvnx(
    path: str | Path,
    frame_rate_hz: float,
    tracks: Sequence[SegmentTrack],
    subject_label: str = "sas synthetic teacher",
) -> None:
    """Write ``tracks`` as an MVNX 4 file (atomically), with MVN's three calibration frames.

    Frame ``k`` gets ``time = round(1000 k / frame_rate_hz)`` ms, as MVN writes it.
    """
    count = tracks[0].positions_m.shape[0]
    if any(
        t.positions_m.shape != (count, 3) or t.orientations_wxyz.shape != (count, 4) for t in tracks
    ):
        raise ValueError("every segment track needs positions (n, 3) and orientations (n, 4)")
    positions = np.stack([t.positions_m for t in tracks], axis=1)
    orientations = np.stack([t.orientations_wxyz for t in tracks], axis=1)
    lines = [
        '<?xml version="1.0" encoding="UTF-8" standalone="yes"?>',
        f'<mvnx version="4" xmlns="{MVNX_NAMESPACE}">',
        '<mvn version="sas" build="synthetic"/>',
        f'<subject label="{subject_label}" frameRate="{frame_rate_hz:g}" '
        f'segmentCount="{len(tracks)}">',
        "<segments>",
    ]
    for number, track in enumerate(tracks, start=1):
        lines.append(f'<segment label="{track.label}" id="{number}">')
        lines.append("<points>")
        for label, offset in track.points_m.items():
            lines.append(f'<point label="{label}"><pos_b>{_numbers_text(offset)}</pos_b></point>')
        lines.append("</points>")
        lines.append("</segment>")
    lines.append("</segments>")
    lines.append(f'<frames segmentCount="{len(tracks)}">')
    identity = _numbers_text(np.tile([1.0, 0.0, 0.0, 0.0], len(tracks)))
    still = _numbers_text(positions[0])
    for index, kind in zip((-3, -2, -1), ("identity", "tpose", "tpose-isb"), strict=True):
        lines.append(f'<frame time="0" index="{index}" type="{kind}">')
        lines.append(f"<orientation>{identity}</orientation><position>{still}</position></frame>")
    for k in range(count):
        time_ms = round(1000.0 * k / frame_rate_hz)
        lines.append(f'<frame time="{time_ms}" index="{k}" type="normal">')
        lines.append(f"<orientation>{_numbers_text(orientations[k])}</orientation>")
        lines.append(f"<position>{_numbers_text(positions[k])}</position>")
        lines.append("</frame>")
    lines.append("</frames>")
    lines.append("</subject>")
    lines.append("</mvnx>")
    write_atomic(path, "\n".join(lines) + "\n")

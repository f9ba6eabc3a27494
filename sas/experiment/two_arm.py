"""What a trial keeps of its two-arm behaviours, and the figures of an experiment over them.

Each learned two-arm leaf the MuJoCo world played (a handover, a two-handed lift or carry:
:class:`~sas.execution.paired.PairedMotion`) is kept as a :class:`TwoArmRecord`: its task, when
it ran, how it ended, and how far the two hands drifted from the relative pose they were
coupled at while one followed the other. :func:`two_arm_lines` sums them up per verb over the
trials of an experiment (``sas experiment table`` prints them under the table): how many ran,
ran to their last phase, were stopped earlier by the executive (its subtask retires as soon as
its postcondition holds: a handover at the giver's release, before its taught retreat; or its
task was given up) or failed, the mean (min-max) duration of those that did not fail (start to
end: a handover's time), and the largest and mean coupling errors.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

#: The verb of a two-arm leaf's task: ``handover`` in ``subtask(both(left,right),handover,cup)``
#: (or in its learned segment ``segment(subtask(both(left,right),handover,cup),1)``).
_VERB = re.compile(r"both\([^)]*\),([a-z_]\w*)")


@dataclass(frozen=True)
class TwoArmRecord:
    """One two-arm behaviour as it ran: world times (s), status, coupling errors (largest and
    mean position m, largest angle rad, over ``coupled_samples`` control periods)."""

    task: str
    start_s: float
    end_s: float
    status: str
    coupled_samples: int = 0
    coupling_max_m: float = 0.0
    coupling_mean_m: float = 0.0
    coupling_max_rad: float = 0.0

    @property
    def verb(self) -> str:
        """The leaf's verb (``handover``), or its whole task if it has none."""
        found = _VERB.search(self.task)
        return found.group(1) if found else self.task

    def to_data(self) -> dict[str, Any]:
        """Plain data (JSON)."""
        return dict(vars(self))

    @classmethod
    def from_data(cls, data: dict[str, Any]) -> TwoArmRecord:
        """Inverse of :meth:`to_data`."""
        return cls(
            str(data["task"]),
            float(data["start_s"]),
            float(data["end_s"]),
            str(data["status"]),
            int(data["coupled_samples"]),
            float(data["coupling_max_m"]),
            float(data["coupling_mean_m"]),
            float(data["coupling_max_rad"]),
        )


def records_of(world: object) -> tuple[TwoArmRecord, ...]:
    """The two-arm behaviours ``world`` played (a MuJoCo world's ``two_arm_motions``; none for
    another world), those still running ending now."""
    motions = getattr(world, "two_arm_motions", ())
    now = float(world.time_s()) if motions else 0.0  # type: ignore[attr-defined]
    found = []
    for motion in motions:
        started = motion.started_s
        if started is None:
            continue
        coupling = motion.coupling
        found.append(
            TwoArmRecord(
                motion.spec.task,
                float(started),
                float(motion.ended_s if motion.ended_s is not None else now),
                motion.status.value,
                coupling.samples,
                coupling.max_m,
                coupling.mean_m,
                coupling.max_rad,
            )
        )
    return tuple(found)


def two_arm_lines(runs: Iterable[Sequence[TwoArmRecord]]) -> list[str]:
    """One line per two-arm verb over the trials' records ``runs`` (empty: no two-arm leaf)."""
    by_verb: dict[str, list[TwoArmRecord]] = {}
    for records in runs:
        for record in records:
            by_verb.setdefault(record.verb, []).append(record)
    lines = []
    for verb, records in sorted(by_verb.items()):
        done = [r for r in records if r.status != "failure"]
        stopped = sum(r.status == "idle" for r in records)
        line = (
            f"two-arm {verb}: {len(records)} ran; {len(done) - stopped} to their last phase, "
            f"{stopped} stopped earlier by the executive, {len(records) - len(done)} failed"
        )
        if done:
            times = [r.end_s - r.start_s for r in done]
            line += f"; {sum(times) / len(times):.2f} s ({min(times):.2f}-{max(times):.2f}) each"
        coupled = [r for r in records if r.coupled_samples]
        if coupled:
            samples = sum(r.coupled_samples for r in coupled)
            mean_m = sum(r.coupling_mean_m * r.coupled_samples for r in coupled) / samples
            line += (
                f"; hands' relative-pose error while coupled: max "
                f"{max(r.coupling_max_m for r in coupled) * 1000:.1f} mm, "
                f"{math.degrees(max(r.coupling_max_rad for r in coupled)):.2f} deg, "
                f"mean {mean_m * 1000:.2f} mm"
            )
        lines.append(line)
    return lines

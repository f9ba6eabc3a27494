"""Streaming a run's trace to disk, one JSON line per cycle, appearing atomically at the end.

Lines go to a temporary file next to the target as they come (a long MuJoCo run is never held
in memory); :meth:`TraceWriter.close` fsyncs it and renames it over the target, so a reader
never sees half a trace (:mod:`sas.io.atomic`). A run interrupted by the user (Ctrl-C, SIGTERM)
keeps its trace up to the last complete cycle, ended by a line of status ``interrupted``: a long
MuJoCo run's trace is worth keeping, and it replays like any other.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from types import TracebackType
from typing import IO, Any, cast

from sas.executive.executive import Executive
from sas.executive.report import CycleReport
from sas.executive.run import RunResult
from sas.io.atomic import AtomicFile
from sas.language.ast import ArmsDecl, ObjectsDecl, Statement
from sas.language.printer import statement_str
from sas.ltm import LTM, term_str
from sas.scene import Scene, scene_to_data
from sas.trace.format import TRACE_VERSION, cycle_line


def ltm_text(ltm: LTM) -> str:
    """The LTM's declarations, schemata and primitives in canonical form, in file order."""
    statements: list[Statement] = [ArmsDecl(ltm.arms), ObjectsDecl(ltm.objects)]
    statements += [*ltm.schemas, *ltm.primitives]
    return "\n".join(statement_str(s) for s in statements) + "\n"


def trace_header(
    executive: Executive,
    world: str,
    seed: int,
    scene: Scene | None = None,
    scene_file: str | None = None,
    ltm_files: tuple[str, ...] = (),
) -> dict[str, Any]:
    """The header line of a trace of ``executive``'s run (call it before the first cycle)."""
    config = executive.config.to_data()
    config["arms"] = list(executive.arms)
    return {
        "type": "header",
        "version": TRACE_VERSION,
        "world": world,
        "task": term_str(executive.task),
        "seed": seed,
        "scene_file": scene_file,
        "scene": None if scene is None else scene_to_data(scene),
        "ltm_files": list(ltm_files),
        "ltm_text": ltm_text(executive.ltm),
        "world_arms": list(executive.world.arms),
        "config": config,
    }


class TraceWriter:
    """Writes a header, then :meth:`write` per cycle, then :meth:`close` with the run's result.

    Use it as a context manager; if the block raises, the partial trace is discarded and an
    existing file at ``path`` is left untouched, except on an interrupt (``KeyboardInterrupt``):
    then the cycles written so far are kept (:attr:`kept_cycles`).
    """

    def __init__(self, path: str | os.PathLike[str], header: dict[str, Any]) -> None:
        self.path = Path(path)
        self._file = AtomicFile(self.path, "w")
        self._handle = cast(IO[str], self._file.handle)
        self._cycles = 0
        self._time_s = 0.0
        #: Cycles kept when an interrupt ended the run (None: not interrupted).
        self.kept_cycles: int | None = None
        self._line(header)

    def write(self, report: CycleReport) -> None:
        """Append the line of one cycle."""
        self._line(cycle_line(report))
        self._cycles += 1
        self._time_s = report.time_s

    def close(self, result: RunResult | None = None) -> None:
        """Write the end line (if ``result``) and make the trace appear at its path."""
        if self._file.closed:
            return
        if result is not None:
            self._line(
                {
                    "type": "end",
                    "status": result.status.value,
                    "cycles": result.cycles,
                    "time_s": result.time_s,
                    "reason": result.reason,
                }
            )
        self._file.commit()

    def discard(self, error: BaseException) -> None:
        """Abandon the trace: the temporary file is removed, the target left as it was."""
        self._file.discard(error)

    def __enter__(self) -> TraceWriter:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        if error is None:
            self.close()
        elif isinstance(error, KeyboardInterrupt) and not self._file.closed:
            self.kept_cycles = self._cycles
            self._line(
                {
                    "type": "end",
                    "status": "interrupted",
                    "cycles": self._cycles,
                    "time_s": self._time_s,
                    "reason": "interrupted",
                }
            )
            self._file.commit()
        else:
            self.discard(error)

    def _line(self, data: dict[str, Any]) -> None:
        text = json.dumps(data, separators=(",", ":"), allow_nan=False) + "\n"
        self._handle.write(text)

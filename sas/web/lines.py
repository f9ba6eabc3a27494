"""A run's cycle lines kept on disk, with what the page reads of every cycle kept in memory.

A live run makes a trace line per cycle; the page needs every one of them to rebuild any cycle
so far, but a long run on a large WM makes tens of kilobytes of them a cycle. So each line is
written (:mod:`marshal`: the lines are plain data, and this is several times quicker than JSON)
to an anonymous temporary file as it comes, and read back when a cycle is replayed: memory
holds 24 bytes a cycle (where its line is, its time) plus the decisions, which the page lists
anyway. Keeping the lines out of the heap also keeps them out of the garbage collector's walks,
which made a run holding them in memory several times slower. A live run's moved positions
are kept as one array of floats (:meth:`CycleLines.add_report`), not a list per name: making
those lists took longer than a 10,000-node cycle itself.

The run's thread appends, the server's threads read; one lock keeps the file's position theirs.
:class:`Spill` is that file, also used by :class:`~sas.web.history.WMIndex` for each cycle's
changed rows.
"""

from __future__ import annotations

import marshal
import tempfile
import threading
from array import array
from collections.abc import Iterator, Sequence
from typing import Any, cast, overload

import numpy as np

from sas.executive.report import CycleReport
from sas.trace.format import cycle_line

Line = dict[str, Any]


class Spill:
    """Plain values (:mod:`marshal`-able) appended to an anonymous temporary file, read back by
    their number; memory keeps 16 bytes each. Thread-safe."""

    def __init__(self) -> None:
        # Open as long as its owner: an anonymous file, gone with the process.
        self._file = tempfile.TemporaryFile(prefix="sas-web-")  # noqa: SIM115
        self._lock = threading.Lock()
        self._starts = array("q")
        self._sizes = array("q")
        self._end = 0

    def append(self, value: Any) -> None:
        data = marshal.dumps(value)
        with self._lock:
            self._file.seek(self._end)
            self._file.write(data)
            self._starts.append(self._end)
            self._sizes.append(len(data))
            self._end += len(data)

    @property
    def size(self) -> int:
        """Bytes written so far."""
        return self._end

    def __len__(self) -> int:
        return len(self._starts)

    def __getitem__(self, index: int) -> Any:
        with self._lock:
            self._file.seek(self._starts[index])
            data = self._file.read(self._sizes[index])
        return marshal.loads(data)


class CycleLines(Sequence[Line]):
    """Cycle lines 0, 1, ... in order; ``lines[k]`` reads line ``k`` back from disk."""

    def __init__(self) -> None:
        self._spill = Spill()
        #: World time of each cycle, s.
        self.times = array("d")
        #: (cycle, t, decisions) of every cycle that has decisions, in order.
        self.decisions: list[tuple[int, float, list[dict[str, Any]]]] = []
        self._last: Line | None = None

    def append(self, line: Line) -> None:
        """Keep ``line``, the next cycle's."""
        self._keep(line, (line, (), b""))

    def add_report(self, report: CycleReport) -> None:
        """Keep the line of the cycle ``report`` tells of."""
        line = cycle_line(report, moved=False)
        positions = report.inputs.positions_m
        names = tuple(sorted(positions))
        packed = np.array([positions[name] for name in names], dtype=float)
        if names and packed.shape != (len(names), 3):  # not all (x, y, z): as a trace has them
            line, names, packed = cycle_line(report), (), np.zeros(0)
        self._keep(line, (line, names, packed.tobytes()))

    def _keep(self, line: Line, kept: tuple[Line, tuple[str, ...], bytes]) -> None:
        self._spill.append(kept)
        if line.get("decisions"):
            self.decisions.append((len(self.times), float(line["t"]), line["decisions"]))
        self._last = line
        self.times.append(float(line["t"]))

    @property
    def bytes_on_disk(self) -> int:
        """The size of the lines' file."""
        return self._spill.size

    @property
    def last(self) -> Line | None:
        """The latest line (kept in memory; a live run's without its moved positions)."""
        return self._last

    def __len__(self) -> int:
        return len(self.times)

    @overload
    def __getitem__(self, index: int) -> Line: ...

    @overload
    def __getitem__(self, index: slice) -> list[Line]: ...

    def __getitem__(self, index: int | slice) -> Line | list[Line]:
        if isinstance(index, slice):
            return [self[k] for k in range(*index.indices(len(self)))]
        count = len(self)
        if index < 0:
            index += count
        if not 0 <= index < count:
            raise IndexError(f"no cycle line {index} (there are {count})")
        line, names, packed = self._spill[index]
        if names:
            rows = np.frombuffer(packed, dtype=float).reshape(-1, 3).tolist()
            line["moved"] = dict(zip(names, rows, strict=True))
        return cast(Line, line)

    def __iter__(self) -> Iterator[Line]:
        for index in range(len(self)):
            yield self[index]

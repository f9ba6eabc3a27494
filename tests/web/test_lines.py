"""A session's cycle lines live on disk: memory stays small, and every cycle reads back."""

from __future__ import annotations

import random
import tracemalloc
from pathlib import Path
from typing import Any

from sas.trace import load_trace
from sas.web.lines import CycleLines
from sas.web.rows import row_of_info


def big_line(cycle: int, rng: random.Random) -> dict[str, Any]:
    """A line like a large WM's: 300 moved hands."""
    moved = {f"hand{i}": [rng.random(), rng.random(), rng.random()] for i in range(300)}
    line: dict[str, Any] = {"type": "cycle", "cycle": cycle, "t": cycle * 0.01, "moved": moved}
    if cycle % 100 == 0:
        line["decisions"] = [{"arm": "left", "node": 3, "outcome": "won", "reason": "r"}]
    line["outcome"] = "running"
    return line


def test_memory_stays_bounded_and_every_line_reads_back() -> None:
    lines = CycleLines()
    rng = random.Random(5)
    lines.append(big_line(0, rng))
    tracemalloc.start()
    before = tracemalloc.get_traced_memory()[0]
    for cycle in range(1, 2000):
        lines.append(big_line(cycle, rng))
    grown = tracemalloc.get_traced_memory()[0] - before
    tracemalloc.stop()
    assert lines.bytes_on_disk > 2000 * 300 * 24  # the positions went to disk ...
    assert grown < 2000 * 100  # ... and memory holds under 100 bytes a cycle
    rng = random.Random(5)  # the same lines again, to compare
    written = [big_line(cycle, rng) for cycle in range(2000)]
    assert len(lines) == 2000
    for cycle in (0, 1, 777, 1999):
        assert lines[cycle] == written[cycle]
    assert lines[-1] == written[-1] and list(lines) == written
    assert [cycle for cycle, _, _ in lines.decisions] == list(range(0, 2000, 100))
    assert lines.times[777] == written[777]["t"]


def test_a_live_run_scrubs_back_to_its_first_cycles(pizza_trace: Path) -> None:
    """A live session (lines from the reports, positions packed) rebuilds its early cycles
    as replaying the recorded trace of the same run does."""
    from sas.executive import Executive, run_until_done
    from sas.ltm import load_ltm
    from sas.scene import load_scene
    from sas.trace import trace_header
    from sas.web.session import LiveFeed, Session
    from sas.world.symbolic import SymbolicWorld
    from tests.web.conftest import PIZZA, ROOT

    scene = load_scene(ROOT / "ltm" / "pizza.scene.toml")
    executive = Executive(load_ltm(PIZZA), SymbolicWorld(scene, 2))
    session = Session(trace_header(executive, "symbolic", 2, scene), "live", live=True)
    result = run_until_done(executive, on_report=LiveFeed(session, executive))
    trace = load_trace(pizza_trace)  # the same run (seed 2), recorded by sas run
    recorded = list(trace.cycle_lines())
    assert len(session.lines) == result.cycles == len(recorded)
    assert list(session.lines) == recorded
    expected = [
        {info.id: row_of_info(info) for info in executive.wm.snapshot()}
        for _, executive in trace.replay()
    ]
    session.index.advance(result.cycles - 1)  # replayed to the end first, then back
    for cycle in (0, 1, 2, result.cycles // 2):
        assert session.index.rows_at(cycle) == expected[cycle]

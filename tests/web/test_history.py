"""The page's rows and its per-cycle index agree with the WM's snapshots and with replay."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from sas.cli.replay import node_label
from sas.trace import load_trace
from sas.trace.reader import read_header
from sas.web import history
from sas.web.rows import row_label, row_of_info, wm_rows
from sas.web.session import trace_session
from sas.web.views import Viewer


def test_rows_equal_the_snapshot_at_every_cycle(pizza_trace: Path) -> None:
    for _, executive in load_trace(pizza_trace).replay():
        snapshot = executive.wm.snapshot()
        assert wm_rows(executive.wm) == {info.id: row_of_info(info) for info in snapshot}


def test_page_lines_are_sas_replays(pizza_trace: Path) -> None:
    for _, executive in load_trace(pizza_trace).replay():
        rows = wm_rows(executive.wm)
        for info in executive.wm.snapshot():
            assert row_label(info.id, rows[info.id]) == node_label(info)


def test_index_gives_every_cycle_in_any_order(pizza_trace: Path) -> None:
    trace = load_trace(pizza_trace)
    expected = [
        {info.id: row_of_info(info) for info in executive.wm.snapshot()}
        for _, executive in trace.replay()
    ]
    session = trace_session(pizza_trace)
    for cycle in [*reversed(range(len(expected))), 3, 0, len(expected) - 1]:
        assert session.index.rows_at(cycle) == expected[cycle]


def test_checkpoints_and_changes_rebuild_every_cycle(
    pizza_trace: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """With a checkpoint every 3 cycles, the pizza's cycles come from several checkpoints."""
    monkeypatch.setattr(history, "CHECKPOINT_EVERY", 3)
    expected = [
        {info.id: row_of_info(info) for info in executive.wm.snapshot()}
        for _, executive in load_trace(pizza_trace).replay()
    ]
    header = read_header(pizza_trace)
    lines = [json.loads(t) for t in pizza_trace.read_text().splitlines()[1:-1]]
    index = history.WMIndex(header, lines, "pizza")
    index.advance(len(lines) - 1)
    for cycle in [5, 0, 11, 2, 9, 3, 12, 1]:
        assert index.rows_at(cycle) == expected[cycle]


def test_a_viewer_is_sent_changes_only(pizza_trace: Path) -> None:
    session = trace_session(pizza_trace)
    viewer = Viewer(session)
    first = viewer.wm(2, 0.0, session.index.rows_at(2))
    again = viewer.wm(2, 0.0, session.index.rows_at(2))
    step = viewer.wm(3, 0.0, session.index.rows_at(3))
    assert len(first["changed"]) == len(session.index.rows_at(2))
    assert again["changed"] == {} and again["removed"] == []
    rows_2, rows_3 = session.index.rows_at(2), session.index.rows_at(3)
    assert set(step["changed"]) == {str(i) for i, r in rows_3.items() if rows_2.get(i) != r}
    assert set(step["removed"]) == set(rows_2) - set(rows_3)


def test_history_of_a_node_follows_its_life(pizza_trace: Path) -> None:
    session = trace_session(pizza_trace)
    node = session.index.history(10)
    texts = [text for _, _, text in node.events]
    assert texts[0].startswith("allocated")
    assert any("won" in text for text in texts)
    assert texts[-1].startswith("retired")
    assert node.emphasis and all(e > 0 for _, _, e in node.emphasis)


def test_a_served_trace_is_replayed_before_a_page_asks(pizza_trace: Path) -> None:
    import time

    from sas.web.server import WebServer

    session = trace_session(pizza_trace)
    with WebServer(session, port=0, log=lambda _: None):
        deadline = time.monotonic() + 20
        while session.index.indexed < len(session.lines) and time.monotonic() < deadline:
            time.sleep(0.05)
    assert session.index.indexed == len(session.lines)


def test_a_live_wm_is_sampled_only_while_a_page_watches(pizza_trace: Path) -> None:
    from sas.executive import Executive, run_until_done
    from sas.ltm import load_ltm
    from sas.trace import trace_header
    from sas.web.session import LiveFeed, Session
    from sas.world.scene import load_scene
    from sas.world.symbolic import SymbolicWorld
    from tests.web.conftest import PIZZA, ROOT

    scene = load_scene(ROOT / "ltm" / "pizza.scene.toml")
    samples = []
    for watching in (0, 1):
        executive = Executive(load_ltm(PIZZA), SymbolicWorld(scene, 2))
        session = Session(trace_header(executive, "symbolic", 2, scene), "live", live=True)
        session.watching = watching
        lines = session.lines  # a clock a second ahead at every cycle (a cycle line each)
        feed = LiveFeed(session, executive, clock=lambda lines=lines: float(len(lines)))
        result = run_until_done(executive, on_report=feed)
        assert len(session.lines) == result.cycles
        assert session.live_rows is not None and session.live_rows.cycle == result.cycles - 1
        samples.append(feed.samples)
    assert samples[0] == 1  # the last cycle only
    assert samples[1] == result.cycles  # a second between cycles: every one is sampled

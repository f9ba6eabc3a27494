"""The page's rows and its per-cycle index agree with the WM's snapshots and with replay."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from sas.cli.replay import node_label
from sas.trace import load_trace
from sas.trace.reader import read_header
from sas.web import history
from sas.web.lines import CycleLines
from sas.web.rows import row_of_info, wm_rows
from sas.web.sample import page_label, sample_of_rows, sample_wm
from sas.web.session import trace_session
from sas.web.views import Viewer


def test_rows_equal_the_snapshot_at_every_cycle(pizza_trace: Path) -> None:
    for _, executive in load_trace(pizza_trace).replay():
        snapshot = executive.wm.snapshot()
        assert wm_rows(executive.wm) == {info.id: row_of_info(info) for info in snapshot}


def test_page_lines_are_sas_replays(pizza_trace: Path) -> None:
    """What the page is sent of each node (live or replayed) writes ``sas replay``'s line."""
    session = trace_session(pizza_trace)
    for _, executive in load_trace(pizza_trace).replay():
        expected = {info.id: node_label(info) for info in executive.wm.snapshot()}
        for sample in (sample_wm(executive.wm), sample_of_rows(wm_rows(executive.wm))):
            assert page_lines(Viewer(session).wm(0, 0.0, sample)) == expected


def page_lines(message: dict[str, Any]) -> dict[int, str]:
    """The lines a page writes from one whole ``wm`` message, as the page receives it."""
    received = json.loads(json.dumps(message))
    numbers = received["thousandths"]
    values = {
        node: tuple(numbers[3 * i : 3 * i + 3]) for i, node in enumerate(received["behaviours"])
    }
    return {
        int(key): page_label(int(key), tuple(shape), values.get(int(key)))  # type: ignore[arg-type]
        for key, shape in received["shapes"].items()
    }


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
    lines = CycleLines()
    for text in pizza_trace.read_text().splitlines()[1:-1]:
        lines.append(json.loads(text))
    index = history.WMIndex(header, lines, "pizza")
    index.advance(len(lines) - 1)
    for cycle in [5, 0, 11, 2, 9, 3, 12, 1]:
        assert index.rows_at(cycle) == expected[cycle]


def test_a_viewer_is_sent_changes_only(pizza_trace: Path) -> None:
    session = trace_session(pizza_trace)
    viewer = Viewer(session)
    rows_2, rows_3 = session.index.rows_at(2), session.index.rows_at(3)
    first = viewer.wm(2, 0.0, sample_of_rows(rows_2))
    again = viewer.wm(2, 0.0, sample_of_rows(rows_2))
    step = viewer.wm(3, 0.0, sample_of_rows(rows_3))
    assert len(first["shapes"]) == len(rows_2)
    assert first["behaviours"] == sorted(i for i, r in rows_2.items() if r[9] is not None)
    assert len(first["thousandths"]) == 3 * len(first["behaviours"])
    assert again["shapes"] == {} and again["removed"] == [] and again["behaviours"] == []
    before, after = page_lines(first), page_lines(viewer_of(session, rows_3))
    changed = {str(i) for i, line in after.items() if before.get(i) != line}
    sent = set(step["shapes"]) | {str(i) for i in step["behaviours"]}
    assert sent == changed
    assert set(step["removed"]) == set(rows_2) - set(rows_3)


def test_values_are_sent_when_their_printed_digits_change() -> None:
    """σ, λ, e go out only when the thousandths ``sas replay`` prints change; near a tie they
    round as Python does, and -0.0 keeps its sign."""
    import numpy as np

    from sas.web.sample import SentWM, WMSample, thousandths

    values = np.array([0.1234, 0.0625, 2.0005, -0.0001, 0.9999, 1.0, 0.0015, 12.3455])
    expected = [float(f"{v:.3f}".replace(".", "")) for v in values]  # "-0.000" -> -0.0
    got = thousandths(values).tolist()
    assert got == expected
    assert [np.signbit(k) for k in got] == [np.signbit(k) for k in expected]
    sent = SentWM()

    def sample(*values: tuple[float, float, float]) -> WMSample:
        """Behaviours 1, 2, ... with σ, λ, e ``values``."""
        return sample_of_rows(
            {
                node: (None, "behaviour", "t", "enabled", True, False, 1.0, *v, (), "", "left")
                for node, v in enumerate(values, start=1)
            }
        )

    first = sent.update(sample((0.5, 1.0, 0.25), (0.1, 2.0, 0.5)))
    assert first.behaviours == [1, 2] and first.thousandths == [500, 1000, 250, 100, 2000, 500]
    unseen = sent.update(sample((0.5001, 1.0003, 0.2504), (0.1, 2.0, 0.5)))
    assert unseen.behaviours == [] and unseen.shapes == {}
    seen = sent.update(sample((0.5001, 1.0003, 0.2506), (0.1, 2.0, 0.5)))
    assert seen.behaviours == [1] and seen.thousandths == [500, 1000, 251]
    fewer = sent.update(sample((0.5001, 1.0003, 0.2506)))
    assert fewer.removed == [2] and fewer.behaviours == []


def viewer_of(session: Any, rows: Any) -> dict[str, Any]:
    """A whole ``wm`` message of ``rows`` (a new page's)."""
    return Viewer(session).wm(0, 0.0, sample_of_rows(rows))


def test_history_of_a_node_follows_its_life(pizza_trace: Path) -> None:
    session = trace_session(pizza_trace)
    node = session.index.history(13)  # the right take of the tomato, winner at cycle 2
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
    from sas.scene import load_scene
    from sas.trace import trace_header
    from sas.web.session import LiveFeed, Session
    from sas.world.symbolic import SymbolicWorld
    from tests.web.conftest import PIZZA, ROOT

    scene = load_scene(ROOT / "ltm" / "pizza.scene.toml")
    samples = []
    for watching, taken in ((0, False), (1, False), (1, True)):
        executive = Executive(load_ltm(PIZZA), SymbolicWorld(scene, 2))
        session = Session(trace_header(executive, "symbolic", 2, scene), "live", live=True)
        session.watching = watching
        lines = session.lines  # a clock a second ahead at every cycle (a cycle line each)
        feed = LiveFeed(session, executive, clock=lambda lines=lines: float(len(lines)))
        viewer = Viewer(session)

        def observe(report: Any, feed: Any = feed, viewer: Any = viewer, taken: bool = taken):
            feed(report)
            if taken:  # a page is sent each sample
                viewer.catch_up()

        result = run_until_done(executive, on_report=observe)
        assert len(session.lines) == result.cycles
        live = session.live_sample
        assert live is not None and live.cycle == result.cycles - 1
        samples.append(feed.samples)
    assert samples[0] == 1  # no page: the last cycle only
    assert samples[1] == 2  # a page that is sent nothing: the first and the last
    assert samples[2] == result.cycles  # a second between cycles, each sent: every one

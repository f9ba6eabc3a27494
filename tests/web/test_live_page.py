"""Attaching the page to a live run, in a real browser, and seeing it finish."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from sas.cli.replay import node_label
from sas.trace.replay import Replayer
from sas.web.server import WebServer
from tests.web.conftest import PIZZA
from tests.web.pages import labels_on, wait_for_cycle
from tests.web.runs import interrupted, sas_process, slow_pizza


def test_page_follows_a_live_run_until_it_is_done(page: Any) -> None:
    session, run = slow_pizza()
    with WebServer(session, port=0, log=lambda _: None) as server:
        page.goto(server.url)
        page.wait_for_selector('#status[data-state="running"]')
        run.start()
        page.wait_for_function(
            "() => /running · cycle [1-9]/.test(document.getElementById('status').textContent)"
        )
        assert page.is_visible("#follow")
        page.wait_for_selector('#status[data-state="done"]')
        run.join(timeout=30)
        last = session.lines[-1]["cycle"]
        wait_for_cycle(page, last)
        assert labels_on(page) == replayed_labels(session)
        page.locator("#cycle").fill("2")  # the cycles so far replay too
        wait_for_cycle(page, 2)
        assert page.locator("#gantt rect.bar").count() > 0


def replayed_labels(session: Any) -> list[str]:
    """``sas replay``'s node lines for the last cycle of the session's lines."""
    replayer = Replayer(session.header, "check")
    for line in session.lines:
        replayer.step(line)
    return sorted(node_label(info) for info in replayer.executive.wm.snapshot())


def test_sas_run_serve_attaches_a_page_and_stops_on_ctrl_c(page: Any, tmp_path: Path) -> None:
    trace = tmp_path / "run.jsonl"
    arguments = ["run", str(PIZZA), "--seed", "2", "--quiet", "--serve", "--port", "0"]
    with sas_process([*arguments, "--trace", str(trace)]) as (process, url):
        assert url.startswith("http://127.0.0.1:")
        page.goto(url)
        page.wait_for_selector('#status[data-state="done"]')
        last = len(trace.read_text().splitlines()) - 3  # header, cycles, end
        wait_for_cycle(page, last)
        page.click("#first")
        wait_for_cycle(page, 0)
        status, out, err = interrupted(process)
    assert status == 0, err
    assert "Traceback" not in err
    assert "the page stays at" in out

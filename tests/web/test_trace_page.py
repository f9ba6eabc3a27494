"""The page of a recorded pizza trace, in a real browser: names, decisions, exact replay."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from sas.viz.run_timeline import read_timeline
from sas.web.server import WebServer
from sas.web.session import trace_session
from tests.web.pages import labels_on, replay_labels, trace_lines, wait_for_cycle


def first_contention(trace: Path) -> tuple[int, dict[str, Any]]:
    """The first cycle in which one behaviour won an object over another, and that decision."""
    for line in trace_lines(trace):
        for decision in line.get("decisions", ()):
            if decision["outcome"] == "won" and decision["rival"] is not None:
                return line["cycle"], decision
    raise AssertionError("the pizza has a contention")


def test_page_shows_names_a_decision_and_the_scrubbed_cycle(page: Any, pizza_trace: Path) -> None:
    logs: list[str] = []
    cycle, decision = first_contention(pizza_trace)
    with WebServer(trace_session(pizza_trace), port=0, log=logs.append) as server:
        page.goto(server.url)
        page.wait_for_selector('#status[data-state="done"]')
        wait_for_cycle(page, 0)
        tree = page.text_content("#wm")
        assert "#1 pizza" in tree and "add(A_" in tree
        assert decision["reason"] in page.text_content("#decisions")
        page.locator("#cycle").fill(str(cycle + 1))
        wait_for_cycle(page, cycle + 1)
        assert labels_on(page) == replay_labels(pizza_trace, cycle + 1)
    assert not any("Traceback" in line for line in logs)


def test_stepping_rebuilds_the_wm_that_sas_replay_gives(page: Any, pizza_trace: Path) -> None:
    cycle, decision = first_contention(pizza_trace)
    with WebServer(trace_session(pizza_trace), port=0, log=lambda _: None) as server:
        page.goto(server.url)
        wait_for_cycle(page, 0)
        page.locator("#cycle").fill(str(cycle))
        wait_for_cycle(page, cycle)
        before = labels_on(page)
        assert before == replay_labels(pizza_trace, cycle)
        mark = page.text_content(f'#wm .node[data-id="{decision["node"]}"] .mark')
        assert mark == "won"
        page.click("#next")
        wait_for_cycle(page, cycle + 1)
        after = labels_on(page)
        assert after == replay_labels(pizza_trace, cycle + 1)
        assert after != before
        page.click("#back")
        wait_for_cycle(page, cycle)
        assert labels_on(page) == before


def test_decision_log_filters_by_arm_and_node(page: Any, pizza_trace: Path) -> None:
    decisions = [d for line in trace_lines(pizza_trace) for d in line.get("decisions", ())]
    with WebServer(trace_session(pizza_trace), port=0, log=lambda _: None) as server:
        page.goto(server.url)
        wait_for_cycle(page, 0)
        rows = page.locator("#decisions tbody tr")
        assert rows.count() == len(decisions)
        page.select_option("#filter-arm", "right")
        assert rows.count() == sum(d["arm"] == "right" for d in decisions)
        page.select_option("#filter-arm", "")
        node = decisions[0]["node"]
        page.fill("#filter-node", f"#{node}")
        assert rows.count() == sum(d["node"] == node for d in decisions)


def test_a_nodes_history_lists_its_decisions_and_retirement(page: Any, pizza_trace: Path) -> None:
    _, decision = first_contention(pizza_trace)
    node = decision["node"]
    with WebServer(trace_session(pizza_trace), port=0, log=lambda _: None) as server:
        page.goto(server.url)
        wait_for_cycle(page, 0)
        page.locator("#cycle").fill(str(first_contention(pizza_trace)[0]))
        page.click(f'#wm .node[data-id="{node}"] .title')
        page.wait_for_selector("#history-events li")
        events = page.text_content("#history-events")
        assert decision["reason"] in events
        assert "running" in events and "retired" in events
        assert page.locator("#history-plot path").count() == 1  # its e over time
        timeline = read_timeline(pizza_trace)
        assert page.locator("#gantt rect.bar").count() == len(timeline.bars)
        assert page.locator("#gantt rect.wait").count() == len(timeline.waits) > 0

"""DOT text of a real WM: every node's label, state colour, and contention marks."""

from __future__ import annotations

import re

from sas.viz.node_text import MARK_COLOURS, STATE_COLOURS
from sas.viz.trace_frames import TraceFrame
from sas.viz.wm_dot import dot_string, wm_dot
from sas.wm.node import NodeKind


def node_statements(dot: str) -> dict[int, str]:
    return {int(m.group(1)): m.group(2) for m in re.finditer(r"^  n(\d+) \[(.*)\];$", dot, re.M)}


def test_every_node_with_its_facts(contended: TraceFrame) -> None:
    frame = contended
    dot = wm_dot(frame.snapshot, frame.marks, "pizza")
    assert dot.startswith("digraph wm {") and dot.rstrip().endswith("}")
    statements = node_statements(dot)
    assert set(statements) == {info.id for info in frame.snapshot}
    for info in frame.snapshot:
        text = statements[info.id]
        assert f"#{info.id} {info.task}" in text
        assert info.state.value in text
        assert STATE_COLOURS[info.state] in text
        if info.kind is not NodeKind.ROOT:
            rel = "T" if info.releaser_holds else "F"
            post = "T" if info.postcondition_holds else "F"
            assert f"rel {rel}  post {post}" in text
            assert f"μ={info.magnitude:.3g}" in text
        if info.emphasis is not None:
            assert f"e={info.emphasis:.2f}" in text and f"λ={info.period_s:.2f}s" in text
        for resource in info.held:
            assert resource in text
    for node_id in frame.marks.winners:
        assert MARK_COLOURS["won"] in statements[node_id] and "penwidth=3" in statements[node_id]
    for node_id in frame.marks.losers:
        assert "dashed" in statements[node_id] and "waits" in statements[node_id]
    edges = set(re.findall(r"^  n(\d+) -> n(\d+);$", dot, re.M))
    expected = {(str(i.parent), str(i.id)) for i in frame.snapshot if i.parent is not None}
    assert edges == expected


def test_held_resources_show_on_running_behaviours(pizza_frames: list[TraceFrame]) -> None:
    frame = pizza_frames[0]
    holders = [info for info in frame.snapshot if info.held]
    assert holders, "someone runs in cycle 0"
    statements = node_statements(wm_dot(frame.snapshot))
    for info in holders:
        assert "holds " + ", ".join(info.held) in statements[info.id]


def test_strings_are_escaped() -> None:
    assert dot_string('say "hi"\\now\nnext') == '"say \\"hi\\"\\\\now\\nnext"'


def test_losers_say_what_they_wait_for(contended: TraceFrame) -> None:
    statements = node_statements(wm_dot(contended.snapshot, contended.marks))
    for decision in contended.decisions:
        if not decision.won and decision.resource is not None:
            assert f"waits for {decision.resource}" in statements[decision.node_id]

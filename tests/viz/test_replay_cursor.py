"""Moving through a replayed trace: any cycle in any order equals the straight replay."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.errors import InputError
from sas.trace import load_trace
from sas.viz.replay_cursor import TraceCursor
from sas.viz.trace_frames import TraceFrame
from sas.wm.node import NodeState


@settings(max_examples=30)
@given(order=st.lists(st.integers(0, 40), min_size=1, max_size=8))
def test_any_order_of_visits(
    order: list[int], pizza_trace: Path, pizza_frames: list[TraceFrame]
) -> None:
    cursor = TraceCursor(load_trace(pizza_trace), cache_size=2)
    last = pizza_frames[-1].cycle
    assert cursor.last_cycle == last
    for cycle in order:
        if cycle > last:
            with pytest.raises(InputError, match=f"0..{last}"):
                cursor.frame(cycle)
        else:
            assert cursor.frame(cycle).snapshot == pizza_frames[cycle].snapshot


def test_history_of_a_behaviour(pizza_trace: Path, pizza_frames: list[TraceFrame]) -> None:
    cursor = TraceCursor(load_trace(pizza_trace))
    spec = pizza_frames[0].report.started[0]
    entries = cursor.history(cursor.find(spec.task, 0))
    assert entries[0].cycle == 0 and entries[0].events[0].startswith("allocated")
    assert any(spec.task in event and " won " in event for event in entries[0].events)
    assert entries[-1].info is None and "retired" in entries[-1].events[0]
    states = [e.info.state for e in entries if e.info is not None]
    assert states[0] is NodeState.RUNNING
    assert cursor.find(f"#{spec.node_id}", 3) == spec.node_id


def test_unknown_nodes_and_cycles(pizza_trace: Path) -> None:
    cursor = TraceCursor(load_trace(pizza_trace))
    with pytest.raises(InputError, match="no node"):
        cursor.find("bake(cake)", 0)
    with pytest.raises(InputError, match="negative"):
        cursor.frame(-1)
    assert cursor.history(10_000) == []

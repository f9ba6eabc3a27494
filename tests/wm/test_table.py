"""The behaviour table's attention columns: deferred attention is worked out once, when read."""

from __future__ import annotations

import numpy as np

from sas.wm.table import Attention, BehaviourTable


class Work:
    """Attention of fixed values for ``end`` slots, counting its calls."""

    def __init__(self, end: int, value: float) -> None:
        self.end, self.value, self.calls = end, value, 0

    def __call__(self) -> Attention:
        self.calls += 1
        column = np.full(self.end, self.value)
        return column, column + 1.0, column + 2.0


def _table(slots: int) -> BehaviourTable:
    table = BehaviourTable(capacity=4)
    for node_id in range(slots):
        table.add(node_id + 1, 0, -1, 1.0)
    return table


def test_deferred_attention_is_worked_out_at_the_first_read_only() -> None:
    table = _table(3)
    work = Work(3, 0.25)
    table.defer_attention(3, work)
    assert work.calls == 0
    assert table.stimulus[:3].tolist() == [0.25] * 3
    assert table.period_s[:3].tolist() == [1.25] * 3
    assert table.emphasis[:3].tolist() == [2.25] * 3
    assert work.calls == 1


def test_a_later_deferral_replaces_an_unread_one() -> None:
    table = _table(2)
    first, second = Work(2, 0.5), Work(2, 0.75)
    table.defer_attention(2, first)
    table.defer_attention(2, second)
    assert table.emphasis[:2].tolist() == [2.75, 2.75]
    assert (first.calls, second.calls) == (0, 1)


def test_a_slot_handed_out_after_a_deferral_keeps_its_fresh_values() -> None:
    """The deferred values are those of the slots as they were; the new one starts at 1."""
    table = _table(2)
    work = Work(2, 0.5)
    table.defer_attention(2, work)
    for node_id in range(3, 8):  # past the capacity: the table grows
        table.add(node_id, 0, -1, 1.0)
    assert work.calls == 1
    assert table.stimulus[:7].tolist() == [0.5, 0.5, 1, 1, 1, 1, 1]
    assert table.emphasis[:7].tolist() == [2.5, 2.5, 1, 1, 1, 1, 1]

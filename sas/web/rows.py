"""A WM node as the page shows it: one row of plain values, cheap to compare and to send.

A row holds what :class:`~sas.wm.node.NodeInfo` holds that the page draws (parent, kind, task,
state, releaser and postcondition truth, μ, σ, λ, e, held resources, failure, arm).
:func:`wm_rows` reads them straight from the WM's records and behaviour table, several times
faster than :meth:`~sas.wm.tree.WorkingMemory.snapshot` (which also renders every node's
bindings), so that a 10,000-node WM can be sampled while it runs; it equals
:func:`row_of_info` over a snapshot.
"""

from __future__ import annotations

import math

from sas.wm.node import NodeInfo
from sas.wm.table import NONE
from sas.wm.tree import WorkingMemory

#: parent, kind, task, state, releaser, postcondition, μ, σ, λ, e, held, failure, arm.
Row = tuple[
    int | None,
    str,
    str,
    str,
    bool,
    bool,
    float,
    float | None,
    float | None,
    float | None,
    tuple[str, ...],
    str,
    str | None,
]

#: Names of a row's fields, in order (the page reads rows by these positions).
ROW_FIELDS = (
    "parent",
    "kind",
    "task",
    "state",
    "releaser",
    "postcondition",
    "magnitude",
    "stimulus",
    "period_s",
    "emphasis",
    "held",
    "failure",
    "arm",
)

Rows = dict[int, Row]


def row_of_info(info: NodeInfo) -> Row:
    """The row of a snapshot node."""
    return (
        info.parent,
        info.kind.value,
        info.task,
        info.state.value,
        info.releaser_holds,
        info.postcondition_holds,
        info.magnitude,
        info.stimulus,
        info.period_s,
        info.emphasis,
        info.held,
        info.failure,
        info.arm,
    )


def wm_rows(wm: WorkingMemory) -> Rows:
    """Every node's row, by node id."""
    table = wm.table
    magnitude = table.magnitude.tolist()
    stimulus = table.stimulus.tolist()
    period = table.period_s.tolist()
    emphasis = table.emphasis.tolist()
    rows: Rows = {}
    for node_id, r in wm.record_map.items():
        slot = r.slot
        concrete = slot != NONE
        held = tuple(str(x) for x in r.resources) if r.holding else ()
        rows[node_id] = (
            r.parent,
            r.kind.value,
            r.task,
            r.state.value,
            r.releaser_holds,
            r.postcondition_holds,
            magnitude[slot] if concrete else r.magnitude,
            stimulus[slot] if concrete else None,
            period[slot] if concrete else None,
            emphasis[slot] if concrete else None,
            held,
            r.failure,
            r.arm,
        )
    return rows


def json_row(row: Row) -> list[object]:
    """A row as JSON data: a list, non-finite floats as strings (JSON has none)."""
    return [
        value if not isinstance(value, float) or math.isfinite(value) else str(value)
        for value in row
    ]

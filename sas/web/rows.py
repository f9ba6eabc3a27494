"""A WM node as one row of plain values, cheap to compare: what the index keeps of a cycle.

A row holds what :class:`~sas.wm.node.NodeInfo` holds that the page draws (parent, kind, task,
state, releaser and postcondition truth, μ, σ, λ, e, held resources, failure, arm).
:func:`wm_rows` reads them straight from the WM's records and behaviour table, several times
faster than :meth:`~sas.wm.tree.WorkingMemory.snapshot` (which also renders every node's
bindings); it equals :func:`row_of_info` over a snapshot. The page is sent rows as
:mod:`sas.web.sample` shapes and numbers.
"""

from __future__ import annotations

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

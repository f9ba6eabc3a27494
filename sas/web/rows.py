"""A WM node as the page shows it: one row of plain values, cheap to compare and to send.

A row holds what :class:`~sas.wm.node.NodeInfo` holds that the page draws (parent, kind, task,
state, releaser and postcondition truth, μ, σ, λ, e, held resources, failure, arm).
:func:`wm_rows` reads them straight from the WM's records and behaviour table, several times
faster than :meth:`~sas.wm.tree.WorkingMemory.snapshot` (which also renders every node's
bindings), so that a 10,000-node WM can be sampled while it runs; it equals
:func:`row_of_info` over a snapshot.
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

#: What the page is sent of a node: parent, state, task and its line as ``sas replay`` prints
#: it. Values are sent as text the eye reads (μ to 3 digits, σ, λ, e to 3 decimals), so a
#: change too small to see is not sent.
PageRow = tuple[int | None, str, str, str]

#: Names of a page row's fields, in order.
PAGE_FIELDS = ("parent", "state", "task", "label")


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


def row_label(node_id: int, row: Row) -> str:
    """The node's line exactly as ``sas replay`` prints it (:func:`sas.cli.replay.node_label`)."""
    _, kind, task, state, releaser, postcondition, mu, sigma, period, emphasis = row[:10]
    parts = [f"#{node_id} {task}", f"[{state}]"]
    if kind == "alternatives":
        parts.append("alternatives")
    if kind != "alive":
        parts.append(f"rel={'T' if releaser else 'F'}")
        parts.append(f"post={'T' if postcondition else 'F'}")
        parts.append(f"μ={mu:.3g}")
    if emphasis is not None:
        parts.append(f"σ={sigma:.3f} λ={period:.3f}s e={emphasis:.3f}")
    if row[10]:
        parts.append("holds " + ", ".join(row[10]))
    if row[11]:
        parts.append(f"failed: {row[11]}")
    return "  ".join(parts)


def page_rows(rows: Rows) -> dict[int, PageRow]:
    """The page's rows of ``rows``."""
    return {node: (row[0], row[3], row[2], row_label(node, row)) for node, row in rows.items()}

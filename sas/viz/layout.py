"""A left-to-right tree layout of a WM snapshot, computed in Python (no graphviz needed).

Depth gives the column; leaves take consecutive rows in pre-order and each parent sits at the
mean row of its children, so subtrees never overlap and the picture reads like a file tree.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from sas.errors import InputError
from sas.wm.node import NodeInfo


@dataclass(frozen=True)
class Placed:
    """A node at column ``column`` (its depth) and row ``row`` (may be fractional)."""

    info: NodeInfo
    column: int
    row: float


@dataclass(frozen=True)
class TreeLayout:
    """Every node placed, with the edges (parent id, child id) and the grid's size."""

    nodes: tuple[Placed, ...]
    edges: tuple[tuple[int, int], ...]
    columns: int
    rows: int

    def by_id(self) -> dict[int, Placed]:
        return {placed.info.id: placed for placed in self.nodes}


def tree_layout(snapshot: Sequence[NodeInfo]) -> TreeLayout:
    """Lay out a WM snapshot (as from :meth:`WorkingMemory.snapshot`): one root, parents known."""
    infos = {info.id: info for info in snapshot}
    children: dict[int, list[int]] = {node_id: [] for node_id in infos}
    roots = []
    for info in snapshot:
        if info.parent is None or info.parent not in infos:
            roots.append(info.id)
        else:
            children[info.parent].append(info.id)
    if len(roots) != 1:
        raise InputError(f"a WM snapshot has one root, this one has {len(roots)}")
    columns: dict[int, int] = {}
    rows: dict[int, float] = {}
    next_row = 0
    # Iterative post-order: children placed before their parent.
    stack: list[tuple[int, int, bool]] = [(roots[0], 0, False)]
    while stack:
        node_id, depth, visited = stack.pop()
        if visited:
            kids = children[node_id]
            if kids:
                rows[node_id] = sum(rows[k] for k in kids) / len(kids)
            else:
                rows[node_id] = float(next_row)
                next_row += 1
            continue
        columns[node_id] = depth
        stack.append((node_id, depth, True))
        for kid in reversed(sorted(children[node_id])):
            stack.append((kid, depth + 1, False))
    placed = tuple(Placed(infos[i], columns[i], rows[i]) for i in sorted(infos))
    edges = tuple((parent, kid) for parent in sorted(children) for kid in sorted(children[parent]))
    return TreeLayout(placed, edges, max(columns.values()) + 1, max(next_row, 1))

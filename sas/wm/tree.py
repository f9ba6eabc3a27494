"""The working memory: an annotated networkx tree of allocated processes rooted at ``alive``.

Nodes are integers (``ROOT`` = 0 is ``alive``); the tree's edges go from parent to child and each
node carries its :class:`~sas.wm.node.WMNode` record under the ``"record"`` attribute. Hot
per-behaviour values (μ, σ, λ, e, running, competing) live in :attr:`WorkingMemory.table`, one
row per concrete behaviour. :meth:`WorkingMemory.snapshot` gives an immutable picture of the
whole WM, the unit that a trace replays exactly.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping

import networkx as nx

from sas.language.ast import Condition, Const, Term, TrueCond
from sas.ltm import term_str
from sas.wm.node import NodeInfo, NodeKind, NodeState, WMNode
from sas.wm.table import NONE, BehaviourTable

#: Node id of ``alive``.
ROOT = 0


class WorkingMemory:
    """An annotated tree of processes (paper Sec. II-B); one per executive, no global state."""

    def __init__(self) -> None:
        self.graph: nx.DiGraph = nx.DiGraph()
        self.table = BehaviourTable()
        self._records: dict[int, WMNode] = {}
        self._next_id = ROOT
        root = self.add(NodeKind.ROOT, Const("alive"), None, TrueCond(), None, {})
        root.state = NodeState.RUNNING
        root.engaged = True

    # ------------------------------------------------------------------------ structure

    def add(
        self,
        kind: NodeKind,
        term: Term,
        parent: int | None,
        releaser: Condition,
        postcondition: Condition | None,
        bindings: Mapping[str, Term],
        group: int | None = None,
    ) -> WMNode:
        """Allocate a node under ``parent`` (``None`` only for ``alive``) and return its record."""
        node_id = self._next_id
        self._next_id += 1
        depth = 0 if parent is None else self._records[parent].depth + 1
        record = WMNode(
            node_id,
            kind,
            term,
            term_str(term),
            parent,
            releaser,
            postcondition,
            dict(bindings),
            group=group,
            depth=depth,
        )
        self._records[node_id] = record
        self.graph.add_node(node_id, record=record)
        if parent is not None:
            self.graph.add_edge(parent, node_id)
            self._records[parent].children.append(node_id)
        return record

    def remove_subtree(self, node_id: int, keep_root: bool = False) -> list[int]:
        """Deallocate ``node_id`` and its descendants (only the descendants if ``keep_root``).

        Returns the removed ids, parents before children. Behaviour slots are freed.
        """
        order = list(self.preorder(node_id))
        removed = order[1:] if keep_root else order
        parent = self._records[node_id].parent
        for removed_id in removed:
            record = self._records.pop(removed_id)
            if record.slot != NONE:
                self.table.remove(record.slot)
            self.graph.remove_node(removed_id)
        if keep_root:
            self._records[node_id].children.clear()
        elif parent is not None:
            self._records[parent].children.remove(node_id)
        return removed

    def preorder(self, node_id: int = ROOT) -> Iterator[int]:
        """``node_id`` and its descendants, parents before children, siblings in id order."""
        stack = [node_id]
        while stack:
            current = stack.pop()
            yield current
            stack.extend(reversed(self._records[current].children))

    @property
    def record_map(self) -> Mapping[int, WMNode]:
        """Node id -> record, for the executive's hot loops (read-only by convention)."""
        return self._records

    def __contains__(self, node_id: object) -> bool:
        return node_id in self._records

    def __len__(self) -> int:
        return len(self._records)

    def __getitem__(self, node_id: int) -> WMNode:
        return self._records[node_id]

    def records(self) -> Iterator[WMNode]:
        """Every node record, in id order."""
        for node_id in sorted(self._records):
            yield self._records[node_id]

    def ancestors(self, node_id: int) -> Iterator[WMNode]:
        """Records from ``node_id``'s parent up to ``alive``."""
        parent = self._records[node_id].parent
        while parent is not None:
            record = self._records[parent]
            yield record
            parent = record.parent

    def find(self, task: str) -> list[int]:
        """Ids of the nodes whose task string is ``task``, in id order."""
        return [r.id for r in self.records() if r.task == task]

    # ------------------------------------------------------------------------- pictures

    def info(self, node_id: int) -> NodeInfo:
        """Snapshot of one node."""
        r = self._records[node_id]
        table = self.table
        slot = r.slot
        concrete = slot != NONE
        return NodeInfo(
            id=r.id,
            parent=r.parent,
            kind=r.kind,
            task=r.task,
            bindings=tuple(sorted((k, term_str(v)) for k, v in r.bindings.items())),
            state=r.state,
            releaser_holds=r.releaser_holds,
            postcondition_holds=r.postcondition_holds,
            engaged=r.engaged,
            magnitude=float(table.magnitude[slot]) if concrete else r.magnitude,
            stimulus=float(table.stimulus[slot]) if concrete else None,
            period_s=float(table.period_s[slot]) if concrete else None,
            emphasis=float(table.emphasis[slot]) if concrete else None,
            arm=r.arm,
            resources=tuple(str(x) for x in r.resources),
            held=tuple(str(x) for x in r.resources) if r.holding else (),
            failure=r.failure,
        )

    def snapshot(self) -> tuple[NodeInfo, ...]:
        """Snapshot of every node, in id order: equal snapshots mean equal working memories."""
        return tuple(self.info(node_id) for node_id in sorted(self._records))

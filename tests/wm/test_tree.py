"""The WM tree: allocation, deallocation of subtrees, snapshots."""

from __future__ import annotations

import networkx as nx

from sas.language.ast import Const, TrueCond
from sas.wm import ROOT, NodeKind, NodeState, WorkingMemory


def test_starts_with_alive_only() -> None:
    wm = WorkingMemory()
    assert len(wm) == 1
    assert wm[ROOT].task == "alive"
    assert wm[ROOT].state is NodeState.RUNNING


def test_remove_subtree_frees_slots_and_keeps_a_tree() -> None:
    wm = WorkingMemory()
    a = wm.add(NodeKind.TASK, Const("a"), ROOT, TrueCond(), TrueCond(), {})
    b = wm.add(NodeKind.BEHAVIOUR, Const("b"), a.id, TrueCond(), TrueCond(), {})
    b.slot = wm.table.add(b.id, 0, -1, 1.0)
    c = wm.add(NodeKind.TASK, Const("c"), ROOT, TrueCond(), TrueCond(), {})
    assert list(wm.preorder()) == [ROOT, a.id, b.id, c.id]
    assert wm.remove_subtree(a.id) == [a.id, b.id]
    assert a.id not in wm and b.id not in wm
    assert wm[ROOT].children == [c.id]
    assert not wm.table.used().any()
    assert nx.is_arborescence(wm.graph)


def test_remove_children_only() -> None:
    wm = WorkingMemory()
    a = wm.add(NodeKind.TASK, Const("a"), ROOT, TrueCond(), TrueCond(), {})
    wm.add(NodeKind.TASK, Const("b"), a.id, TrueCond(), TrueCond(), {})
    wm.remove_subtree(a.id, keep_root=True)
    assert a.id in wm and a.children == []


def test_snapshot_reflects_the_table() -> None:
    wm = WorkingMemory()
    b = wm.add(NodeKind.BEHAVIOUR, Const("b"), ROOT, TrueCond(), TrueCond(), {})
    b.slot = wm.table.add(b.id, 0, -1, 2.0)
    wm.table.emphasis[b.slot] = 7.5
    info = {i.id: i for i in wm.snapshot()}[b.id]
    assert info.magnitude == 2.0 and info.emphasis == 7.5
    assert info.parent == ROOT
    assert wm.find("b") == [b.id]


def test_table_grows_and_reuses_slots() -> None:
    wm = WorkingMemory()
    slots = [wm.table.add(i, 0, -1, 1.0) for i in range(100)]
    assert len(set(slots)) == 100 and wm.table.capacity >= 100
    wm.table.remove(slots[5])
    assert wm.table.add(500, 0, -1, 1.0) == slots[5]

"""The tree layout: columns are depths, leaves take distinct rows, parents sit among children."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from sas.errors import InputError
from sas.viz.layout import tree_layout
from sas.wm.node import NodeInfo, NodeKind, NodeState


def info(node_id: int, parent: int | None) -> NodeInfo:
    return NodeInfo(
        id=node_id,
        parent=parent,
        kind=NodeKind.TASK,
        task=f"t{node_id}",
        bindings=(),
        state=NodeState.ALLOCATED,
        releaser_holds=False,
        postcondition_holds=False,
        engaged=False,
        magnitude=1.0,
        stimulus=None,
        period_s=None,
        emphasis=None,
        arm=None,
        resources=(),
        held=(),
    )


@st.composite
def trees(draw: st.DrawFn) -> list[NodeInfo]:
    """Random trees in id order, each node's parent allocated before it (as in a WM)."""
    size = draw(st.integers(1, 40))
    parents = [None] + [draw(st.integers(0, i - 1)) for i in range(1, size)]
    return [info(i, p) for i, p in enumerate(parents)]


@given(trees())
def test_layout_invariants(snapshot: list[NodeInfo]) -> None:
    layout = tree_layout(snapshot)
    placed = layout.by_id()
    children: dict[int, list[int]] = {n.id: [] for n in snapshot}
    for node in snapshot:
        if node.parent is not None:
            children[node.parent].append(node.id)
            assert placed[node.id].column == placed[node.parent].column + 1
    leaves = [i for i, kids in children.items() if not kids]
    assert sorted(placed[i].row for i in leaves) == list(range(len(leaves)))
    assert layout.rows == len(leaves)
    for node_id, kids in children.items():
        if kids:
            rows = [placed[k].row for k in kids]
            assert min(rows) <= placed[node_id].row <= max(rows)
            assert placed[node_id].row == sum(rows) / len(rows)
    assert set(layout.edges) == {(n.parent, n.id) for n in snapshot if n.parent is not None}


def test_subtrees_do_not_interleave() -> None:
    # 0 -> 1 -> (3, 4), 0 -> 2 -> 5: the leaves of 1 come before the leaf of 2.
    snapshot = [info(0, None), info(1, 0), info(2, 0), info(3, 1), info(4, 1), info(5, 2)]
    rows = {p.info.id: p.row for p in tree_layout(snapshot).nodes}
    assert rows[3] < rows[4] < rows[5]
    assert rows[1] == 0.5 and rows[2] == 2.0


def test_a_forest_is_refused() -> None:
    try:
        tree_layout([info(0, None), info(1, None)])
    except InputError as error:
        assert "one root" in str(error)
    else:
        raise AssertionError("two roots were accepted")

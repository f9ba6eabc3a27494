"""The working memory as a rich tree for terminals (live view, interactive replay).

Each node is one line coloured by state ε, with the same facts as the pictures
(:mod:`sas.viz.node_text`); the emphasis e is bold, and winners/losers of the last contention
are tagged.
"""

from __future__ import annotations

from collections.abc import Sequence

from rich.markup import escape
from rich.tree import Tree

from sas.viz.contention_marks import ContentionMarks
from sas.viz.node_text import condition_line, state_line, title_line
from sas.wm.node import NodeInfo, NodeKind, NodeState

#: rich style of a node's title by state.
STATE_STYLES: dict[NodeState, str] = {
    NodeState.ALLOCATED: "dim",
    NodeState.ENABLED: "yellow",
    NodeState.RUNNING: "bold green",
    NodeState.DONE: "blue",
    NodeState.FAILED: "bold red",
}


def node_markup(info: NodeInfo, mark: str = "") -> str:
    """One rich-markup line for a node; ``mark`` as for :func:`sas.viz.node_text.node_lines`."""
    style = STATE_STYLES[info.state]
    parts = [f"[{style}]{escape(title_line(info))}[/{style}]", escape(f"[{state_line(info)}]")]
    if info.kind is not NodeKind.ROOT:
        parts.append(condition_line(info))
        parts.append(f"μ={info.magnitude:.3g}")
    if info.emphasis is not None and info.period_s is not None:
        parts.append(f"λ={info.period_s:.2f}s [bold]e={info.emphasis:.2f}[/bold]")
    if info.held:
        parts.append("holds " + escape(", ".join(info.held)))
    if mark == "won":
        parts.append("[bold green]◀ won[/bold green]")
    elif mark:
        parts.append(f"[bold red]◀ {escape(mark)}[/bold red]")
    if info.failure:
        parts.append(f"[red]failed: {escape(info.failure)}[/red]")
    return "  ".join(parts)


def wm_tree(snapshot: Sequence[NodeInfo], marks: ContentionMarks | None = None) -> Tree:
    """A rich Tree of a WM snapshot (nodes in id order, parents before children)."""
    marks = marks or ContentionMarks()
    branches: dict[int, Tree] = {}
    root: Tree | None = None
    for info in snapshot:
        label = node_markup(info, marks.label_of(info.id))
        if info.parent is None or info.parent not in branches:
            if root is None:
                root = branches[info.id] = Tree(label)
            else:
                branches[info.id] = root.add(label)
        else:
            branches[info.id] = branches[info.parent].add(label)
    return root if root is not None else Tree("(empty working memory)")

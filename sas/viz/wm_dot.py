"""The working memory as Graphviz DOT text: always available, no system package needed.

Each node shows its state (fill colour and text), releaser and postcondition truth, μ, and for
behaviours σ, λ and the emphasis e = μ/λ, plus the resources it holds. Nodes that won the last
contention get a thick green border, nodes that wait a dashed red one. ``dot -Tsvg`` renders the
text if Graphviz is installed; :mod:`sas.viz.wm_picture` draws SVG/PNG without it.
"""

from __future__ import annotations

from collections.abc import Sequence

from sas.viz.contention_marks import ContentionMarks
from sas.viz.node_text import MARK_COLOURS, STATE_COLOURS, node_lines
from sas.wm.node import NodeInfo


def dot_string(text: str) -> str:
    """``text`` as a quoted DOT string (backslashes and quotes escaped, newlines as ``\\n``)."""
    escaped = text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
    return f'"{escaped}"'


def wm_dot(
    snapshot: Sequence[NodeInfo],
    marks: ContentionMarks | None = None,
    title: str = "",
) -> str:
    """DOT text of a WM snapshot, top-down, one box per node."""
    marks = marks or ContentionMarks()
    lines = [
        "digraph wm {",
        "  rankdir=TB;",
        '  node [shape=box, style="rounded,filled", fontname="Helvetica", fontsize=10];',
        '  edge [color="#555555"];',
    ]
    if title:
        lines.append(f"  labelloc=t; label={dot_string(title)};")
    known = {info.id for info in snapshot}
    for info in snapshot:
        mark = marks.mark_of(info.id)
        attributes = [
            f"label={dot_string(chr(10).join(node_lines(info, marks.label_of(info.id))))}",
            f'fillcolor="{STATE_COLOURS[info.state]}"',
        ]
        if mark == "won":
            attributes.append(f'color="{MARK_COLOURS[mark]}", penwidth=3')
        elif mark == "waits":
            attributes.append(
                f'color="{MARK_COLOURS[mark]}", penwidth=2, style="rounded,filled,dashed"'
            )
        lines.append(f"  n{info.id} [{', '.join(attributes)}];")
    for info in snapshot:
        if info.parent is not None and info.parent in known:
            lines.append(f"  n{info.parent} -> n{info.id};")
    lines.append("}")
    return "\n".join(lines) + "\n"

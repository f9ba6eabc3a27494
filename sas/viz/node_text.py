"""What a WM node shows in every view (DOT, pictures, live view): its label lines and colour.

One place decides the text so that the DOT file, the SVG/PNG picture and the terminal agree:
the task, the node's state ε, its releaser and postcondition truth, μ (magnitude), and for a
concrete behaviour σ (stimulus), λ (period, s) and e = μ/λ (emphasis), then the resources it
holds and why it failed.
"""

from __future__ import annotations

from sas.wm.node import NodeInfo, NodeKind, NodeState

#: Fill colour of a node by state (light, so black text stays legible).
STATE_COLOURS: dict[NodeState, str] = {
    NodeState.ALLOCATED: "#e6e6e6",
    NodeState.ENABLED: "#fff2b3",
    NodeState.RUNNING: "#b9e8b0",
    NodeState.DONE: "#b3d4f5",
    NodeState.FAILED: "#f5b3b3",
}

#: Edge colour of a node that won or waits in the last contention.
MARK_COLOURS: dict[str, str] = {"won": "#1a7f1a", "waits": "#c0392b"}


def truth(value: bool) -> str:
    """``T`` or ``F``."""
    return "T" if value else "F"


def title_line(info: NodeInfo) -> str:
    """``#12 subtask(left,pour,tomato)``."""
    return f"#{info.id} {info.task}"


def state_line(info: NodeInfo) -> str:
    """State, and the kind when it is not a plain task or behaviour."""
    if info.kind is NodeKind.GROUP:
        return f"{info.state.value} · alternatives"
    return info.state.value


def condition_line(info: NodeInfo) -> str:
    """Releaser and postcondition truth, e.g. ``rel T  post F``."""
    return f"rel {truth(info.releaser_holds)}  post {truth(info.postcondition_holds)}"


def attention_line(info: NodeInfo) -> str:
    """μ for every node; σ, λ and e for behaviours."""
    text = f"μ={info.magnitude:.3g}"
    if info.emphasis is not None and info.period_s is not None and info.stimulus is not None:
        text += f" σ={info.stimulus:.2f} λ={info.period_s:.2f}s e={info.emphasis:.2f}"
    return text


def node_lines(info: NodeInfo, mark: str = "") -> list[str]:
    """All label lines of a node; ``mark`` is what the last contention says of it
    (:meth:`~sas.viz.contention_marks.ContentionMarks.label_of`: ``won``, ``waits for pizza``)."""
    lines = [title_line(info), state_line(info) + (f" · {mark}" if mark else "")]
    if info.kind is NodeKind.ROOT:
        return lines
    lines += [condition_line(info), attention_line(info)]
    if info.held:
        lines.append("holds " + ", ".join(info.held))
    if info.failure:
        lines.append("failed: " + info.failure)
    return lines

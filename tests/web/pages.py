"""Reading the page the way a user sees it, and the WM the way ``sas replay`` prints it."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from sas.cli.replay import node_label
from sas.trace import load_trace


def labels_on(page: Any) -> list[str]:
    """Every node line of the page's WM, all subtrees opened, sorted."""
    page.click("#unfold")
    lines = page.eval_on_selector_all("#wm .node .label", "els => els.map(e => e.textContent)")
    return sorted(lines)


def replay_labels(trace: Path, cycle: int) -> list[str]:
    """``sas replay TRACE --cycle K``'s node lines, sorted."""
    return sorted(node_label(info) for info in load_trace(trace).wm_at(cycle))


def wait_for_cycle(page: Any, cycle: int) -> None:
    page.wait_for_function(
        "k => document.getElementById('cycle-label').textContent.startsWith(`cycle ${k} `)",
        arg=cycle,
    )


def trace_lines(trace: Path) -> list[dict[str, Any]]:
    return [json.loads(text) for text in trace.read_text(encoding="utf-8").splitlines()]

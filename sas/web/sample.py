"""The WM as the page is sent it: each node's shape, and the behaviours' σ, λ, e as numbers.

A node's *shape* is what changes seldom (parent, kind, task, state, releaser and postcondition
truth, μ as ``sas replay`` prints it, held resources, failure, arm); the behaviours' σ, λ and e
change whenever a hand moves, so they travel apart, as whole numbers of thousandths: exactly
the digits ``sas replay`` prints (``.3f``), so a change too small to see is not sent, and the
page writes each line from them as :func:`page_label` does. A :class:`SentWM` remembers what
one page has and gives the changes: shapes compared node by node, values all at once in numpy,
so a 10,000-node WM whose every hand moved costs a few milliseconds, not a line of text each.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import compress
from operator import attrgetter, ne
from typing import Any

import numpy as np

from sas.web.rows import Rows
from sas.wm.table import NONE
from sas.wm.tree import WorkingMemory

#: parent, kind, task, state, releaser, postcondition, μ (as printed), held, failure, arm.
Shape = tuple[int | None, str, str, str, bool, bool, str, tuple[str, ...], str, str | None]

#: Names of a shape's fields, in order (the page reads them from the server's hello).
SHAPE_FIELDS = (
    "parent",
    "kind",
    "task",
    "state",
    "releaser",
    "postcondition",
    "mu",
    "held",
    "failure",
    "arm",
)

_MU_TEXT: dict[float, str] = {}


def mu_text(magnitude: float) -> str:
    """μ as ``sas replay`` prints it (``.3g``); a WM has few distinct μ, so they are kept."""
    text = _MU_TEXT.get(magnitude)
    if text is None:
        if len(_MU_TEXT) > 4096:
            _MU_TEXT.clear()
        text = _MU_TEXT[magnitude] = f"{magnitude:.3g}"
    return text


#: A node's fields as the WM's record holds them, taken in one C call per node: parent, kind,
#: task, state, releaser, postcondition, slot, μ (an abstract node's), holding, resources,
#: failure, arm.
Raw = tuple[Any, ...]

_RAW = attrgetter(
    "parent",
    "kind",
    "task",
    "state",
    "releaser_holds",
    "postcondition_holds",
    "slot",
    "magnitude",
    "holding",
    "resources",
    "failure",
    "arm",
)


@dataclass(frozen=True)
class WMSample:
    """A WM at one moment: every node's raw fields, and μ, σ, λ, e (columns) of its
    behaviours. Cheap to take on the run's thread; the shapes are made from it on the
    server's, for the nodes a page lacks."""

    nodes: dict[int, Raw]
    behaviours: np.ndarray  # node ids, shape (k,), int64
    values: np.ndarray  # μ, σ, λ, e, shape (k, 4)


def sample_wm(wm: WorkingMemory) -> WMSample:
    """The sample of a live WM (read straight from its records and behaviour table)."""
    records = wm.record_map
    nodes = dict(zip(records, map(_RAW, records.values()), strict=True))
    table = wm.table
    used = table.used()
    columns = (table.magnitude, table.stimulus, table.period_s, table.emphasis)
    values = np.stack([column[used] for column in columns], axis=1)
    return WMSample(nodes, table.node[used], values)


def sample_of_rows(rows: Rows) -> WMSample:
    """The sample of a replayed cycle's rows (:mod:`sas.web.rows`)."""
    nodes: dict[int, Raw] = {}
    behaviours: list[int] = []
    values: list[tuple[float, float, float, float]] = []
    for node_id, row in rows.items():
        parent, kind, task, state, releaser, postcondition, mu, sigma, period, emphasis = row[:10]
        concrete = emphasis is not None
        slot = 0 if concrete else NONE
        held = row[10]
        raw = (parent, kind, task, state, releaser, postcondition, slot, mu, bool(held), held)
        nodes[node_id] = (*raw, row[11], row[12])
        if concrete:
            assert sigma is not None and period is not None and emphasis is not None
            behaviours.append(node_id)
            values.append((mu, sigma, period, emphasis))
    array = np.asarray(values, dtype=float).reshape(len(values), 4)
    return WMSample(nodes, np.asarray(behaviours, dtype=np.int64), array)


def shape_of(raw: Raw, magnitude: float) -> Shape:
    """The shape of a node from its raw fields and its μ (a behaviour's is in the table)."""
    kind, state = raw[1], raw[3]
    return (
        raw[0],
        kind if isinstance(kind, str) else kind.value,
        raw[2],
        state if isinstance(state, str) else state.value,
        raw[4],
        raw[5],
        mu_text(magnitude),
        tuple(str(x) for x in raw[9]) if raw[8] else (),
        raw[10],
        raw[11],
    )


def thousandths(values: np.ndarray) -> np.ndarray:
    """``values`` in thousandths rounded as ``f"{x:.3f}"`` rounds them (whole floats, so that
    -0.0 keeps its sign): numpy's rounding, and Python's for the rare values near a tie."""
    scaled = values * 1000.0
    rounded = np.rint(scaled)
    near_tie = np.abs(scaled - np.floor(scaled) - 0.5) < 1e-6
    for index in zip(*np.nonzero(near_tie), strict=True):
        rounded[index] = float(f"{float(values[index]):.3f}".replace(".", ""))
    return rounded


def _numbers(thousandths: np.ndarray) -> list[Any]:
    """Whole floats as JSON numbers: ints (short to write and read), -0.0 kept as it is."""
    numbers: list[Any] = thousandths.astype(np.int64).tolist()
    for index in np.flatnonzero(np.signbit(thousandths) & (thousandths == 0)).tolist():
        numbers[index] = -0.0
    return numbers


@dataclass(frozen=True)
class WMChanges:
    """What a page lacks of a sample: shapes (new or changed) by node id, removed ids, and the
    behaviours whose shown σ, λ, e changed with their thousandths, three per behaviour."""

    shapes: dict[int, Shape]
    removed: list[int]
    behaviours: list[int]
    thousandths: list[Any]


class SentWM:
    """What one page has been sent of the WM."""

    def __init__(self) -> None:
        self._nodes: dict[int, Raw] = {}
        self._behaviours = np.zeros(0, dtype=np.int64)  # sorted
        self._values = np.zeros((0, 4))  # μ, then σ, λ, e in thousandths

    def update(self, sample: WMSample) -> WMChanges:
        """The changes from what the page has to ``sample``, which the page then has."""
        sent, nodes = self._nodes, sample.nodes
        if list(sent) == list(nodes):  # the same nodes (most samples): compared in C
            changed = list(compress(nodes, map(ne, sent.values(), nodes.values())))
            removed = []
        else:
            changed = [node for node, raw in nodes.items() if sent.get(node) != raw]
            removed = [node for node in sent if node not in nodes]
        self._nodes = nodes
        order = np.argsort(sample.behaviours, kind="stable")
        behaviours = sample.behaviours[order]
        shown = sample.values[order]
        shown[:, 1:] = thousandths(shown[:, 1:])
        before, had = self._behaviours, self._values
        if len(before):
            at = np.minimum(np.searchsorted(before, behaviours), len(before) - 1)
            matched = before[at] == behaviours
            new_mu = ~matched | (had[at, 0] != shown[:, 0])
            new_values = ~matched | np.any(had[at, 1:] != shown[:, 1:], axis=1)
        else:
            new_mu = new_values = np.ones(len(behaviours), dtype=bool)
        self._behaviours, self._values = behaviours, shown
        changed_set = set(changed)
        changed += [node for node in behaviours[new_mu].tolist() if node not in changed_set]
        shapes: dict[int, Shape] = {}
        if changed:
            magnitudes: dict[int, float] = dict(
                zip(behaviours.tolist(), shown[:, 0].tolist(), strict=True)
            )
            for node in changed:
                raw = nodes[node]
                shapes[node] = shape_of(raw, magnitudes[node] if node in magnitudes else raw[7])
        return WMChanges(
            shapes,
            removed,
            behaviours[new_values].tolist(),
            _numbers(shown[new_values, 1:].reshape(-1)),
        )


def _fixed(value: float) -> str:
    sign = "-" if value < 0 or (value == 0 and np.signbit(value)) else ""
    whole, part = divmod(int(abs(value)), 1000)
    return f"{sign}{whole}.{part:03d}"


def page_label(node_id: int, shape: Shape, values: tuple[float, float, float] | None) -> str:
    """The line the page writes for a node from what it is sent (``values``: σ, λ, e in
    thousandths, or ``None`` for an abstract node): ``sas replay``'s line for it. The page's
    JavaScript does the same; this is its reference."""
    _, kind, task, state, releaser, postcondition, mu, held, failure, _ = shape
    parts = [f"#{node_id} {task}", f"[{state}]"]
    if kind == "alternatives":
        parts.append("alternatives")
    if kind != "alive":
        parts.append(f"rel={'T' if releaser else 'F'}")
        parts.append(f"post={'T' if postcondition else 'F'}")
        parts.append(f"μ={mu}")
    if values is not None:
        sigma, period, emphasis = (_fixed(v) for v in values)
        parts.append(f"σ={sigma} λ={period}s e={emphasis}")
    if held:
        parts.append("holds " + ", ".join(held))
    if failure:
        parts.append(f"failed: {failure}")
    return "  ".join(parts)

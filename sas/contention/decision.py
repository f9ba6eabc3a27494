"""Decision records: who got its resources in a cycle, who waits, and why."""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Any

from sas.contention.resources import Resource


class Outcome(enum.Enum):
    """A candidate behaviour won all its resources or waits for one of them."""

    WON = "won"
    WAITS = "waits"


@dataclass(frozen=True)
class Decision:
    """The outcome of one candidate in one cycle with its reason, e.g.

    ``left: subtask(left,pour,tomato) won pizza over right: subtask(right,pour,oil), e=2.31 vs
    1.07`` or ``right: subtask(right,pour,oil) waits: pizza held by left: ...``.
    ``resource`` is the contested resource (``None`` when a winner had no rival) and ``rival``
    the node that lost to the winner or that keeps the loser waiting (``None`` for a hand).
    """

    node_id: int
    task: str
    arm: str
    outcome: Outcome
    emphasis: float
    resource: Resource | None
    rival_node: int | None
    reason: str

    @property
    def won(self) -> bool:
        return self.outcome is Outcome.WON

    def key(self) -> tuple[int, Outcome, Resource | None, int | None]:
        """What makes a decision new: same node, outcome, resource and rival means unchanged."""
        return (self.node_id, self.outcome, self.resource, self.rival_node)

    def __str__(self) -> str:
        return self.reason

    def to_data(self) -> dict[str, Any]:
        """Plain data for a trace line."""
        return {
            "node": self.node_id,
            "task": self.task,
            "arm": self.arm,
            "outcome": self.outcome.value,
            "e": self.emphasis,
            "resource": None
            if self.resource is None
            else [self.resource.kind.value, self.resource.name],
            "rival": self.rival_node,
            "reason": self.reason,
        }

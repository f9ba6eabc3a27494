"""Winners and losers of the last contention, to be marked on pictures of the WM.

The executive logs a :class:`~sas.contention.decision.Decision` per candidate whose outcome is
new in a cycle (paper Sec. III-C: winner-takes-all over arms and objects). The "last contention"
shown with a WM of cycle K is the latest cycle at or before K that logged decisions.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from sas.contention.decision import Decision


@dataclass(frozen=True)
class ContentionMarks:
    """Node ids that won or waited in one contention, the cycle it happened in (None: none).

    ``contested`` maps each loser to the resource it lost (``None`` when it waited for a hand).
    """

    cycle: int | None = None
    winners: frozenset[int] = frozenset()
    losers: frozenset[int] = frozenset()
    contested: tuple[tuple[int, str | None], ...] = ()

    @classmethod
    def from_decisions(cls, cycle: int, decisions: Iterable[Decision]) -> ContentionMarks:
        """Marks of the decisions of ``cycle``."""
        winners, losers, contested = set(), set(), []
        for decision in decisions:
            if decision.won:
                winners.add(decision.node_id)
            else:
                losers.add(decision.node_id)
                resource = None if decision.resource is None else str(decision.resource)
                contested.append((decision.node_id, resource))
        return cls(cycle, frozenset(winners), frozenset(losers), tuple(contested))

    def mark_of(self, node_id: int) -> str:
        """``"won"``, ``"waits"`` or ``""`` for a node (how to draw it)."""
        if node_id in self.winners:
            return "won"
        if node_id in self.losers:
            return "waits"
        return ""

    def label_of(self, node_id: int) -> str:
        """What to write on a node: ``won``, ``waits for pizza`` (the resource it lost, e.g.
        ``left arm`` or an object), or ``""``."""
        mark = self.mark_of(node_id)
        if mark != "waits":
            return mark
        resource = dict(self.contested).get(node_id)
        return f"waits for {resource}" if resource else mark

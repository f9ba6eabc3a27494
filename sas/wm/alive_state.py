"""The state ``alive`` keeps from cycle to cycle, shared by its life-cycle stages.

:mod:`sas.wm.allocation` (allocating nodes and behaviours), :mod:`sas.wm.retirement`
(retirement, failure and restarts) and :mod:`sas.wm.alive` (the inputs, enabling and instance
commitment) each work on this state; :class:`sas.wm.alive.Alive` joins them.
"""

from __future__ import annotations

import enum
import heapq
from collections import defaultdict
from collections.abc import Iterable
from dataclasses import dataclass, field

from sas.attention.config import AttentionConfig
from sas.language.ast import Condition, Term
from sas.ltm import LTM, Method
from sas.wm.condition_index import ConditionIndex
from sas.wm.node import NodeKind, NodeState
from sas.wm.tree import WorkingMemory


class RunOutcome(enum.Enum):
    """Where the root task stands."""

    RUNNING = "running"
    DONE = "done"
    FAILED = "failed"


@dataclass(slots=True)  # one a cycle: slots are quicker to set
class AliveEvents:
    """What alive did since the events were last taken (one executive cycle)."""

    allocated: list[tuple[int, int | None, NodeKind, str]] = field(default_factory=list)
    deallocated: list[int] = field(default_factory=list)
    retired: list[tuple[int, str, Condition | None]] = field(default_factory=list)
    failed: list[tuple[int, str, str]] = field(default_factory=list)
    stop: list[tuple[int, str, str]] = field(default_factory=list)


Candidates = list[tuple[Term, Method | None]]

#: States of a node whose children may be enabled (``alive`` itself is RUNNING).
ACTIVE = frozenset((NodeState.ENABLED, NodeState.RUNNING))
#: States after which a node is never evaluated again.
ENDED = frozenset((NodeState.DONE, NodeState.FAILED))


class AliveState:
    """What alive knows about the WM beyond the tree itself, and its queue of touched nodes."""

    def __init__(
        self,
        wm: WorkingMemory,
        ltm: LTM,
        arms: tuple[str, ...],
        attention: AttentionConfig,
        max_attempts: int = 3,
        max_restarts: int = 2,
        keep_going: bool = False,
    ) -> None:
        self.wm = wm
        self.ltm = ltm
        self.arms = arms
        self.attention = attention
        self.max_attempts = max_attempts
        self.max_restarts = max_restarts
        self.keep_going = keep_going
        #: Failed children of the root task, with ``keep_going``: (node id, task, reason).
        self.abandoned: list[tuple[int, str, str]] = []
        #: Tasks restarted after a lost context: (node id, task, what was lost).
        self.restarted: list[tuple[int, str, str]] = []
        #: Task id -> (step, postcondition, facts it made true) of its retired steps, to notice
        #: a lost context.
        self._achieved: dict[int, list[tuple[str, Condition, frozenset[str]]]] = {}
        self._achieved_readers: defaultdict[str, set[int]] = defaultdict(set)
        self._lost_check: set[int] = set()
        self._restarts: dict[int, int] = {}
        self.objects: tuple[str, ...] = ltm.objects
        self._object_index = {name: i for i, name in enumerate(self.objects)}
        self._arm_index = {name: i for i, name in enumerate(arms)}
        self._named = frozenset(ltm.arms) | frozenset(ltm.objects)
        self.facts: set[str] = set()
        self.retired: dict[str, Term] = {}
        self.outcome = RunOutcome.RUNNING
        self.root_task: int | None = None
        #: Group id -> the member whose subtree has started (instance commitment).
        self.committed: dict[int, int] = {}
        #: Node id -> ids of its group ancestors (itself included if it is a group member).
        self.group_path: dict[int, tuple[int, ...]] = {}
        self.cues: dict[str, float] = {}
        self.magnitudes_stale = True
        self.events = AliveEvents()
        #: The distinct releasers and postconditions of the WM, their truth and their readers.
        self.conditions = ConditionIndex(self.facts, self.retired)
        self._methods: dict[int, Method | None] = {}
        self._alternatives: dict[int, Candidates] = {}
        self._heap: list[tuple[int, int]] = []
        self._queued: set[int] = set()

    def _touch(self, node_ids: Iterable[int]) -> None:
        heap, queued, records = self._heap, self._queued, self.wm.record_map
        for node_id in node_ids:
            if node_id not in queued:
                node = records.get(node_id)
                if node is not None:
                    queued.add(node_id)
                    heapq.heappush(heap, (node.depth, node_id))

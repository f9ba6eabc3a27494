"""What one executive cycle read and did: the unit of the decision log and of the trace."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from sas.contention.decision import Decision
from sas.language.ast import Condition
from sas.wm.alive import RunOutcome
from sas.wm.node import NodeKind
from sas.world.protocol import BehaviourSpec, BehaviourStatus


#: One of each a cycle, so they are not frozen: a frozen dataclass sets each field through
#: ``object.__setattr__`` (a report's twelve took 3 us, four times a plain one's); nothing
#: changes them after the executive built them (read them as frozen).
@dataclass(slots=True)
class CycleInputs:
    """Everything the cycle read from its world and its user: enough to replay it exactly.

    ``positions_m`` maps each moved hand or object to its position (metres, shape (3,));
    ``ended`` lists the arms whose behaviour stopped running (arm, status, failure reason);
    ``cues`` the magnitude cues applied at the start of the cycle (node id or task string, factor).
    """

    time_s: float
    facts_added: tuple[str, ...] = ()
    facts_removed: tuple[str, ...] = ()
    positions_m: Mapping[str, np.ndarray] = field(default_factory=dict)
    ended: tuple[tuple[str, BehaviourStatus, str], ...] = ()
    cues: tuple[tuple[int | str, float], ...] = ()


@dataclass(frozen=True)
class Allocation:
    """A node that alive allocated."""

    node_id: int
    parent: int | None
    kind: NodeKind
    task: str


@dataclass(frozen=True)
class Ended:
    """A behaviour that stopped running: it finished (SUCCESS/FAILURE) or was stopped (IDLE)."""

    node_id: int
    task: str
    arm: str
    status: BehaviourStatus
    reason: str = ""


@dataclass(frozen=True)
class Retired:
    """A node that retired because its postcondition held (None for an alternatives group,
    which retires with its member)."""

    node_id: int
    task: str
    postcondition: Condition | None


@dataclass(slots=True)  # one a cycle: slots are quicker to set, and not frozen (see above)
class CycleReport:
    """One cycle: its inputs and its effects.

    ``decisions`` are the contention decisions that are new this cycle: every winner, and each
    waiting behaviour whose reason (contested resource, rival) changed since its last decision.
    ``stopped`` are behaviours the executive stopped (their subtree retired or failed, or they
    were preempted); ``failed`` are (node id, task, reason).
    """

    cycle: int
    time_s: float
    inputs: CycleInputs
    allocated: tuple[Allocation, ...]
    deallocated: tuple[int, ...]
    decisions: tuple[Decision, ...]
    started: tuple[BehaviourSpec, ...]
    stopped: tuple[Ended, ...]
    ended: tuple[Ended, ...]
    retired: tuple[Retired, ...]
    failed: tuple[tuple[int, str, str], ...]
    outcome: RunOutcome

    @property
    def quiet(self) -> bool:
        """Nothing happened in this cycle (incremental evaluation had nothing to do)."""
        return not (
            self.allocated
            or self.deallocated
            or self.decisions
            or self.started
            or self.stopped
            or self.ended
            or self.retired
            or self.failed
        )

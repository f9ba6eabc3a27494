"""Hot per-behaviour data of the WM in numpy arrays, one row (slot) per concrete behaviour.

Attention and contention run every cycle over every allocated behaviour, so their inputs and
outputs live in flat arrays indexed by slot: the executive recomputes σ, λ and e for all
behaviours at once when anything moved. Slots of deallocated behaviours are reused.

σ, λ and e are worked out when they are read (:meth:`BehaviourTable.defer_attention`): in most
cycles of a physical run the hands move, so attention is due, while contention has nothing to
decide and nobody reads them.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

#: σ, λ and e of the slots below an ``end``, each of shape (end,).
Attention = tuple[np.ndarray, np.ndarray, np.ndarray]

#: Marker for "none" in the integer columns (no target object, no blocker, free slot).
NONE = -1


class BehaviourTable:
    """Columns, each of shape (capacity,):

    - ``node``: WM node id of the slot's behaviour (NONE for a free slot);
    - ``arm``: index of its arm in the executive's arms (the leader's, for a two-arm behaviour);
      ``follower``: the follower's of a two-arm behaviour, else ``arm`` again; ``target``: index
      of its target object in the executive's objects (NONE: no target, σ = 1);
    - ``magnitude`` μ, ``stimulus`` σ, ``period_s`` λ, ``emphasis`` e;
    - ``running`` (ε: a behaviour runs on its arm), ``candidate`` (enabled and not running: it
      competes this cycle);
    - ``blocker``: node id of the running behaviour that last kept it waiting for its arm
      (NONE if none), used to record a waiting decision only when its reason changes.

    ``layout`` counts the changes of which behaviour holds which slot (so of ``arm`` and
    ``target``), and ``competing`` the writes of ``candidate`` (:meth:`set_candidate`): what is
    derived from them may be kept until they change. Every slot handed out so far is below
    ``end`` (fresh slots go lowest first, freed ones are reused before them), so the per-cycle
    arrays need only ``[:end]``.

    ``stimulus``, ``period_s`` and ``emphasis`` are read-only views of what attention last
    gave; a deferred attention (:meth:`defer_attention`) is worked out at the first read.
    """

    def __init__(self, capacity: int = 64) -> None:
        self.node = np.full(capacity, NONE, dtype=np.int64)
        self.arm = np.zeros(capacity, dtype=np.int64)
        self.follower = np.zeros(capacity, dtype=np.int64)
        self.target = np.full(capacity, NONE, dtype=np.int64)
        self.magnitude = np.ones(capacity)
        self._stimulus = np.ones(capacity)
        self._period_s = np.ones(capacity)
        self._emphasis = np.ones(capacity)
        self.running = np.zeros(capacity, dtype=bool)
        self.candidate = np.zeros(capacity, dtype=bool)
        self.blocker = np.full(capacity, NONE, dtype=np.int64)
        self._free: list[int] = list(range(capacity - 1, -1, -1))
        self.layout = 0
        self.competing = 0
        self.end = 0
        #: Attention due but not worked out yet: (end, the work that gives it).
        self._deferred: tuple[int, Callable[[], Attention]] | None = None

    @property
    def capacity(self) -> int:
        return int(self.node.shape[0])

    @property
    def stimulus(self) -> np.ndarray:
        """σ per slot (1 until attention first ran for the slot's behaviour)."""
        self._attend()
        return self._stimulus

    @property
    def period_s(self) -> np.ndarray:
        """λ per slot, in seconds."""
        self._attend()
        return self._period_s

    @property
    def emphasis(self) -> np.ndarray:
        """e per slot, per second."""
        self._attend()
        return self._emphasis

    def defer_attention(self, end: int, work: Callable[[], Attention]) -> None:
        """σ, λ and e of the slots below ``end`` are what ``work()`` returns, worked out when
        first read, instead of now. ``work`` must depend only on what it was given (copies of
        the hands, targets, ε and μ of this moment), so that a later read gives the values of
        this moment; a later call replaces it. A slot handed out meanwhile gets its values
        first, then its own fresh ones (:meth:`add`)."""
        self._deferred = (end, work)

    def _attend(self) -> None:
        if self._deferred is not None:
            end, work = self._deferred
            self._deferred = None
            self._stimulus[:end], self._period_s[:end], self._emphasis[:end] = work()

    def used(self) -> np.ndarray:
        """Mask of slots that hold a behaviour, shape (capacity,)."""
        mask: np.ndarray = self.node != NONE
        return mask

    def add(
        self, node_id: int, arm: int, target: int, magnitude: float, follower: int | None = None
    ) -> int:
        """A fresh slot for behaviour ``node_id`` (arm, target and follower indices, μ)."""
        self._attend()  # the deferred values are of the slots as they were
        if not self._free:
            self._grow()
        slot = self._free.pop()
        self.layout += 1
        self.end = max(self.end, slot + 1)
        self.node[slot] = node_id
        self.arm[slot] = arm
        self.follower[slot] = arm if follower is None else follower
        self.target[slot] = target
        self.magnitude[slot] = magnitude
        self._stimulus[slot] = 1.0
        self._period_s[slot] = 1.0
        self._emphasis[slot] = 1.0
        self.running[slot] = False
        self.candidate[slot] = False
        self.blocker[slot] = NONE
        return slot

    def set_candidate(self, slot: int, competes: bool) -> None:
        """Whether the behaviour of ``slot`` competes this cycle (enabled and not running)."""
        self.candidate[slot] = competes
        self.competing += 1

    def remove(self, slot: int) -> None:
        """Free ``slot``, the slot is reused by a later :meth:`add`."""
        self.layout += 1
        self.node[slot] = NONE
        self.running[slot] = False
        self.candidate[slot] = False
        self.blocker[slot] = NONE
        self._free.append(slot)

    def _grow(self) -> None:
        old = self.capacity
        new = max(2 * old, 16)
        for name, fill in (
            ("node", NONE),
            ("arm", 0),
            ("follower", 0),
            ("target", NONE),
            ("magnitude", 1.0),
            ("_stimulus", 1.0),
            ("_period_s", 1.0),
            ("_emphasis", 1.0),
            ("running", False),
            ("candidate", False),
            ("blocker", NONE),
        ):
            column = getattr(self, name)
            grown = np.full(new, fill, dtype=column.dtype)
            grown[:old] = column
            setattr(self, name, grown)
        self._free.extend(range(new - 1, old - 1, -1))

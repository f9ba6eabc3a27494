"""The WM's releasers and postconditions compiled once into truth tables, indexed by their inputs.

Many nodes share a condition (every instance of a step has the same ground releaser), and a fact
such as ``tomato.used`` is read by many conditions, most of whose truth it cannot change. So
each distinct ground condition is compiled once, when the first node that needs it is
allocated, into a *truth table* over its inputs: the ground atoms and ``done(...)`` terms it
reads (at most :data:`MAX_INPUTS`; a wider condition keeps a compiled predicate). Its current
inputs are the bits of a mask, so its truth is one bit of the table. When facts change, or a
task retires, the masks of the conditions that read them are updated and their truth looked up,
for all of them at once (numpy); only the nodes of a condition whose truth changed are handed
back to be re-evaluated.

The truth kept here always equals :func:`sas.wm.conditions.holds` of the condition over the
facts and retired tasks as they are now (a Hypothesis property checks the executive against a
plain evaluator: ``tests/wm/test_condition_index.py``).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from collections.abc import Set as AbstractSet

import numpy as np

from sas.language.ast import And, Atom, Condition, Done, Not, Or, Term, TrueCond
from sas.wm.conditions import Predicate, atom_key, compile_condition, holds, inputs

#: Inputs a truth table may have: the table of a condition is one 64-bit word (2**6 bits).
MAX_INPUTS = 6

#: An input of a condition: a ground atom (its dotted string) or a ``done(...)`` term.
Input = str | Done


def inputs_of(condition: Condition) -> tuple[Input, ...]:
    """The distinct inputs a condition reads, in reading order (atoms with a variable never
    hold, so they are no input)."""
    found: dict[Input, None] = {}
    for key in inputs(condition):
        found.setdefault(key, None)
    return tuple(found)


def truth_table(condition: Condition, inputs: tuple[Input, ...]) -> int:
    """Bit ``m`` of the result is the truth of ``condition`` when input ``i`` is bit ``i`` of m."""
    table = 0
    for mask in range(1 << len(inputs)):
        given = {key: bool(mask >> i & 1) for i, key in enumerate(inputs)}
        if _truth(condition, given):
            table |= 1 << mask
    return table


def _truth(condition: Condition, given: Mapping[Input, bool]) -> bool:
    if isinstance(condition, TrueCond):
        return True
    if isinstance(condition, Atom):
        key = atom_key(condition)
        return key is not None and given[key]
    if isinstance(condition, Done):
        return given[condition]
    if isinstance(condition, Not):
        return not _truth(condition.operand, given)
    if isinstance(condition, And):
        return all(_truth(c, given) for c in condition.operands)
    if isinstance(condition, Or):
        return any(_truth(c, given) for c in condition.operands)
    raise TypeError(f"not a condition: {condition!r}")


class ConditionIndex:
    """The distinct conditions of the WM's nodes, their truth now and the nodes that read them.

    ``facts`` and ``retired`` are alive's own (live) set and mapping; call :meth:`facts_changed`
    after changing the facts and :meth:`retired_changed` after a task retires. :attr:`value`
    gives the truth of a condition by its slot, as :meth:`add` returned it.
    """

    def __init__(self, facts: AbstractSet[str], retired: Mapping[str, Term]) -> None:
        self._facts = facts
        self._retired = retired
        #: Slot -> truth of its condition now (read by alive for every evaluated node).
        self.value: list[bool] = []
        self._slots: dict[Condition, int] = {}
        self._conditions: list[Condition | None] = []
        self._inputs: list[tuple[Input, ...]] = []
        self._readers: list[dict[int, int]] = []
        self._predicates: dict[int, Predicate] = {}  # slots of conditions too wide for a table
        self._free: list[int] = []
        self._table = np.zeros(0, dtype=np.uint64)
        self._mask = np.zeros(0, dtype=np.uint64)
        self._truth = np.zeros(0, dtype=bool)  # as value, for tables (False for wide slots)
        #: Input -> slot -> its bit in that slot's mask.
        self._watchers: dict[Input, dict[int, int]] = {}
        self._arrays: dict[Input, tuple[np.ndarray, np.ndarray]] = {}
        #: An input read by many conditions: its bit per slot over the whole table (0 where
        #: it is not read), so that its change is one pass over the masks, not a gather.
        self._dense: dict[Input, np.ndarray] = {}
        #: Per dense input, the slots whose truth a change of it alone flips (the other inputs
        #: as they are now), and a slot that reads it in a table with its bit there (which
        #: tells what the input was): kept while it is the only input to change, so that an
        #: input flipping cycle after cycle updates the masks and nothing else.
        self._flips: dict[Input, tuple[np.ndarray, int, int]] = {}
        #: Truth of each ``done(...)`` input now.
        self._done: dict[Done, bool] = {}

    def __len__(self) -> int:
        return len(self._slots)

    def add(self, node_id: int, condition: Condition) -> int:
        """Node ``node_id`` reads ``condition``: its slot (compiled and evaluated if new)."""
        slot = self._slots.get(condition)
        if slot is None:
            slot = self._compile(condition)
        readers = self._readers[slot]
        readers[node_id] = readers.get(node_id, 0) + 1
        return slot

    def remove(self, node_id: int, slot: int) -> None:
        """Node ``node_id`` no longer reads the condition of ``slot`` (freed after the last)."""
        readers = self._readers[slot]
        count = readers.pop(node_id) - 1
        if count:
            readers[node_id] = count
        elif not readers:
            self._release(slot)

    def facts_changed(self, facts: Iterable[str]) -> set[int]:
        """Update the conditions reading ``facts`` (changed in the live set); the ids of the
        nodes whose condition's truth changed."""
        return self._inputs_changed({f: f in self._facts for f in facts if f in self._watchers})

    def retired_changed(self) -> set[int]:
        """Update the conditions reading ``done(...)`` after a retirement; the ids of the nodes
        whose condition's truth changed."""
        changed: dict[Input, bool] = {}
        for done, was in self._done.items():
            now = holds(done, self._facts, self._retired)
            if now != was:
                changed[done] = now
        return self._inputs_changed(changed)

    # ------------------------------------------------------------------------- inner

    def _compile(self, condition: Condition) -> int:
        inputs = inputs_of(condition)
        slot = self._free.pop() if self._free else self._new_slot()
        self._slots[condition] = slot
        self._conditions[slot] = condition
        self._inputs[slot] = inputs
        for key in inputs:
            if isinstance(key, Done) and key not in self._done:
                self._done[key] = holds(key, self._facts, self._retired)
        if len(inputs) > MAX_INPUTS:
            predicate = compile_condition(condition)
            self._predicates[slot] = predicate
            self._table[slot] = 0
            self._mask[slot] = 0
            self._truth[slot] = False
            self.value[slot] = predicate(self._facts, self._retired)
        else:
            mask = 0
            for i, key in enumerate(inputs):
                if self._input_holds(key):
                    mask |= 1 << i
            table = truth_table(condition, inputs)
            self._table[slot] = table
            self._mask[slot] = mask
            self.value[slot] = self._truth[slot] = bool(table >> mask & 1)
        wide = slot in self._predicates  # no mask: its bits stay 0 (and fit in a word)
        for i, key in enumerate(inputs):
            self._watchers.setdefault(key, {})[slot] = 0 if wide else 1 << i
            self._forget_arrays(key)
        return slot

    def _new_slot(self) -> int:
        slot = len(self.value)
        if slot == self._table.shape[0]:
            size = max(2 * slot, 64)
            self._dense.clear()
            self._table = np.concatenate([self._table, np.zeros(size - slot, np.uint64)])
            self._mask = np.concatenate([self._mask, np.zeros(size - slot, np.uint64)])
            self._truth = np.concatenate([self._truth, np.zeros(size - slot, bool)])
        self.value.append(False)
        self._conditions.append(None)
        self._inputs.append(())
        self._readers.append({})
        return slot

    def _release(self, slot: int) -> None:
        condition = self._conditions[slot]
        assert condition is not None
        del self._slots[condition]
        self._conditions[slot] = None
        self._predicates.pop(slot, None)
        for key in self._inputs[slot]:
            watchers = self._watchers[key]
            del watchers[slot]
            self._forget_arrays(key)
            if not watchers:
                del self._watchers[key]
                if isinstance(key, Done):
                    del self._done[key]
        self._inputs[slot] = ()
        self._free.append(slot)

    def _input_holds(self, key: Input) -> bool:
        if isinstance(key, str):
            return key in self._facts
        return self._done[key]

    def _forget_arrays(self, key: Input) -> None:
        self._arrays.pop(key, None)
        self._dense.pop(key, None)
        self._flips.pop(key, None)

    def _dense_bits(self, key: Input) -> np.ndarray | None:
        """The bits of ``key`` over the whole table if a quarter of the slots or more read it."""
        bits = self._dense.get(key)
        if bits is None:
            watchers = self._watchers[key]
            if 4 * len(watchers) < len(self.value):
                return None
            slots, slot_bits = self._watch_arrays(key)
            bits = self._dense[key] = np.zeros_like(self._mask)
            bits[slots] = slot_bits
        return bits

    def _watch_arrays(self, key: Input) -> tuple[np.ndarray, np.ndarray]:
        arrays = self._arrays.get(key)
        if arrays is None:
            watchers = self._watchers[key]
            slots = np.fromiter(watchers, dtype=np.int64, count=len(watchers))
            bits = np.fromiter(watchers.values(), dtype=np.uint64, count=len(watchers))
            arrays = self._arrays[key] = (slots, bits)
        return arrays

    def _inputs_changed(self, changed: Mapping[Input, bool]) -> set[int]:
        if not changed:
            return set()
        alone = next(iter(changed)) if len(changed) == 1 else None
        # what a change of one input flips depends on all the others: it is kept only for the
        # one that changes alone, again
        self._flips = {alone: self._flips[alone]} if alone in self._flips else {}
        flipped = None if alone is None else self._changed_alone(alone, changed[alone])
        if flipped is None:
            flipped = self._look_up(changed)
        value, readers, predicates = self.value, self._readers, self._predicates
        nodes: set[int] = set()
        if flipped.size:
            self._truth[flipped] = ~self._truth[flipped]
            for slot in flipped.tolist():
                value[slot] = not value[slot]
                nodes.update(readers[slot])
        if predicates:
            wide = {s for key in changed for s in self._watchers[key] if s in predicates}
            for slot in wide:
                now = predicates[slot](self._facts, self._retired)
                if now != value[slot]:
                    value[slot] = now
                    nodes.update(readers[slot])
        return nodes

    def _changed_alone(self, key: Input, now: bool) -> np.ndarray | None:
        """The slots flipped by a change of ``key`` alone, masks updated; ``None`` unless ``key``
        is dense. Its bit is the same in every table that reads it, so one tells whether it
        changed at all; a slot's truth flips with it where its table differs between the masks
        with and without the bit."""
        dense = self._dense_bits(key)
        if dense is None:
            return None
        mask = self._mask
        kept = self._flips.get(key)
        if kept is None:
            wide = self._predicates
            probe = next((w for w in self._watchers[key].items() if w[0] not in wide), None)
            if probe is None:
                return None
            table, one = self._table, np.uint64(1)
            on, off = table >> (mask | dense), table >> (mask & ~dense)
            kept = self._flips[key] = (np.flatnonzero((on ^ off) & one), *probe)
        flips, slot, bit = kept
        if bool(int(mask[slot]) & bit) == now:
            return flips[:0]  # reported, but it was so already
        if isinstance(key, Done):
            self._done[key] = now
        mask ^= dense  # every reader's bit was the other way
        return flips

    def _look_up(self, changed: Mapping[Input, bool]) -> np.ndarray:
        """Update the masks of the readers of ``changed``; the slots whose truth flipped."""
        touched: list[np.ndarray] = []
        whole = False  # a dense input changed: look the truth up over the whole table
        mask = self._mask
        for key, now in changed.items():
            if isinstance(key, Done):
                self._done[key] = now
            dense = self._dense_bits(key)
            if dense is not None:
                if now:
                    mask |= dense
                else:
                    mask &= ~dense
                whole = True
            else:
                slots, bits = self._watch_arrays(key)
                if now:
                    mask[slots] |= bits
                else:
                    mask[slots] &= ~bits
                touched.append(slots)
        if whole:
            truth = ((self._table >> mask) & np.uint64(1)).astype(bool)
            flipped: np.ndarray = np.flatnonzero(truth != self._truth)
            return flipped
        slots = _sorted_unique(np.concatenate(touched)) if len(touched) > 1 else touched[0]
        truth = ((self._table[slots] >> mask[slots]) & np.uint64(1)).astype(bool)
        return slots[truth != self._truth[slots]]


def _sorted_unique(slots: np.ndarray) -> np.ndarray:
    """The distinct values of a fresh 1-d array (sorted in place), in order: ``np.unique``'s
    result without its checks, and without the import of ``numpy.ma`` that its first call
    costs (~30 ms, inside the first cycle that reads two changed facts)."""
    slots.sort()
    keep = np.empty(slots.shape, dtype=bool)
    keep[:1] = True
    np.not_equal(slots[1:], slots[:-1], out=keep[1:])
    result: np.ndarray = slots[keep]
    return result

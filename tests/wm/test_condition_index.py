"""The compiled conditions (sas.wm.condition_index) against the plain evaluator."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.executive import Executive, ExecutiveConfig, run_until_done
from sas.executive.report import CycleReport
from sas.language.ast import (
    And,
    Atom,
    Compound,
    Condition,
    Const,
    Done,
    Not,
    Or,
    Term,
    TrueCond,
    Var,
)
from sas.ltm import ltm_from_text, term_str
from sas.testing import GeneratedTask, WorldEvent, apply_event, generated_tasks, world_events
from sas.testing.reference import plain_conditions
from sas.trace.format import cycle_line
from sas.wm.condition_index import MAX_INPUTS, ConditionIndex, _sorted_unique, inputs_of
from sas.wm.conditions import holds
from sas.world.symbolic import SymbolicWorld

FACTS = ("a", "b.c", "d", "e.f.g", "h", "i", "j", "k")
TASKS: tuple[Term, ...] = (
    Compound("t", (Const("left"), Const("1"))),
    Compound("t", (Const("right"), Const("1"))),
    Compound("t", (Const("left"), Const("2"))),
)


def _atom(fact: str) -> Atom:
    return Atom(tuple(Const(part) for part in fact.split(".")))


leaves = st.one_of(
    st.sampled_from(FACTS).map(_atom),
    st.just(Atom((Var("A"), Const("hand")))),  # never holds
    st.sampled_from(TASKS).map(Done),
    st.just(Done(Compound("t", (Var("A"), Const("1"))))),  # holds by unification
    st.just(TrueCond()),
)
conditions: st.SearchStrategy[Condition] = st.recursive(
    leaves,
    lambda inner: st.one_of(
        inner.map(Not),
        st.lists(inner, min_size=2, max_size=4).map(lambda c: And(tuple(c))),
        st.lists(inner, min_size=2, max_size=4).map(lambda c: Or(tuple(c))),
    ),
    max_leaves=12,
)


@dataclass(frozen=True)
class Flip:
    fact: str


@dataclass(frozen=True)
class Report:
    """A fact reported changed that did not change."""

    fact: str


@dataclass(frozen=True)
class Retire:
    task: Term


@dataclass(frozen=True)
class Drop:
    reader: int


@dataclass(frozen=True)
class Add:
    """A new reader of a condition (nodes 100, 101, ...)."""

    condition: Condition


Step = tuple[Flip | Report | Retire | Drop | Add, ...]

changes: st.SearchStrategy[list[Step]] = st.lists(
    st.one_of(
        st.lists(st.sampled_from(FACTS), min_size=1, max_size=3).map(
            lambda facts: [tuple(Flip(f) for f in facts)]
        ),
        # one fact flipping alone cycle after cycle (what it flips is kept apart by the index)
        st.tuples(st.sampled_from(FACTS), st.integers(2, 5)).map(
            lambda flicker: [(Flip(flicker[0]),)] * flicker[1]
        ),
        st.sampled_from(FACTS).map(lambda f: [(Report(f),)]),
        st.sampled_from(TASKS).map(lambda t: [(Retire(t),)]),
        st.integers(0, 39).map(lambda r: [(Drop(r),)]),
        conditions.map(lambda c: [(Add(c),)]),
    ),
    max_size=25,
).map(lambda runs: [step for run in runs for step in run])


@settings(max_examples=300)
@given(st.lists(conditions, min_size=1, max_size=40), changes, st.sets(st.sampled_from(FACTS)))
def test_truth_is_that_of_holds_and_only_changed_readers_are_handed_back(
    readers: list[Condition], steps: list[Step], start: set[str]
) -> None:
    """Up to 40 readers, so that a fact is often read by a quarter of the slots or more (the
    whole-table update, and the flips of one such fact alone known in advance) while others are
    read by a few (the gathered one); a fact reported changed that did not hands back none."""
    facts: set[str] = set(start)
    retired: dict[str, Term] = {}
    index = ConditionIndex(facts, retired)
    slots = {node: index.add(node, c) for node, c in enumerate(readers)}
    live = dict(enumerate(readers))
    for node, condition in live.items():
        assert index.value[slots[node]] == holds(condition, facts, retired)
    fresh = 99
    for step in steps:
        before = {node: holds(c, facts, retired) for node, c in live.items()}
        if isinstance(step[0], Drop):
            node = step[0].reader
            if node in live:
                index.remove(node, slots.pop(node))
                del live[node]
            continue
        if isinstance(step[0], Add):
            node = fresh = fresh + 1
            slots[node] = index.add(node, step[0].condition)
            live[node] = step[0].condition
            assert index.value[slots[node]] == holds(step[0].condition, facts, retired)
            continue
        if isinstance(step[0], Retire):
            retired[term_str(step[0].task)] = step[0].task
            touched = index.retired_changed()
        elif isinstance(step[0], Report):
            touched = index.facts_changed([step[0].fact])
        else:
            flipped = [f.fact for f in step if isinstance(f, Flip)]
            for fact in dict.fromkeys(flipped):
                facts.symmetric_difference_update({fact})
            touched = index.facts_changed(flipped)
        after = {node: holds(c, facts, retired) for node, c in live.items()}
        assert touched == {node for node in live if before[node] != after[node]}
        for node in live:
            assert index.value[slots[node]] == after[node], (live[node], facts, retired)
    assert len(index) == len(set(live.values()))


def test_a_condition_wider_than_a_table_is_evaluated_as_a_predicate() -> None:
    wide = And(tuple(_atom(f) for f in FACTS))
    assert len(inputs_of(wide)) > MAX_INPUTS
    facts: set[str] = set(FACTS[:-1])
    index = ConditionIndex(facts, {})
    slot = index.add(7, wide)
    assert index.value[slot] is False
    facts.add(FACTS[-1])
    assert index.facts_changed([FACTS[-1]]) == {7}
    assert index.value[slot] is True


def test_a_condition_reading_more_inputs_than_a_word_has_bits_is_still_followed() -> None:
    """A releaser of 70 facts (a machine-written task, say) is a predicate: its inputs' bits
    would not fit a 64-bit mask, and each fact it reads still updates it, however many other
    conditions read that fact."""
    names = [f"part{i}.fitted" for i in range(70)]
    wide = And(tuple(_atom(f) for f in names))
    facts: set[str] = set()
    index = ConditionIndex(facts, {})
    slot = index.add(1, wide)
    narrow = [index.add(10 + i, _atom(f)) for i, f in enumerate(names)]
    for name in names:
        facts.add(name)
        handed_back = index.facts_changed([name])
        assert 10 + names.index(name) in handed_back
        assert index.value[slot] is holds(wide, facts, {})
    assert index.value[slot] is True and all(index.value[s] for s in narrow)
    facts.discard(names[64])
    assert index.facts_changed([names[64]]) == {1, 74}
    assert index.value[slot] is False


def test_nodes_share_a_condition_and_it_is_freed_with_its_last_reader() -> None:
    index = ConditionIndex(set(), {})
    condition = Or((_atom("a"), Not(_atom("d"))))
    first, second = index.add(1, condition), index.add(2, condition)
    assert first == second and len(index) == 1
    index.remove(1, first)
    assert len(index) == 1
    index.remove(2, second)
    assert len(index) == 0


def _run(
    task: GeneratedTask, seed: int, events: list[WorldEvent]
) -> list[tuple[dict[str, object], object]]:
    """Per cycle: the trace line and the WM snapshot."""
    ltm = ltm_from_text(task.ltm_text, "<generated>")
    world = SymbolicWorld(task.scene, seed)
    executive = Executive(ltm, world, ExecutiveConfig(), task.task)
    pending = list(events)
    seen: list[tuple[dict[str, object], object]] = []

    def keep(report: CycleReport) -> None:
        seen.append((cycle_line(report), executive.wm.snapshot()))
        while pending and pending[0].time_s <= world.time_s():
            apply_event(world, pending.pop(0))

    run_until_done(executive, max_cycles=2_000, on_report=keep)
    return seen


@settings(max_examples=60)
@given(st.data(), generated_tasks(), st.integers(0, 2**16))
def test_the_executive_runs_as_with_the_plain_evaluator(
    data: st.DataObject, task: GeneratedTask, seed: int
) -> None:
    events = data.draw(world_events(task.plan.objects))
    compiled = _run(task, seed, events)
    with plain_conditions():
        plain = _run(task, seed, events)
    assert len(compiled) == len(plain)
    for cycle, (fast, reference) in enumerate(zip(compiled, plain, strict=True)):
        assert fast == reference, f"cycle {cycle} differs"


@given(st.lists(st.lists(st.integers(0, 40), min_size=1, max_size=6), min_size=2, max_size=5))
def test_the_touched_slots_are_those_np_unique_gives(parts: list[list[int]]) -> None:
    arrays = [np.array(part, dtype=np.int64) for part in parts]
    expected = np.unique(np.concatenate(arrays))
    found = _sorted_unique(np.concatenate(arrays))
    assert found.dtype == expected.dtype and found.tolist() == expected.tolist()

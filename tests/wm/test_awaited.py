"""Awaited depth: how many sibling steps wait on a step in a row."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from sas.language.ast import Condition
from sas.language.parser import parse_text
from sas.wm.awaited import Step, awaited_depths
from sas.wm.conditions import made_true


def _condition(text: str) -> Condition:
    schema = parse_text(f"schema(t, <>, {text}).").statements[0]
    return schema.postcondition


def _step(task: str, releaser: str, post: str) -> Step:
    term = parse_text(f"schema({task}, <>, true).").statements[0].head
    return Step(term, _condition(releaser), (_condition(post),))


def test_a_chain_of_waiting_steps_counts_back_from_its_end() -> None:
    steps = [
        _step("a", "true", "a.ok"),
        _step("b", "true", "b.ok"),
        _step("c", "a.ok", "c.ok"),
        _step("d", "a.ok & b.ok & c.ok", "d.ok"),
    ]
    assert awaited_depths(steps) == (2, 1, 1, 0)


def test_a_negated_atom_is_no_promise_and_done_is_no_wait() -> None:
    assert set(made_true(_condition("x.on & !y.on"))) == {"x.on"}
    steps = [
        _step("a", "true", "!y.on"),
        _step("b", "y.on", "b.ok"),
        _step("c", "done(a)", "c.ok"),
        _step("d", "true", "y.on"),
    ]
    assert awaited_depths(steps) == (0, 0, 0, 1)


def test_steps_waiting_on_each_other_end() -> None:
    steps = [_step("a", "b.ok", "a.ok"), _step("b", "a.ok", "b.ok")]
    assert all(d >= 1 for d in awaited_depths(steps))


@given(st.lists(st.sets(st.integers(0, 5), max_size=3), min_size=1, max_size=6))
def test_a_step_is_deeper_than_every_step_waiting_on_it(reads: list[set[int]]) -> None:
    """Step i makes s{i}.ok and reads s{j}.ok for j in reads[i], only from earlier steps (so
    the waits form no cycle)."""
    steps = [
        _step(
            f"s{i}",
            " & ".join(f"s{j}.ok" for j in sorted(r) if j < i) or "true",
            f"s{i}.ok",
        )
        for i, r in enumerate(reads)
    ]
    depths = awaited_depths(steps)
    for i, r in enumerate(reads):
        for j in r:
            if j < i:
                assert depths[j] > depths[i]
        if not any(i in r2 and i < k for k, r2 in enumerate(reads)):
            assert depths[i] == 0

"""Winner-takes-all contention over exclusive resources, with reasons."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from sas.contention import Candidate, Holder, HoldKind, Outcome, Resource, contend

ARMS = ("left", "right")
OBJECTS = ("pizza", "tomato", "oil")


def candidate(node: int, arm: str, objects: tuple[str, ...], e: float, task: str = "") -> Candidate:
    resources = (Resource.arm(arm), *(Resource.object(o) for o in objects))
    name = task or f"t{node}"
    return Candidate(node, name, arm, resources, e, (ARMS.index(arm), name, node))


def by_node(decisions: list) -> dict:  # type: ignore[type-arg]
    return {d.node_id: d for d in decisions}


def test_higher_emphasis_wins_the_shared_object_with_the_paper_reason() -> None:
    pour_tomato = candidate(1, "left", ("tomato", "pizza"), 2.31, "pour(tomato)")
    pour_oil = candidate(2, "right", ("oil", "pizza"), 1.07, "pour(oil)")
    decisions = by_node(contend([pour_oil, pour_tomato], {}))
    assert decisions[1].outcome is Outcome.WON
    assert decisions[1].reason == (
        "left: pour(tomato) won pizza over right: pour(oil), e=2.31 vs 1.07"
    )
    assert decisions[2].outcome is Outcome.WAITS
    assert decisions[2].rival_node == 1
    assert "lost pizza to left: pour(tomato)" in decisions[2].reason


def test_different_arms_and_objects_run_in_parallel() -> None:
    decisions = contend(
        [candidate(1, "left", ("tomato",), 1.0), candidate(2, "right", ("oil",), 1.0)], {}
    )
    assert all(d.won for d in decisions)
    assert all("uncontested" in d.reason for d in decisions)


def test_ties_are_broken_by_arm_order_then_task() -> None:
    left = candidate(5, "left", ("pizza",), 1.0, "b")
    right = candidate(1, "right", ("pizza",), 1.0, "a")
    assert by_node(contend([right, left], {}))[5].won
    first = candidate(7, "left", ("tomato",), 1.0, "a")
    second = candidate(3, "left", ("oil",), 1.0, "b")
    assert by_node(contend([second, first], {}))[7].won


def test_all_or_none() -> None:
    blocked = candidate(1, "left", ("tomato", "pizza"), 3.0)
    held = {Resource.object("pizza"): Holder(HoldKind.RUNNING, "right", 9, "pour(oil)")}
    other = candidate(2, "left", ("tomato",), 1.0)
    decisions = by_node(contend([blocked, other], held))
    assert not decisions[1].won
    assert decisions[1].reason.endswith("waits: pizza held by right: pour(oil)")
    assert decisions[2].won, "the blocked candidate must not keep the left arm or the tomato"


def test_an_object_in_a_hand_blocks_only_the_other_arm() -> None:
    held = {Resource.object("tomato"): Holder(HoldKind.HAND, "left")}
    decisions = by_node(
        contend(
            [candidate(1, "right", ("tomato",), 9.0), candidate(2, "left", ("tomato",), 1.0)],
            held,
        )
    )
    assert not decisions[1].won
    assert "tomato is in the left hand" in decisions[1].reason
    assert decisions[2].won


candidates = st.lists(
    st.tuples(
        st.sampled_from(ARMS),
        st.lists(st.sampled_from(OBJECTS), unique=True, max_size=2),
        st.floats(0.01, 100.0, allow_nan=False),
    ),
    max_size=8,
)


@given(candidates, st.lists(st.sampled_from(OBJECTS + ARMS), unique=True, max_size=2))
def test_grants_are_exclusive_greedy_and_explained(
    drawn: list[tuple[str, list[str], float]], busy: list[str]
) -> None:
    pool = [candidate(i, arm, tuple(objs), e) for i, (arm, objs, e) in enumerate(drawn)]
    held = {
        (Resource.arm(n) if n in ARMS else Resource.object(n)): Holder(
            HoldKind.RUNNING, "left", 99, "busy"
        )
        for n in busy
    }
    decisions = contend(pool, held)
    assert sorted(d.node_id for d in decisions) == list(range(len(pool)))
    granted: set[Resource] = set()
    for decision in decisions:
        mine = set(pool[decision.node_id].resources)
        if decision.won:
            assert not mine & granted, "a resource was granted twice"
            assert not mine & set(held), "a held resource was granted"
            granted |= mine
    for decision in decisions:
        if not decision.won:
            assert decision.resource in granted | set(held)
            assert decision.reason.startswith(f"{decision.arm}: t{decision.node_id} waits")
    ranked = sorted(pool, key=lambda c: (-c.emphasis, c.order))
    taken: set[Resource] = set(held)
    for c in ranked:
        expected = not set(c.resources) & taken
        assert by_node(decisions)[c.node_id].won == expected
        if expected:
            taken |= set(c.resources)


def test_decision_data_and_key() -> None:
    decision = contend([candidate(1, "left", ("pizza",), 1.5)], {})[0]
    data = decision.to_data()
    assert data["outcome"] == "won" and data["node"] == 1 and data["e"] == 1.5
    assert decision.key() == (1, Outcome.WON, None, None)
    assert str(Resource.arm("left")) == "left arm"
    assert str(Resource.choice(4)) == "alternatives #4"

"""The lower bound: the longest dependency chain and the total hold of a shared object."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from sas.experiment.lower_bound import Span, TaskNode, lower_bound


def _pizza_like() -> dict[int, TaskNode]:
    """root <- add(a) (take_a, pour_a) and add(b), released by a.used (take_b, pour_b)."""
    f = frozenset
    return {
        0: TaskNode(0, "root", None, f(), f({"a.used", "b.used"})),
        1: TaskNode(1, "add(a)", 0, f(), f({"a.used"})),
        2: TaskNode(2, "take(a)", 1, f({"left.hand.free"}), f({"left.a.taken"})),
        3: TaskNode(3, "pour(a)", 1, f({"left.a.taken"}), f({"a.used"})),
        4: TaskNode(4, "add(b)", 0, f({"a.used"}), f({"b.used"})),
        5: TaskNode(5, "take(b)", 4, f({"right.hand.free"}), f({"right.b.taken"})),
        6: TaskNode(6, "pour(b)", 4, f({"right.b.taken"}), f({"b.used"})),
        7: TaskNode(7, "place(a)", 1, f({"a.used", "left.a.taken"}), f({"left.hand.free"})),
        10: TaskNode(10, "seg(take(a),1)", 2, f(), f()),
        11: TaskNode(11, "seg(take(a),2)", 2, f(), f()),
        12: TaskNode(12, "seg(pour(a),1)", 3, f(), f()),
        13: TaskNode(13, "seg(take(b),1)", 5, f(), f()),
        14: TaskNode(14, "seg(pour(b),1)", 6, f(), f()),
        15: TaskNode(15, "seg(place(a),1)", 7, f(), f()),
    }


def test_the_chain_follows_releasers_and_segments_add_up_per_subtask() -> None:
    spans = [
        Span(10, "seg", 0.0, 1.0, True, ("a",)),
        Span(11, "seg", 1.0, 3.0, True, ("a",)),  # take(a): 3 s in two segments
        Span(13, "seg", 0.0, 2.0, True, ("b",)),  # take(b) ran early: no matter, 2 s
        Span(12, "seg", 5.0, 9.0, True, ("pizza",)),  # pour(a): 4 s (waiting is not counted)
        Span(15, "seg", 9.0, 14.0, True, ("a",)),  # place(a): not on a path to the goal
        Span(14, "seg", 9.0, 12.0, True, ("pizza",)),  # pour(b): 3 s
    ]
    bound = lower_bound(_pizza_like(), spans, 0, frozenset({"left.hand.free", "right.hand.free"}))
    assert bound.chain == ("take(a)", "pour(a)", "take(b)", "pour(b)")
    assert bound.chain_s == 3.0 + 4.0 + 2.0 + 3.0
    assert bound.held_object == "a" and bound.hold_s == 1.0 + 2.0 + 5.0
    assert bound.bound_s == 12.0


def test_a_fact_true_at_the_start_is_no_dependency() -> None:
    """place(a) gives the hand back, but take(b) needs no hand of the left arm's."""
    nodes = _pizza_like()
    spans = [Span(15, "seg", 0.0, 50.0, True, ()), Span(13, "seg", 0.0, 1.0, True, ())]
    bound = lower_bound(nodes, spans, 0, frozenset({"left.hand.free"}))
    assert bound.chain == ()  # nothing that ran makes a goal fact
    assert bound.chain_s == 0.0


@settings(max_examples=200)
@given(st.lists(st.floats(0.1, 20.0), min_size=1, max_size=8))
def test_a_sequence_of_subtasks_bounds_by_their_sum(durations: list[float]) -> None:
    """Subtask k needs the fact subtask k-1 makes: the chain is all of them; the hold of an
    object every subtask holds is their total too."""
    n = len(durations)
    nodes = {0: TaskNode(0, "root", None, frozenset(), frozenset({f"f{n - 1}"}))}
    spans = []
    t = 0.0
    for k, duration in enumerate(durations):
        reads = frozenset({f"f{k - 1}"}) if k else frozenset()
        nodes[k + 1] = TaskNode(k + 1, f"s{k}", 0, reads, frozenset({f"f{k}"}))
        spans.append(Span(k + 1, f"s{k}", t, t + duration, False, ("pizza",)))
        t += duration + 1.0
    bound = lower_bound(nodes, spans, 0, frozenset())
    assert abs(bound.chain_s - sum(durations)) < 1e-9
    assert bound.chain == tuple(f"s{k}" for k in range(n))
    assert abs(bound.hold_s - sum(durations)) < 1e-9
    assert bound.bound_s <= t  # never above the schedule's makespan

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
        Span(15, "seg", 9.0, 11.0, True, ("a",)),  # place(a): a shorter path (3 + 4 + 2 s)
        Span(14, "seg", 9.0, 12.0, True, ("pizza",)),  # pour(b): 3 s
    ]
    bound = lower_bound(_pizza_like(), spans, 0, frozenset({"left.hand.free", "right.hand.free"}))
    assert bound.chain == ("take(a)", "pour(a)", "take(b)", "pour(b)")
    assert bound.chain_s == 3.0 + 4.0 + 2.0 + 3.0
    assert bound.held_object == "pizza" and bound.hold_s == 4.0 + 3.0
    assert bound.bound_s == 12.0


def test_the_last_put_back_can_end_the_chain() -> None:
    spans = [
        Span(10, "seg", 0.0, 3.0, True, ("a",)),
        Span(12, "seg", 3.0, 7.0, True, ("pizza",)),
        Span(15, "seg", 7.0, 14.0, True, ("a",)),  # place(a): 7 s
        Span(13, "seg", 0.0, 1.0, True, ("b",)),
        Span(14, "seg", 7.0, 8.0, True, ("pizza",)),
    ]
    bound = lower_bound(_pizza_like(), spans, 0, frozenset({"left.hand.free", "right.hand.free"}))
    assert bound.chain == ("take(a)", "pour(a)", "place(a)")
    assert bound.chain_s == 14.0


def _one_arm(after_a: str) -> dict[int, TaskNode]:
    """Jobs add(a) and add(b) on the left arm (take, pour, place; the take reads the hand, the
    place gives it back) and add(c) on the right arm, released by ``after_a``."""
    f = frozenset
    nodes = {0: TaskNode(0, "root", None, f(), f({"a.used", "b.used", "c.used"}))}
    for k, (job, releaser) in enumerate((("a", ""), ("b", after_a))):
        base = 10 * (k + 1)
        reads = f({releaser}) if releaser else f()
        nodes[base] = TaskNode(base, f"add({job})", 0, reads, f({f"{job}.used"}))
        nodes[base + 1] = TaskNode(
            base + 1, f"take({job})", base, f({"left.hand.free"}), f({f"left.{job}.taken"})
        )
        nodes[base + 2] = TaskNode(
            base + 2, f"pour({job})", base, f({f"left.{job}.taken"}), f({f"{job}.used"})
        )
        nodes[base + 3] = TaskNode(
            base + 3, f"place({job})", base, f({f"{job}.used"}), f({"left.hand.free"})
        )
    nodes[30] = TaskNode(30, "add(c)", 0, f({"a.used"}), f({"c.used"}))
    return nodes


def test_a_capacity_orders_the_jobs_sharing_it() -> None:
    """The left hand is free at the start; add(b) waits for a.used, so only a-then-b can be:
    the chain is the left arm's whole sequence."""
    spans = [Span(n, f"s{n}", 0.0, 1.0 + n % 10, False, ()) for n in (11, 12, 13, 21, 22, 23)]
    bound = lower_bound(_one_arm("a.used"), spans, 0, frozenset({"left.hand.free"}))
    assert bound.chain == ("take(a)", "pour(a)", "place(a)", "take(b)", "pour(b)", "place(b)")
    assert bound.chain_s == 2 * (2.0 + 3.0 + 4.0)


def test_of_the_possible_orders_the_lightest_one_bounds() -> None:
    """a-then-b: the right arm's 10 s add(c) starts after pour(a), 2 s in (12 s); b-then-a: 5 s
    in (15 s). No schedule beats the better order."""
    spans = [Span(n, f"s{n}", 0.0, 1.0, False, ()) for n in (11, 12, 13, 21, 22, 23)]
    spans.append(Span(30, "c", 0.0, 10.0, False, ()))
    bound = lower_bound(_one_arm(""), spans, 0, frozenset({"left.hand.free"}))
    assert bound.chain == ("take(a)", "pour(a)", "add(c)")
    assert bound.chain_s == 12.0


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


@settings(max_examples=200)
@given(st.lists(st.floats(0.1, 10.0), min_size=7, max_size=7))
def test_one_arm_and_a_waiting_arm_bound_by_the_better_schedule(durations: list[float]) -> None:
    """Of the two schedules of the left arm (a then b, b then a; add(c) on the right arm as
    soon as a.used), the bound is the better makespan: no schedule beats it, one meets it."""
    ids = (11, 12, 13, 21, 22, 23, 30)
    d = dict(zip(ids, durations, strict=True))
    spans = [Span(n, f"s{n}", 0.0, d[n], False, ()) for n in ids]
    bound = lower_bound(_one_arm(""), spans, 0, frozenset({"left.hand.free"}))
    left = sum(d[n] for n in ids[:6])
    a_first = max(left, d[11] + d[12] + d[30])
    b_first = max(left, d[21] + d[22] + d[23] + d[11] + d[12] + d[30])
    assert abs(bound.bound_s - min(a_first, b_first)) < 1e-9


def test_an_object_held_by_several_jobs_orders_its_holders() -> None:
    """Two arms, no fact shared, both pour over the pizza: one pour waits for the other.
    a first: 1 + 5 + 2 = 8 s; b first: 4 + 2 + 5 = 11 s; the hold alone is 7 s."""
    f = frozenset
    nodes = {0: TaskNode(0, "root", None, f(), f({"a.used", "b.used"}))}
    for base, job, arm in ((10, "a", "left"), (20, "b", "right")):
        nodes[base] = TaskNode(base, f"add({job})", 0, f(), f({f"{job}.used"}))
        nodes[base + 1] = TaskNode(base + 1, f"take({job})", base, f(), f({f"{arm}.{job}.taken"}))
        nodes[base + 2] = TaskNode(
            base + 2, f"pour({job})", base, f({f"{arm}.{job}.taken"}), f({f"{job}.used"})
        )
    spans = [
        Span(11, "take", 0.0, 1.0, False, ("a",)),
        Span(12, "pour", 1.0, 6.0, False, ("pizza",)),
        Span(21, "take", 0.0, 4.0, False, ("b",)),
        Span(22, "pour", 6.0, 8.0, False, ("pizza",)),
    ]
    bound = lower_bound(nodes, spans, 0, frozenset())
    assert bound.chain == ("take(a)", "pour(a)", "pour(b)")
    assert bound.bound_s == 8.0 and bound.hold_s == 7.0

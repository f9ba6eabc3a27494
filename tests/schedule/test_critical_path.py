"""The critical path of the best order: capacities held now, and a job made to go first."""

from __future__ import annotations

import math
import warnings

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.schedule import Unit, critical_path
from sas.schedule.critical_path import MAX_ORDERS, ScheduleDegraded

f = frozenset


def _unit(
    uid: int, job: int, duration: float, needs: str = "", makes: str = "", holds: str = ""
) -> Unit:
    return Unit(
        uid,
        f"u{uid}",
        job,
        duration,
        f(needs.split()),
        f(makes.split()),
        f(holds.split()),
    )


def _two_pours() -> list[Unit]:
    """Two arms hold a bottle each (jobs 1 and 2) and must pour it on the pizza, then put it
    back; job 3, released by job 1's pour, needs job 2's arm (its hand is busy until job 2's
    put-back) and the pizza."""
    return [
        _unit(0, 1, 4.0, "l.a.taken", "a.used", "pizza"),
        _unit(1, 1, 3.0, "a.used", "l.free"),
        _unit(2, 2, 4.0, "r.b.taken", "b.used", "pizza"),
        _unit(3, 2, 3.0, "b.used", "r.free"),
        _unit(4, 3, 3.0, "a.used r.free", "r.c.taken"),
        _unit(5, 3, 4.0, "r.c.taken", "c.used", "pizza"),
    ]


def test_the_job_whose_arm_is_needed_next_goes_first() -> None:
    units = _two_pours()
    facts = f({"l.a.taken", "r.b.taken"})
    # b first: its put-back overlaps a's pour, so c starts as soon as a is poured.
    b_first = critical_path(units, facts, first={"pizza": 2})
    a_first = critical_path(units, facts, first={"pizza": 1})
    assert b_first is not None and a_first is not None
    assert b_first.length == 4.0 + 4.0 + 3.0 + 4.0
    assert a_first.length == 4.0 + 4.0 + 3.0 + 3.0 + 4.0
    assert critical_path(units, facts) == b_first


def test_a_hand_that_holds_a_bottle_now_is_handed_on_after_its_put_back() -> None:
    # Job 1 holds the left hand now (its put-back, 5 s, is still to come); job 2 takes it next.
    # Its own put-back makes the fact again, which must not make its take wait for itself.
    units = [
        _unit(0, 1, 5.0, "", "l.free"),
        _unit(1, 2, 1.0, "l.free", "l.b.taken"),
        _unit(2, 2, 1.0, "l.b.taken", "l.free"),
    ]
    chain = critical_path(units, f())
    assert chain is not None
    assert chain.units == (0, 1, 2)
    assert chain.length == 7.0


def test_a_job_that_cannot_go_first_gives_none() -> None:
    # Job 2's pour needs what job 1's pour makes: job 2 cannot hold the pizza first.
    units = [
        _unit(0, 1, 1.0, "", "a.used", "pizza"),
        _unit(1, 2, 1.0, "a.used", "b.used", "pizza"),
    ]
    assert critical_path(units, f(), first={"pizza": 2}) is None
    assert critical_path(units, f(), first={"pizza": 1}) is not None


@st.composite
def _jobs(draw: st.DrawFn) -> list[Unit]:
    """Up to four jobs of one or two units on two arms; each job may need what an earlier job
    makes, and its units may hold the pizza."""
    units: list[Unit] = []
    for job in range(draw(st.integers(1, 4))):
        arm = draw(st.sampled_from(("l", "r")))
        earlier = [f"j{k}.done" for k in range(job)]
        needs = draw(st.lists(st.sampled_from(earlier), max_size=2)) if earlier else []
        for step in range(draw(st.integers(1, 2))):
            last = step == 1
            units.append(
                Unit(
                    len(units),
                    f"j{job}s{step}",
                    job,
                    draw(st.floats(0.5, 5.0)),
                    f([*needs, f"{arm}.free"] if step == 0 else [f"j{job}.half"]),
                    f([f"j{job}.done", f"{arm}.free"] if last else [f"j{job}.half"]),
                    f(["pizza"] if draw(st.booleans()) else []),
                )
            )
    return units


@settings(deadline=None)
@given(_jobs())
def test_the_best_order_is_the_best_of_the_orders_each_job_starts(units: list[Unit]) -> None:
    facts = f({"l.free", "r.free"})
    best = critical_path(units, facts)
    assert best is not None
    holders = sorted({u.job for u in units if "pizza" in u.holds})
    if len(holders) < 2:
        return
    firsts = [critical_path(units, facts, first={"pizza": job}) for job in holders]
    assert min(c.length for c in firsts if c is not None) == best.length
    assert all(c is None or c.length >= best.length for c in firsts)


def test_beyond_max_orders_the_object_is_left_out_with_a_warning() -> None:
    def pours(jobs: int) -> list[Unit]:
        return [_unit(j, j, 1.0 + j, holds="pizza") for j in range(jobs)]

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        within = critical_path(pours(7), f())  # 7! = MAX_ORDERS orders: no warning
    assert within is not None and within.left_out == ()
    assert within.length == sum(1.0 + j for j in range(7))  # the pours one after another
    with pytest.warns(ScheduleDegraded, match="sharing of pizza is left out"):
        beyond = critical_path(pours(8), f())
    assert beyond is not None and beyond.left_out == ("pizza",)
    assert beyond.length == 8.0  # a weaker bound: the longest pour alone
    assert math.factorial(7) == MAX_ORDERS

"""Two-arm tasks in the LTM: which arguments are the arms, how many arms a task needs, and the
checks (two different arms; a run with too few arms refused at the two-arm task)."""

from __future__ import annotations

from sas.language.parser import parse_task
from sas.ltm import ltm_from_text
from sas.ltm.arm_checks import arm_shortage
from sas.ltm.checks import check
from sas.ltm.diagnostics import Diagnostic
from sas.ltm.loader import load_text

HEADER = "arms left, right.\nobjects cup, mat.\n"
LEAVES = (
    "schema(subtask(A,take,O), <>, A.O.taken).\n"
    "schema(subtask(A,put,O,T), <>, O.on.T, uses(T)).\n"
    "schema(subtask(both(A,B),handover,O), <>, B.O.taken).\n"
)


def findings(body: str) -> list[Diagnostic]:
    _, diagnostics = check(load_text(HEADER + LEAVES + body, "t.schema"))
    return [d for d in diagnostics if d.is_error]


def test_the_arms_of_a_two_arm_leaf_are_its_pair_leader_first() -> None:
    ltm = ltm_from_text(HEADER + LEAVES)
    assert ltm.arms_of(parse_task("subtask(both(right,left),handover,cup)")) == ("right", "left")
    assert ltm.arms_of(parse_task("subtask(left,take,cup)")) == ("left",)
    assert ltm.arm_of(parse_task("subtask(left,take,cup)")) == "left"
    assert ltm.has_two_arm_tasks
    assert not ltm_from_text(
        HEADER + "schema(subtask(A,take,O), <>, A.O.taken).\n"
    ).has_two_arm_tasks


def test_a_two_arm_leaf_does_not_match_a_one_arm_leaf_of_its_arity() -> None:
    ltm = ltm_from_text(HEADER + LEAVES)
    (method,) = ltm.methods(parse_task("subtask(both(A,B),handover,cup)"))
    assert method.schema.head.args[1].name == "handover"  # type: ignore[union-attr]


def test_arms_needed_takes_the_cheapest_method() -> None:
    ltm = ltm_from_text(
        HEADER
        + LEAVES
        + "schema(move(O,T), <(subtask(A,take,O), true),\n"
        + "    (subtask(A,put,O,T), A.O.taken)>, O.on.T).\n"
        + "schema(move(O,T), <(subtask(both(A,B),handover,O), true)>, O.on.T).\n"
        + "schema(pass(O), <(subtask(both(A,B),handover,O), true)>, O.on.mat).\n"
        + "schema(top, <(move(cup,mat), true), (pass(cup), true)>, cup.on.mat).\n"
    )
    assert ltm.arms_needed(parse_task("move(cup,mat)")) == 1
    assert ltm.arms_needed(parse_task("pass(cup)")) == 2
    assert ltm.arms_needed(parse_task("top")) == 2


def test_one_arm_twice_is_an_error_at_the_task() -> None:
    (error,) = findings("schema(t, <(subtask(both(X,X),handover,cup), true)>, cup.on.mat).\n")
    assert (error.line, error.column) == (6, 13)
    assert error.message == (
        "the two arms of subtask(both(X,X),handover,cup) must be different arms, not X twice"
    )
    (error,) = findings("schema(t, <(subtask(both(left,left),handover,cup), true)>, cup.on.mat).\n")
    assert "not left twice" in error.message


def test_a_pair_must_name_arms() -> None:
    errors = findings("schema(t, <(subtask(both(left,cup),handover,cup), true)>, cup.on.mat).\n")
    assert any(
        "'cup' in subtask(both(left,cup),handover,cup) is no arm" in e.message for e in errors
    )


def test_two_methods_of_one_head_are_alternatives_but_one_schema_twice_is_a_duplicate() -> None:
    alternatives = (
        "schema(move(O), <(subtask(A,take,O), true)>, O.on.mat).\n"
        "schema(move(P), <(subtask(both(A,B),handover,P), true)>, P.on.mat).\n"
    )
    assert findings(alternatives) == []
    (error,) = findings(alternatives + "schema(move(Q), <(subtask(B,take,Q), true)>, Q.on.mat).\n")
    assert error.message.startswith("duplicate schema head move(Q)") and error.line == 8


def test_a_one_arm_run_of_a_two_arm_task_is_impossible_at_its_two_arm_task() -> None:
    ltm = ltm_from_text(
        HEADER
        + LEAVES
        + "schema(top, <\n    (subtask(A,take,cup), true),\n"
        + "    (subtask(both(A,B),handover,cup), true)\n>, mat.on.cup).\n",
        "t.schema",
    )
    assert arm_shortage(ltm, parse_task("top"), ("left", "right")) is None
    shortage = arm_shortage(ltm, parse_task("top"), ("left",))
    assert shortage is not None
    assert (shortage.file, shortage.line, shortage.column) == ("t.schema", 8, 6)
    assert shortage.message == (
        "subtask(both(A,B),handover,cup) needs two arms, so top cannot run with 1 (left)"
    )
    direct = arm_shortage(ltm, parse_task("subtask(both(left,right),handover,cup)"), ("right",))
    assert direct is not None and "needs 2 arms; this run has 1 (right)" in direct.message


SEGMENT = "segment(subtask(both(left,right),handover,cup),1)"


def test_a_pair_primitive_runs_on_both_arms_of_its_both_arm() -> None:
    ltm = ltm_from_text(
        HEADER + LEAVES + f'primitive({SEGMENT}, pair, both(left,right), cup, "h.1").\n'
    )
    segment = parse_task(SEGMENT)
    assert ltm.arms_of(segment) == ("left", "right")
    assert ltm.objects_of(segment) == ("cup",)
    assert ltm.is_concrete(segment)


def test_a_pair_primitive_needs_two_different_arms_and_only_a_pair_names_two() -> None:
    def errors(arm: str, kind: str = "pair") -> list[str]:
        return [d.message for d in findings(f'primitive({SEGMENT}, {kind}, {arm}, cup, "h.1").\n')]

    assert errors("both(left,right)") == []
    assert any("its arm must be both(Leader,Follower), not left" in m for m in errors("left"))
    assert any("must be different arms, not left twice" in m for m in errors("both(left,left)"))
    assert any("unknown arm 'hand'" in m for m in errors("both(left,hand)"))
    assert any("only a pair primitive" in m for m in errors("both(left,right)", "noa"))

"""The LTM: methods (alternatives in file order), renaming apart, includes, concrete leaves."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.language.ast import BodyItem, Compound, Const, PrimitiveKind, Var
from sas.language.parser import parse_task
from sas.language.printer import body_item_str, condition_str, term_str
from sas.ltm import SchemaCheckError, load_ltm, ltm_from_text, unify
from sas.ltm.unify import variable_names

BASE = """
arms left, right.
objects pizza, tomato, oil.
schema(add(A,O), <(subtask(A,take,O), A.hand.free), (subtask(A,pour,O), A.O.taken)>, O.used).
schema(subtask(A,take,O), <>, A.O.taken).
schema(subtask(A,pour,O), <>, O.used, uses(pizza)).
"""


def texts(items: tuple[BodyItem, ...]) -> list[str]:
    return [body_item_str(item) for item in items]


def test_expand_binds_a_ground_task() -> None:
    ltm = ltm_from_text(BASE)
    assert texts(ltm.expand(parse_task("add(left,tomato)"))) == [
        "(subtask(left,take,tomato), left.hand.free)",
        "(subtask(left,pour,tomato), left.tomato.taken)",
    ]
    (method,) = ltm.methods(parse_task("add(left,tomato)"))
    assert method.bindings == {"A": Const("left"), "O": Const("tomato")}
    assert condition_str(method.postcondition) == "tomato.used"


def test_expand_keeps_a_partly_ground_task_open() -> None:
    ltm = ltm_from_text(BASE)
    assert texts(ltm.expand(parse_task("add(A,tomato)"))) == [
        "(subtask(A,take,tomato), A.hand.free)",
        "(subtask(A,pour,tomato), A.tomato.taken)",
    ]


def test_head_variables_are_renamed_apart_from_the_task() -> None:
    ltm = ltm_from_text(BASE)
    (method,) = ltm.methods(parse_task("add(O,A)"))
    assert term_str(method.head) == "add(O,A)"
    assert texts(method.body) == [
        "(subtask(O,take,A), O.hand.free)",
        "(subtask(O,pour,A), O.A.taken)",
    ]


def test_local_variables_are_renamed_apart_per_item() -> None:
    ltm = ltm_from_text(
        BASE + "schema(pizza(A_1), <(add(A,tomato), true), (add(A,oil), A.hand.free)>, true).\n"
    )
    (method,) = ltm.methods(parse_task("pizza(X)"))
    first, second = method.body
    assert first.task == parse_task("add(A_1,tomato)")
    assert second.task == parse_task("add(A_2,oil)")
    names_first = set(variable_names(first.task))
    names_second = set(variable_names(second.task)) | set(variable_names(second.releaser))
    assert names_first.isdisjoint(names_second)
    assert "X" not in names_first | names_second
    assert variable_names(second.task) == variable_names(second.releaser)


def test_local_renaming_avoids_the_tasks_variables() -> None:
    ltm = ltm_from_text(BASE + "schema(pizza(P), <(add(A,tomato), true)>, true).\n")
    (method,) = ltm.methods(parse_task("pizza(A_1)"))
    (item,) = method.body
    assert variable_names(item.task) != ["A_1"]
    assert variable_names(item.task)[0].startswith("A_1")


def test_alternative_methods_come_in_file_order_with_includes_first(tmp_path: Path) -> None:
    (tmp_path / "base.schema").write_text(
        BASE + "schema(add(A,oil), <(subtask(A,pour,oil), true)>, oil.used).\n", encoding="utf-8"
    )
    main = tmp_path / "main.schema"
    main.write_text(
        'schema(add(left,O), <(subtask(left,take,O), true)>, O.used).\ninclude "base.schema".\n'
        "schema(add(right,O), <(subtask(right,pour,O), true)>, O.used).\n",
        encoding="utf-8",
    )
    ltm = load_ltm(main)
    heads = [term_str(m.schema.head) for m in ltm.methods(parse_task("add(left,oil)"))]
    assert heads == ["add(left,O)", "add(A,O)", "add(A,oil)"]
    heads = [term_str(m.schema.head) for m in ltm.methods(parse_task("add(A,oil)"))]
    assert heads == ["add(left,O)", "add(A,O)", "add(A,oil)", "add(right,O)"]
    assert ltm.methods(parse_task("add(left,left,left)")) == ()
    assert ltm.methods(parse_task("fly")) == ()


def test_a_file_included_twice_or_in_a_cycle_is_read_once(tmp_path: Path) -> None:
    (tmp_path / "a.schema").write_text('include "b.schema".\n' + BASE, encoding="utf-8")
    (tmp_path / "b.schema").write_text('include "a.schema".\n', encoding="utf-8")
    ltm = load_ltm(tmp_path / "a.schema", tmp_path / "b.schema")
    assert len(ltm.schemas) == 3


def test_a_missing_include_is_an_error_at_the_include(tmp_path: Path) -> None:
    main = tmp_path / "main.schema"
    main.write_text('arms left.\n  include "nowhere.schema".\n', encoding="utf-8")
    with pytest.raises(SchemaCheckError) as caught:
        load_ltm(main)
    (diagnostic,) = caught.value.diagnostics
    assert (diagnostic.line, diagnostic.column) == (2, 3)
    assert "cannot read" in diagnostic.message


def test_concrete_leaves_arms_and_objects() -> None:
    ltm = ltm_from_text(
        BASE + 'primitive(seg(left,tomato,1), noa, left, tomato, "add_tomato/1").\n'
        'primitive(seg(A,O,2), grasp, A, O, "grasp").\n'
    )
    pour = parse_task("subtask(right,pour,oil)")
    assert ltm.is_concrete(pour)
    assert ltm.arm_of(pour) == "right"
    assert ltm.objects_of(pour) == ("oil", "pizza")
    assert not ltm.is_concrete(parse_task("add(left,oil)"))
    assert ltm.arm_of(parse_task("subtask(A,pour,oil)")) is None
    segment = parse_task("seg(left,tomato,1)")
    primitive = ltm.primitive(segment)
    assert primitive is not None and primitive.kind is PrimitiveKind.NOA
    assert ltm.is_concrete(segment) and ltm.arm_of(segment) == "left"
    assert ltm.objects_of(segment) == ("tomato",)
    bound = ltm.primitive(parse_task("seg(right,oil,2)"))
    assert bound is not None and (bound.arm, bound.target) == (Const("right"), Const("oil"))
    assert ltm.primitive(parse_task("seg(left,tomato,3)")) is None


def test_a_primitive_kept_per_task_is_the_one_looked_up_afresh() -> None:
    """LTM.primitive keeps its answer per task; a fresh look-up of each task (ground, with
    variables, none matching) gives the same, and asking again changes nothing."""
    ltm = ltm_from_text(
        BASE + 'primitive(seg(left,tomato,1), noa, left, tomato, "add_tomato/1").\n'
        'primitive(seg(A,O,2), grasp, A, O, "grasp").\n'
    )
    tasks = [
        parse_task(text)
        for text in ("seg(left,tomato,1)", "seg(right,oil,2)", "seg(A,O,2)", "seg(A,O,N)")
    ] + [parse_task("seg(left,tomato,3)"), parse_task("subtask(left,pour,oil)")]
    kept = [ltm.primitive(task) for task in tasks]
    assert kept[0] is not None and kept[-1] is None
    fresh = ltm_from_text(
        BASE + 'primitive(seg(left,tomato,1), noa, left, tomato, "add_tomato/1").\n'
        'primitive(seg(A,O,2), grasp, A, O, "grasp").\n'
    )
    for task, primitive in zip(tasks, kept, strict=True):
        assert ltm.primitive(task) is primitive
        assert fresh._find_primitive(task) == primitive
    assert ltm.arms == ("left", "right") and ltm.objects == ("pizza", "tomato", "oil")


def test_methods_leave_a_task_variable_bound_by_the_head() -> None:
    ltm = ltm_from_text(BASE + "schema(add(left,oil), <>, oil.used).\n")
    methods = ltm.methods(Compound("add", (Var("A"), Const("oil"))))
    assert [term_str(m.head) for m in methods] == ["add(A,oil)", "add(left,oil)"]


def test_head_variables_left_open_get_fresh_names_not_internal_ones() -> None:
    ltm = ltm_from_text(
        "schema(hold(A,f(X)), <(grab(A,X), true)>, true).\nschema(grab(A,X), <>, true).\n"
    )
    (method,) = ltm.methods(parse_task("hold(left,X)"))
    assert term_str(method.head) == "hold(left,f(X_))"
    assert method.bindings == {"A": Const("left"), "X": Var("X_")}
    assert texts(method.body) == ["(grab(left,X_), true)"]


@settings(max_examples=200)
@given(
    st.lists(
        st.one_of(
            st.sampled_from(["A", "O", "A_1", "X"]).map(Var),
            st.sampled_from(["left", "oil"]).map(Const),
        ),
        min_size=2,
        max_size=2,
    )
)
def test_methods_never_leak_internal_names_or_capture_task_variables(
    args: list[Var | Const],
) -> None:
    ltm = ltm_from_text(BASE + "schema(pair(A,A), <(add(A,B), true)>, true).\n")
    for functor in ("add", "pair"):
        task = Compound(functor, tuple(args))
        for method in ltm.methods(task):
            printed = [term_str(method.head), *texts(method.body)]
            assert not any("%" in text for text in printed)
            assert unify(method.schema.head, method.head) is not None
            task_names = set(variable_names(task))
            for item in method.body:
                local = set(variable_names(item.task)) - set(variable_names(method.head))
                assert local.isdisjoint(task_names)


def test_methods_kept_per_task_are_those_worked_out_afresh() -> None:
    """LTM.methods keeps its answer per task (ground, with variables, none matching); another
    LTM of the same text, asked once, gives equal methods."""
    texts_of = ("add(left,tomato)", "add(A,O)", "subtask(right,pour,oil)", "add(left,oil,x)")
    ltm, fresh = ltm_from_text(BASE), ltm_from_text(BASE)
    tasks = [parse_task(text) for text in texts_of]
    kept = [ltm.methods(task) for task in tasks]
    assert kept[0] and kept[1] and not kept[-1]
    for task, methods in zip(tasks, kept, strict=True):
        assert ltm.methods(task) is methods
        assert fresh.methods(task) == methods

"""One test per static check: a small bad file and the exact location of the finding."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.ltm import SchemaCheckError, load_ltm, ltm_from_text
from sas.ltm.checks import check
from sas.ltm.declared import scene_declared_facts
from sas.ltm.diagnostics import Diagnostic, Severity
from sas.ltm.loader import load_text
from sas.ltm.shapes import DEFAULT_DECLARED, AtomShape, ShapeIndex, declared_shapes
from sas.resources import shipped_ltm

HEADER = "arms left, right.\nobjects pizza, tomato.\n"


def findings(body: str) -> list[Diagnostic]:
    _, diagnostics = check(load_text(HEADER + body, "t.schema"))
    return diagnostics


def only(body: str) -> Diagnostic:
    (diagnostic,) = findings(body)
    return diagnostic


def located(diagnostic: Diagnostic) -> tuple[str, int, int]:
    return (diagnostic.severity.value, diagnostic.line, diagnostic.column)


def test_syntax_error_lists_expected_tokens() -> None:
    diagnostic = only("schema(a, <>, true)\nschema(b, <>, true).\n")
    assert located(diagnostic) == ("error", 4, 1)
    assert "unexpected 'schema'; expected '.'" in diagnostic.message


def test_unknown_subtask() -> None:
    diagnostic = only(
        "schema(add(A,O), <(subtask(A,take,O), true), (subtask(A,cut,O), true)>, true).\n"
        "schema(subtask(A,take,O), <>, A.O.taken).\n"
    )
    assert located(diagnostic) == ("error", 3, 47)
    assert diagnostic.message.startswith("unknown subtask subtask(A,cut,O)")


def test_unknown_subtask_in_done() -> None:
    diagnostic = only("schema(a, <(b, done(c))>, true).\nschema(b, <>, true).\n")
    assert located(diagnostic) == ("error", 3, 21)
    assert "unknown subtask c" in diagnostic.message


def test_arity_mismatch() -> None:
    diagnostic = only("schema(a, <(b(X,Y,Z), true)>, true).\nschema(b(X,Y), <>, true).\n")
    assert located(diagnostic) == ("error", 3, 13)
    assert diagnostic.message == ("arity mismatch: b is used with 3 argument(s) but defined with 2")


@pytest.mark.parametrize(
    ("body", "line", "column", "name"),
    [
        ("schema(a(X), <(b(X), Y.hand.free)>, true).\nschema(b(X), <>, true).\n", 3, 22, "Y"),
        ("schema(a(X), <(b(X), true)>, Z.ok).\nschema(b(X), <>, X.ok).\n", 3, 30, "Z"),
        ("schema(a(X), <>, true, uses(W)).\n", 3, 29, "W"),
        ('primitive(p(A), foa, A, B, "r").\n', 3, 25, "B"),
        ("schema(a(X), <(b(X), _.hand.free)>, true).\nschema(b(X), <>, true).\n", 3, 22, "_"),
    ],
)
def test_unbound_variable(body: str, line: int, column: int, name: str) -> None:
    diagnostic = only(body)
    assert located(diagnostic) == ("error", line, column)
    assert diagnostic.message.startswith(f"variable {name} is not bound")


def test_a_releaser_may_use_its_own_subtasks_local_variables() -> None:
    assert findings("schema(a, <(b(A), A.hand.free)>, true).\nschema(b(A), <>, true).\n") == []


def test_cyclic_decomposition() -> None:
    diagnostic = only(
        "schema(a(X), <(b(X), true)>, true).\n"
        "schema(b(X), <(c, true), (a(X), true)>, true).\n"
        "schema(c, <>, true).\n"
    )
    assert located(diagnostic) == ("error", 4, 27)
    assert diagnostic.message == "cyclic decomposition: a(X) -> b(X) -> a(X)"


def test_duplicate_heads_up_to_renaming() -> None:
    diagnostic = only(
        "schema(subtask(A,take,O), <>, true).\n"
        "schema(subtask(A,pour,O), <>, true).\n"
        "schema(subtask(B, take, P), <>, true).\n"
    )
    assert located(diagnostic) == ("error", 5, 8)
    assert diagnostic.message.startswith("duplicate schema head subtask(B,take,P)")
    assert "t.schema:3:8" in diagnostic.message


def test_repeated_variables_make_different_heads() -> None:
    assert findings("schema(f(X,X), <>, true).\nschema(f(X,Y), <>, true).\n") == []


def test_duplicate_primitives() -> None:
    diagnostic = only(
        'primitive(s(A), foa, A, pizza, "a").\nprimitive(s(B), noa, B, pizza, "b").\n'
    )
    assert located(diagnostic) == ("error", 4, 11)
    assert diagnostic.message.startswith("duplicate primitive head s(B)")


@pytest.mark.parametrize(
    ("body", "line", "column", "fragment"),
    [
        ("schema(a, <>, tomatoo.used).\n", 3, 15, "unknown arm or object 'tomatoo'"),
        ("schema(a, <>, true, uses(pizzza)).\n", 3, 26, "unknown object 'pizzza'"),
        ('primitive(p, foa, middle, pizza, "r").\n', 3, 19, "unknown arm 'middle'"),
        ('primitive(p, foa, left, plate, "r").\n', 3, 25, "unknown object 'plate'"),
        (
            "schema(a, <(add(left,tomatoo), true)>, true).\nschema(add(A,O), <>, true).\n",
            3,
            22,
            "unknown arm or object 'tomatoo' in subtask add(left,tomatoo)",
        ),
    ],
)
def test_unknown_arm_or_object(body: str, line: int, column: int, fragment: str) -> None:
    diagnostic = only(body)
    assert located(diagnostic) == ("error", line, column)
    assert fragment in diagnostic.message
    assert "(arms: left, right; objects: pizza, tomato)" in diagnostic.message


def test_a_name_cannot_be_both_an_arm_and_an_object() -> None:
    diagnostic = only("objects bowl,\n  left.\n")
    assert located(diagnostic) == ("error", 3, 1)
    assert diagnostic.message == "'left' is declared both as an arm and an object"


def test_without_declarations_names_are_not_checked() -> None:
    _, diagnostics = check(load_text("schema(a, <>, anything.goes, uses(x)).\n", "t.schema"))
    assert diagnostics == []


def test_postcondition_no_descendant_makes_true_is_a_warning() -> None:
    diagnostic = only(
        "schema(add(A,O), <(take(A,O), true)>, A.O.taken & O.used).\n"
        "schema(take(A,O), <>, A.O.taken).\n"
    )
    assert located(diagnostic) == ("warning", 3, 51)
    assert diagnostic.message == (
        "postcondition O.used of add(A,O): no descendant can make it true"
    )


def test_postcondition_made_true_deeper_down_or_by_one_disjunct_is_fine() -> None:
    assert (
        findings(
            "schema(a(X), <(b(X), true)>, X.used | X.gone).\n"
            "schema(b(X), <(c(X), true)>, X.used).\n"
            "schema(c(X), <>, X.used).\n"
        )
        == []
    )


def test_a_subtree_with_a_primitive_may_make_anything_true() -> None:
    assert (
        findings('schema(a, <(s, true)>, pizza.ready).\nprimitive(s, foa, left, pizza, "r").\n')
        == []
    )


def test_a_releaser_atom_no_postcondition_mentions_is_a_warning_at_the_atom() -> None:
    diagnostic = only(
        "schema(a, <(b(left), true), (b(right), left.tomato.takn)>, true).\n"
        "schema(b(A), <>, A.tomato.taken).\n"
    )
    assert located(diagnostic) == ("warning", 3, 40)
    assert diagnostic.message == (
        "nothing makes 'left.tomato.takn' true: no postcondition in the LTM mentions it and the "
        "scene does not declare it (declared: {A}.hand.free, {A}.{O}.taken; a typo?)"
    )


@pytest.mark.parametrize(
    "releaser",
    [
        "left.tomato.taken",  # a postcondition A.O.taken: its variables match anything
        "A.pizza.ready",  # ... and so do the releaser's own variables
        "!left.pizza.ready",  # negated atoms are looked up alike
        "right.hand.free",  # a world fact that holds at the start: no postcondition needed
        "right.pizza.taken",  # ... or one a default binding makes (holding)
    ],
)
def test_a_releaser_atom_some_postcondition_or_the_world_makes_true_is_fine(
    releaser: str,
) -> None:
    body = (
        f"schema(a, <(b(left), true), (b(A), {releaser})>, true).\n"
        "schema(b(A), <>, A.pizza.ready & A.tomato.taken).\n"
    )
    assert findings(body) == []


def test_a_releaser_may_wait_for_what_the_scene_declares() -> None:
    """The pizza scene binds ``{O}.used`` to poured_onto: a releaser may wait for it with no
    postcondition saying so; without that scene it is a warning listing what is declared."""
    body = "schema(a, <(b(left), true), (b(A), pizza.used)>, true).\nschema(b(A), <>, true).\n"
    declared = scene_declared_facts(shipped_ltm("pizza.scene.toml"))
    assert "{O}.used" in declared
    _, diagnostics = check(load_text(HEADER + body, "t.schema"), declared)
    assert diagnostics == []
    (warning,) = findings(body)
    assert located(warning)[0] == "warning" and "(declared: {A}.hand.free" in warning.message


def test_a_negated_releaser_typo_is_found_too() -> None:
    diagnostic = only("schema(a, <(b, !tomato.usde)>, true).\nschema(b, <>, true).\n")
    assert located(diagnostic) == ("warning", 3, 17)


_PARTS = st.one_of(st.none(), st.sampled_from(["left", "tomato", "taken", "used"]))
_SHAPES = st.integers(1, 4).flatmap(lambda n: st.tuples(*[_PARTS] * n))


@settings(max_examples=300)
@given(stored=st.lists(_SHAPES, max_size=12), query=_SHAPES)
def test_the_shape_index_answers_like_comparing_one_by_one(
    stored: list[AtomShape], query: AtomShape
) -> None:
    def matches(shape: AtomShape) -> bool:
        return len(shape) == len(query) and all(
            a is None or b is None or a == b for a, b in zip(shape, query, strict=True)
        )

    assert ShapeIndex(tuple(stored)).matches(query) == any(matches(s) for s in stored)


def test_long_atoms_fall_back_to_comparing_one_by_one() -> None:
    long = tuple(f"p{i}" for i in range(9))
    index = ShapeIndex((long,))
    assert index.matches((None, *long[1:]))
    assert not index.matches((*long[:-1], "other"))
    assert ShapeIndex(declared_shapes(DEFAULT_DECLARED)).matches(("left", "cup", "taken"))


def test_load_raises_with_all_diagnostics_and_keeps_warnings_on_success() -> None:
    with pytest.raises(SchemaCheckError) as caught:
        ltm_from_text(HEADER + "schema(a, <(b, true), (c, true)>, true).\n", "t.schema")
    assert [d.line for d in caught.value.diagnostics] == [3, 3]
    assert str(caught.value).startswith("t.schema:3:13: error: unknown subtask b")
    ltm = ltm_from_text(HEADER + "schema(a, <(b, true)>, tomato.used).\nschema(b, <>, true).\n")
    assert [d.severity for d in ltm.diagnostics] == [Severity.WARNING]


def test_diagnostic_shows_the_line_and_a_caret() -> None:
    diagnostic = only("schema(a, <>, true, uses(pizzza)).\n")
    assert str(diagnostic).splitlines() == [
        f"t.schema:3:26: error: {diagnostic.message}",
        "  schema(a, <>, true, uses(pizzza)).",
        "                           ^",
    ]


def test_shipped_pizza_is_clean() -> None:
    ltm = load_ltm(shipped_ltm("pizza.schema"))
    assert ltm.diagnostics == ()


def test_checks_scale_linearly_on_a_wide_and_deep_file() -> None:
    """Thousands of heads of one functor and a long chain check quickly (no blow-up)."""
    lines = [HEADER]
    for i in range(1500):
        lines.append(
            f"schema(chain_{i}(X), <(chain_{i + 1}(X), true), (leaf(X,k{i}), true)>, true)."
        )
        lines.append(f"schema(leaf(X,k{i}), <>, X.ok).")
    lines.append("schema(chain_1500(X), <>, true).")
    _, diagnostics = check(load_text("\n".join(lines), "big.schema"))
    assert diagnostics == []

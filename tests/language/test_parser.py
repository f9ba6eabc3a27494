"""The parser: Eq. (3) as written, every construct, positions, and located error messages."""

from __future__ import annotations

import pytest

from sas.language.ast import (
    And,
    ArmsDecl,
    Atom,
    BodyItem,
    Compound,
    Const,
    Done,
    Include,
    Not,
    ObjectsDecl,
    Or,
    Primitive,
    PrimitiveKind,
    Schema,
    Str,
    TrueCond,
    Var,
)
from sas.language.errors import SchemaSyntaxError
from sas.language.parser import KEYWORDS, MAX_NESTING, parse_task, parse_text
from sas.language.source import decode_source

EQ3 = (
    "schema(add(A,O), <(subtask(A,take,O), A.hand.free), (subtask(A,pour,O), A.O.taken)>, "
    "O.used).\n"
    "schema(subtask(A,take,O), <>, A.O.taken).\n"
)


def c(name: str) -> Const:
    return Const(name)


def v(name: str) -> Var:
    return Var(name)


def test_eq3_parses_as_written() -> None:
    add, take = parse_text(EQ3).statements
    assert add == Schema(
        Compound("add", (v("A"), v("O"))),
        (
            BodyItem(
                Compound("subtask", (v("A"), c("take"), v("O"))),
                Atom((v("A"), c("hand"), c("free"))),
            ),
            BodyItem(
                Compound("subtask", (v("A"), c("pour"), v("O"))),
                Atom((v("A"), v("O"), c("taken"))),
            ),
        ),
        Atom((v("O"), c("used"))),
    )
    assert isinstance(take, Schema) and take.is_leaf
    assert take.postcondition == Atom((v("A"), v("O"), c("taken")))


def test_declarations_include_primitive_and_uses() -> None:
    text = (
        'include "base.schema".\narms left, right.\nobjects pizza, tomato.\n'
        "schema(subtask(A,pour,O), <>, O.used, uses(pizza)).\n"
        'primitive(seg(left,tomato,1), noa, left, tomato, "add_tomato/1").\n'
    )
    include, arms, objects, pour, primitive = parse_text(text).statements
    assert include == Include("base.schema")
    assert arms == ArmsDecl(("left", "right"))
    assert objects == ObjectsDecl(("pizza", "tomato"))
    assert isinstance(pour, Schema) and pour.uses == (c("pizza"),)
    assert primitive == Primitive(
        Compound("seg", (c("left"), c("tomato"), c("1"))),
        PrimitiveKind.NOA,
        c("left"),
        c("tomato"),
        "add_tomato/1",
    )


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("true", TrueCond()),
        (
            "a.b | c.d & e.f",
            Or((Atom((c("a"), c("b"))), And((Atom((c("c"), c("d"))), Atom((c("e"), c("f"))))))),
        ),
        ("!a.b & c.d", And((Not(Atom((c("a"), c("b")))), Atom((c("c"), c("d")))))),
        ("!(a.b & c.d)", Not(And((Atom((c("a"), c("b"))), Atom((c("c"), c("d"))))))),
        (
            "(a.b | c.d) & e.f",
            And((Or((Atom((c("a"), c("b"))), Atom((c("c"), c("d"))))), Atom((c("e"), c("f"))))),
        ),
        (
            "a.b & c.d & e.f",
            And((Atom((c("a"), c("b"))), Atom((c("c"), c("d"))), Atom((c("e"), c("f"))))),
        ),
        ("done(seg(left,1))", Done(Compound("seg", (c("left"), c("1"))))),
        ("!!X.ok", Not(Not(Atom((v("X"), c("ok")))))),
    ],
)
def test_condition_precedence(text: str, expected: object) -> None:
    (schema,) = parse_text(f"schema(t, <>, {text}).").statements
    assert isinstance(schema, Schema)
    assert schema.postcondition == expected


def test_strings_unescape() -> None:
    (primitive,) = parse_text(r'primitive(p, foa, left, X, "a\"b\\c").').statements
    assert isinstance(primitive, Primitive)
    assert primitive.ref == 'a"b\\c'
    assert parse_task('f("x y")') == Compound("f", (Str("x y"),))


def test_spans_point_at_the_source() -> None:
    text = "% first\nschema(add(A,O),\n  <(take(A,O), A.hand.free)>,\n  O.used).\n"
    tree = parse_text(text, "f.schema")
    (schema,) = tree.statements
    assert isinstance(schema, Schema)
    assert schema.span is not None
    assert (schema.span.file, schema.span.line, schema.span.column) == ("f.schema", 2, 1)
    assert (schema.span.end_line, schema.span.end_column) == (4, 10)  # its final '.'
    item = schema.body[0]
    assert item.span is not None and (item.span.line, item.span.column) == (3, 4)
    releaser = item.releaser
    assert releaser.span is not None and (releaser.span.line, releaser.span.column) == (3, 16)
    assert (releaser.span.end_line, releaser.span.end_column) == (3, 26)
    assert [(cm.text, cm.span.line if cm.span else 0) for cm in tree.comments] == [(" first", 1)]


def test_spans_do_not_change_equality() -> None:
    compact = parse_text("schema(a(X),<(b(X),X.ok)>,true).").statements
    spread = parse_text("schema( a( X ) ,\n <\n (b(X), X.ok) > , true ) .").statements
    assert compact == spread


def error_of(text: str) -> SchemaSyntaxError:
    with pytest.raises(SchemaSyntaxError) as caught:
        parse_text(text, "bad.schema")
    return caught.value


@pytest.mark.parametrize(
    ("text", "line", "column", "fragment"),
    [
        ("schema(add(A), <>, true)", 1, 25, "expected '.'"),
        ("schema(Add(A), <>, true).", 1, 8, "expected a name"),
        (
            "foo.",
            1,
            1,
            "expected 'arms', 'include', 'objects', 'primitive', 'schema' or end of file",
        ),
        ("schema(a, <>, x.y).\n  @", 2, 3, "unexpected character '@'"),
        ("schema(a, <(b)>, true).", 1, 14, "unexpected ')'; expected ','"),
        ("schema(a, <>, x.y &).", 1, 20, "unexpected ')'"),
        ('primitive(p, walk, left, x, "r").', 1, 14, "primitive kind"),
        ("schema(a, <>, x.y &).", 1, 20, "expected '!', '(', 'done', 'true', a Variable or a name"),
        ("schema(Add(A), <>, true).", 1, 8, "start with a lowercase letter"),
    ],
)
def test_syntax_errors_are_located_with_expected_tokens(
    text: str, line: int, column: int, fragment: str
) -> None:
    error = error_of(text)
    assert (error.file, error.line, error.column) == ("bad.schema", line, column)
    assert fragment in error.message
    shown = str(error).splitlines()
    assert shown[0] == f"bad.schema:{line}:{column}: error: {error.message}"
    assert shown[1] == "  " + text.split("\n")[line - 1]
    assert shown[2] == "  " + " " * (column - 1) + "^"


@pytest.mark.parametrize("keyword", sorted(KEYWORDS))
def test_keywords_are_not_names(keyword: str) -> None:
    for text, column in (
        (f"schema(add(A,{keyword}), <>, true).", 14),
        (f"schema(t, <>, A.{keyword}).", 17),
        (f"arms left, {keyword}.", 12),
    ):
        error = error_of(text)
        assert error.message == f"'{keyword}' is a keyword and cannot be used as a name"
        assert (error.line, error.column) == (1, column)


@pytest.mark.parametrize(
    "deep",
    [
        "schema(t, <>, " + "(" * (MAX_NESTING + 1) + "x.y" + ")" * (MAX_NESTING + 1) + ").",
        "schema(t, <>, " + "!" * (MAX_NESTING + 1) + "x.y).",
        "schema(t, <>, done(" + "f(" * MAX_NESTING + "x" + ")" * MAX_NESTING + ")).",
        "schema(t, <>, " + "!(" * 40 + "x.y" + ")" * 40 + ").",
    ],
)
def test_nesting_limit_is_a_located_error(deep: str) -> None:
    error = error_of(deep)
    assert error.message == f"nesting deeper than {MAX_NESTING} levels"
    assert error.line == 1 and 1 <= error.column <= len(deep)


def test_nesting_just_under_the_limit_parses() -> None:
    depth = MAX_NESTING - 2
    text = "schema(t, <>, done(" + "f(" * depth + "x" + ")" * depth + ")).\n"
    text += "schema(u, <>, " + " & ".join(["!!x.y"] * 200) + ")."
    assert len(parse_text(text).statements) == 2


def test_non_utf8_bytes_give_a_located_error() -> None:
    data = "schema(a, <>, true).\nschema(bé, <>, ".encode() + b"\xff\xfe" + b" true)."
    with pytest.raises(SchemaSyntaxError) as caught:
        decode_source(data, "latin.schema")
    error = caught.value
    assert (error.line, error.column) == (2, 16)
    assert "not valid UTF-8 (byte 0xff)" in error.message


def test_parse_task() -> None:
    assert parse_task(" add(left,tomato) ") == Compound("add", (c("left"), c("tomato")))
    assert parse_task("pizza") == c("pizza")
    with pytest.raises(SchemaSyntaxError):
        parse_task("X")

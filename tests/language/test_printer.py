"""The canonical printer: print -> parse gives the same tree; formatting is idempotent."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from sas.language.ast import SchemaFile
from sas.language.parser import parse_text
from sas.language.printer import condition_str, format_file, statement_str, term_str
from sas.resources import shipped_ltm

from .strategies import conditions, schema_files, statements, terms


@settings(max_examples=300)
@given(schema_files)
def test_print_then_parse_gives_the_same_tree(tree: SchemaFile) -> None:
    assert parse_text(format_file(tree)).statements == tree.statements


@settings(max_examples=300)
@given(terms)
def test_terms_round_trip(term: object) -> None:
    text = f"schema(t, <>, done(f({term_str(term)})))."  # type: ignore[arg-type]
    (schema,) = parse_text(text).statements
    assert schema.postcondition.task.args == (term,)  # type: ignore[union-attr]


@settings(max_examples=300)
@given(conditions)
def test_conditions_round_trip(condition: object) -> None:
    (schema,) = parse_text(f"schema(t, <>, {condition_str(condition)}).").statements  # type: ignore[arg-type]
    assert schema.postcondition == condition  # type: ignore[union-attr]


layout = st.lists(
    st.tuples(
        st.sampled_from(["statement", "comment", "blank", "trailing"]),
        statements,
        st.text(alphabet="abc %\t", max_size=8),
    ),
    max_size=8,
)


def _messy_text(pieces: list[tuple[str, object, str]]) -> str:
    """A file with comments on their own lines, trailing comments, blank lines, odd spacing."""
    lines: list[str] = []
    for kind, statement, comment in pieces:
        printed = statement_str(statement)  # type: ignore[arg-type]
        if kind == "statement":
            lines.append(printed.replace(", ", " ,  ").replace("\n", "\n   "))
        elif kind == "comment":
            lines.append("%" + comment)
        elif kind == "blank":
            lines.extend(["", "  "])
        else:
            first, *rest = printed.split("\n")
            lines.append(first + " %" + comment + ("\n" + "\n".join(rest) if rest else ""))
    return "\n".join(lines)


@settings(max_examples=200)
@given(layout)
def test_fmt_is_idempotent_and_keeps_comments_and_meaning(
    pieces: list[tuple[str, object, str]],
) -> None:
    text = _messy_text(pieces)
    tree = parse_text(text)
    once = format_file(tree)
    twice = format_file(parse_text(once))
    assert once == twice
    again = parse_text(once)
    assert again.statements == tree.statements
    assert sorted(c.text for c in again.comments) == sorted(c.text for c in tree.comments)


def test_shipped_pizza_is_canonical() -> None:
    text = shipped_ltm("pizza.schema").read_text(encoding="utf-8")
    assert format_file(parse_text(text)) == text


def test_canonical_layout_of_eq3() -> None:
    tree = parse_text(
        "% eq3\nschema(add(A , O),<(subtask(A,take,O),A.hand.free),(subtask(A,pour,O),"
        "A.O.taken)>,O.used). % end\n\n\nschema(subtask(A,take,O),<>,A.O.taken)."
    )
    assert format_file(tree) == (
        "% eq3\n"
        "schema(add(A,O), <\n"
        "    (subtask(A,take,O), A.hand.free),\n"
        "    (subtask(A,pour,O), A.O.taken)\n"
        ">, O.used).  % end\n"
        "\n"
        "schema(subtask(A,take,O), <>, A.O.taken).\n"
    )

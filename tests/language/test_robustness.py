"""Broken input never crashes sas: only SasError subclasses, always located inside the file."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from sas.errors import SasError
from sas.language.errors import SchemaSyntaxError
from sas.language.parser import parse_text
from sas.language.source import decode_source
from sas.ltm import SchemaCheckError, ltm_from_text
from sas.resources import shipped_ltm

VALID = shipped_ltm("pizza.schema").read_text(encoding="utf-8") + (
    'primitive(seg(left,tomato,1), noa, left, tomato, "add_tomato/1").\n'
    "schema(chain, <(seg(left,tomato,1), done(subtask(left,take,tomato)) | !tomato.used)>,"
    " true).\n"
)
NOISE = [*'()<>,.!&|%"\\ \n\tAOXaz_019', "schema", "done(", "true", "é", "\x00", "\r"]


def assert_inside(text: str, line: int, column: int) -> None:
    lines = text.split("\n")
    assert 1 <= line <= len(lines), (line, len(lines))
    assert 1 <= column <= len(lines[line - 1]) + 1, (column, lines[line - 1])


def assert_fails_cleanly(text: str) -> None:
    try:
        ltm_from_text(text, "mutant.schema")
    except SchemaCheckError as error:
        assert error.diagnostics
        for diagnostic in error.diagnostics:
            assert diagnostic.file == "mutant.schema"
            assert_inside(text, diagnostic.line, diagnostic.column)
    except SasError:
        pass  # e.g. an include that cannot be read: reported without a location


mutations = st.lists(
    st.tuples(
        st.sampled_from(["delete", "insert", "replace"]),
        st.integers(min_value=0, max_value=len(VALID)),
        st.integers(min_value=1, max_value=6),
        st.sampled_from(NOISE),
    ),
    min_size=1,
    max_size=4,
)


@settings(max_examples=300)
@given(mutations)
def test_mutated_files_fail_only_with_located_sas_errors(
    edits: list[tuple[str, int, int, str]],
) -> None:
    text = VALID
    for kind, position, length, noise in edits:
        position = min(position, len(text))
        if kind == "delete":
            text = text[:position] + text[position + length :]
        elif kind == "insert":
            text = text[:position] + noise + text[position:]
        else:
            text = text[:position] + noise + text[position + length :]
    assert_fails_cleanly(text)


@settings(max_examples=300)
@given(st.binary(max_size=200))
def test_random_bytes_fail_only_with_located_sas_errors(data: bytes) -> None:
    try:
        text = decode_source(data, "bytes.schema")
    except SchemaSyntaxError as error:
        lines = data.split(b"\n")
        assert 1 <= error.line <= len(lines)
        return
    try:
        parse_text(text, "bytes.schema")
    except SchemaSyntaxError as error:
        assert_inside(text, error.line, error.column)
    assert_fails_cleanly(text)


@settings(max_examples=200)
@given(st.lists(st.sampled_from(NOISE), max_size=40))
def test_token_soup_fails_only_with_located_sas_errors(tokens: list[str]) -> None:
    assert_fails_cleanly("".join(tokens))

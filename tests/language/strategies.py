"""Hypothesis strategies for well-formed schema-language trees (spans left out)."""

from __future__ import annotations

from hypothesis import strategies as st

from sas.language.ast import (
    And,
    ArmsDecl,
    Atom,
    BodyItem,
    Compound,
    Condition,
    Const,
    Done,
    Include,
    Not,
    ObjectsDecl,
    Or,
    Primitive,
    PrimitiveKind,
    Schema,
    SchemaFile,
    Statement,
    Str,
    Term,
    TrueCond,
    Var,
)
from sas.language.parser import KEYWORDS

_LOWER = "abcdefghijklmnopqrstuvwxyz"
_TAIL = _LOWER + _LOWER.upper() + "0123456789_"


def _word(first: str, max_tail: int) -> st.SearchStrategy[str]:
    return st.builds(
        str.__add__, st.sampled_from(first), st.text(alphabet=_TAIL, max_size=max_tail)
    )


names = _word(_LOWER, 5).filter(lambda n: n not in KEYWORDS)
variable_names = _word(_LOWER.upper() + "_", 4)
numbers = st.integers(min_value=0, max_value=9999).map(str)
texts = st.text(
    alphabet=st.characters(blacklist_categories=("Cs",), blacklist_characters="\n"), max_size=12
)

constants = st.builds(Const, st.one_of(names, numbers))
variables_ = st.builds(Var, variable_names)
strings = st.builds(Str, texts)


def _compound(args: st.SearchStrategy[Term]) -> st.SearchStrategy[Compound]:
    return st.builds(Compound, names, st.lists(args, min_size=1, max_size=3).map(tuple))


terms: st.SearchStrategy[Term] = st.recursive(
    st.one_of(constants, variables_, strings), _compound, max_leaves=8
)
tasks: st.SearchStrategy[Const | Compound] = st.one_of(st.builds(Const, names), _compound(terms))

atoms = st.builds(
    Atom,
    st.lists(st.one_of(st.builds(Const, names), variables_), min_size=1, max_size=4).map(tuple),
)


def _compose(inner: st.SearchStrategy[Condition]) -> st.SearchStrategy[Condition]:
    operands = st.lists(inner, min_size=2, max_size=3).map(tuple)
    return st.one_of(st.builds(Not, inner), st.builds(And, operands), st.builds(Or, operands))


conditions: st.SearchStrategy[Condition] = st.recursive(
    st.one_of(st.just(TrueCond()), atoms, st.builds(Done, tasks)), _compose, max_leaves=8
)

body_items = st.builds(BodyItem, tasks, conditions)
schemas = st.builds(
    Schema,
    tasks,
    st.lists(body_items, max_size=3).map(tuple),
    conditions,
    st.lists(terms, max_size=2).map(tuple),
)
primitives = st.builds(Primitive, tasks, st.sampled_from(list(PrimitiveKind)), terms, terms, texts)
declarations = st.one_of(
    st.builds(ArmsDecl, st.lists(names, min_size=1, max_size=3).map(tuple)),
    st.builds(ObjectsDecl, st.lists(names, min_size=1, max_size=3).map(tuple)),
    st.builds(Include, texts),
)
statements: st.SearchStrategy[Statement] = st.one_of(schemas, primitives, declarations)
schema_files = st.builds(
    SchemaFile, st.just("<string>"), st.lists(statements, max_size=5).map(tuple)
)

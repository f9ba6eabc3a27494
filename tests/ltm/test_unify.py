"""Unification: the unifier makes both sides equal, is idempotent and most general."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.errors import SasError
from sas.language.ast import Atom, Compound, Const, Term, Var
from sas.language.parser import parse_task
from sas.ltm import ground_atom, substitute, term_str, unify
from sas.ltm.unify import is_ground, variable_names

small_names = st.sampled_from(["a", "b", "left", "tomato"])
small_vars = st.sampled_from(["X", "Y", "Z", "A"]).map(Var)
leaves = st.one_of(small_names.map(Const), small_vars)
terms: st.SearchStrategy[Term] = st.recursive(
    leaves,
    lambda inner: st.builds(
        Compound, st.sampled_from(["f", "g"]), st.lists(inner, min_size=1, max_size=3).map(tuple)
    ),
    max_leaves=6,
)
ground_terms: st.SearchStrategy[Term] = st.recursive(
    small_names.map(Const),
    lambda inner: st.builds(
        Compound, st.sampled_from(["f", "g"]), st.lists(inner, min_size=1, max_size=3).map(tuple)
    ),
    max_leaves=6,
)


@settings(max_examples=500)
@given(terms, terms)
def test_a_unifier_makes_both_sides_equal_and_is_idempotent(a: Term, b: Term) -> None:
    unifier = unify(a, b)
    if unifier is None:
        assert unify(b, a) is None
        return
    assert substitute(a, unifier) == substitute(b, unifier)
    for name, value in unifier.items():
        assert substitute(value, unifier) == value, name
    assert unify(b, a) is not None


@settings(max_examples=500)
@given(terms, st.data())
def test_unify_with_a_ground_instance_finds_that_instance(term: Term, data: st.DataObject) -> None:
    grounding = {name: data.draw(ground_terms) for name in variable_names(term)}
    instance = substitute(term, grounding)
    assert is_ground(instance)
    unifier = unify(term, instance)
    assert unifier is not None
    assert substitute(term, unifier) == instance
    for name in variable_names(term):
        assert unifier[name] == grounding[name]


@settings(max_examples=300)
@given(terms)
def test_a_renamed_term_unifies_by_a_renaming(term: Term) -> None:
    renaming = {name: Var(name + "_r") for name in variable_names(term)}
    unifier = unify(term, substitute(term, renaming))
    assert unifier is not None
    assert all(isinstance(value, Var) for value in unifier.values())
    assert unify(term, term) == {}


def test_occurs_check_and_clashes() -> None:
    assert unify(Var("X"), parse_task("f(X)")) is None
    assert unify(parse_task("f(X,X)"), parse_task("f(a,b)")) is None
    assert unify(parse_task("f(a)"), parse_task("f(a,b)")) is None
    assert unify(parse_task("f(a)"), parse_task("g(a)")) is None
    assert unify(parse_task('f("a")'), parse_task("f(a)")) is None


def test_bindings_are_extended_consistently() -> None:
    unifier = unify(parse_task("add(A,O)"), parse_task("add(left,O2)"), {"O2": Const("oil")})
    assert unifier == {"O2": Const("oil"), "A": Const("left"), "O": Const("oil")}
    assert unify(Var("A"), Const("right"), {"A": Const("left")}) is None


def test_anonymous_variable_matches_anything_and_binds_nothing() -> None:
    unifier = unify(parse_task("f(_,_)"), parse_task("f(a,b)"))
    assert unifier == {}


def test_ground_atom_and_term_str() -> None:
    atom = Atom((Const("left"), Const("tomato"), Const("taken")))
    assert ground_atom(atom) == "left.tomato.taken"
    with pytest.raises(SasError, match="unbound"):
        ground_atom(Atom((Var("A"), Const("hand"), Const("free"))))
    assert term_str(parse_task("subtask( left , take,tomato )")) == "subtask(left,take,tomato)"

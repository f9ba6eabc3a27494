"""Truth of releasers and postconditions."""

from __future__ import annotations

from sas.language.ast import And, Atom, Compound, Const, Done, Not, Or, TrueCond, Var
from sas.wm.conditions import atoms, holds, reads_done

FREE = Atom((Const("left"), Const("hand"), Const("free")))
USED = Atom((Const("tomato"), Const("used")))
TAKE = Compound("subtask", (Const("left"), Const("take"), Const("tomato")))


def test_atoms_and_connectives() -> None:
    facts = {"left.hand.free"}
    assert holds(TrueCond(), facts, {})
    assert holds(FREE, facts, {})
    assert not holds(USED, facts, {})
    assert holds(Not(USED), facts, {})
    assert not holds(And((FREE, USED)), facts, {})
    assert holds(Or((FREE, USED)), facts, {})
    assert sorted(atoms(And((FREE, Not(USED))))) == ["left.hand.free", "tomato.used"]


def test_atom_with_a_variable_never_holds() -> None:
    assert not holds(Atom((Var("A"), Const("hand"), Const("free"))), {"left.hand.free"}, {})


def test_done_by_ground_task_or_unification() -> None:
    retired = {"subtask(left,take,tomato)": TAKE}
    assert holds(Done(TAKE), set(), retired)
    open_arm = Compound("subtask", (Var("A"), Const("take"), Const("tomato")))
    assert holds(Done(open_arm), set(), retired)
    other = Compound("subtask", (Var("A"), Const("take"), Const("oil")))
    assert not holds(Done(other), set(), retired)
    assert reads_done(Not(Done(TAKE))) and not reads_done(FREE)

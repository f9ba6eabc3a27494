"""How long a chain of sibling steps waits on each step of a method: the *awaited depth*.

Top-down attention (paper Sec. II-B) gives a node its magnitude μ from where it sits in the
WM. sas adds one structural cue to that: a step that its siblings wait on is more relevant
than one nobody waits on, and the more steps wait behind it in a row, the more so. In the pizza,
``add(A,cheese)`` waits for ``tomato.used`` and ``add(A,basil)`` for the cheese and the oil, so
the tomato (two steps wait behind it in a row) weighs more than the oil (one step): an arm that
could start either takes the tomato first, without which the cheese and the basil cannot start.
The magnitude multiplies by ``AttentionConfig.awaited_gain`` per awaited step
(:func:`sas.attention.magnitude.magnitude`).

Step ``j`` waits on step ``i`` when ``j``'s releaser reads an atom that ``i``'s postcondition
makes true (a positive atom of it; ``!x`` is no promise to make ``x`` true): a wait on what the
step does in the world. A ``done(T)`` releaser is not counted: it orders the segments of one
learned skill, and counting it would make a skill's first segment outweigh the last segment of
a skill already half done, so an arm would leave a grasp half-way to start another reach. The
depth of a step is 0 when no sibling
waits on it, else one more than the deepest of those that do (steps that wait on each other
count each other once).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from sas.language.ast import Condition, Term
from sas.wm.conditions import atoms, facts_made


@dataclass(frozen=True)
class Step:
    """One body item of a method as the depth needs it: its task, its releaser, and the
    postconditions of the schemata (or primitives: none) that may carry it out."""

    task: Term
    releaser: Condition
    postconditions: tuple[Condition, ...]


def awaited_depths(steps: Sequence[Step]) -> tuple[int, ...]:
    """The awaited depth of every step (see the module docstring), in the order given."""
    makes = [facts_made(s.postconditions) for s in steps]
    reads = [frozenset(atoms(s.releaser)) for s in steps]
    readers: dict[str, list[int]] = {}
    for j, read in enumerate(reads):
        for atom in read:
            readers.setdefault(atom, []).append(j)
    waiters = [
        tuple(sorted({j for atom in made for j in readers.get(atom, ()) if j != i}))
        for i, made in enumerate(makes)
    ]
    known: dict[int, int] = {}

    def depth(i: int, path: frozenset[int]) -> tuple[int, bool]:
        """The depth of step i below ``path``, and whether a wait back into ``path`` was cut
        (steps waiting on each other), in which case it is not the step's own depth."""
        if i in known:
            return known[i], False
        cut = False
        deepest = -1
        for j in waiters[i]:
            if j in path:
                cut = True
                continue
            below, below_cut = depth(j, path | {i})
            deepest, cut = max(deepest, below), cut or below_cut
        if not cut:
            known[i] = deepest + 1
        return deepest + 1, cut

    return tuple(depth(i, frozenset())[0] for i in range(len(steps)))

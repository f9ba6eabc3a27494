"""The facts a MuJoCo world reports: the kitchen's physical facts (without those of the robot's
arms the world does not use) and the workable facts of its work areas.

The executive asks for them every control period and they rarely change, so each part is worked
out again only when what it reads changed, and the same set is returned while no part changed:
the kitchen's fact monitor returns the same physical set then, and :meth:`ReportedFacts.read`
tells by identity, without comparing sets (and so does the world's ``changes``).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from sas.arrays import FloatArray
from sas.sim.kitchen import KitchenSim
from sas.sim.work_areas import WorkAreas
from sas.world.workable import workable_facts

#: No facts: one set, so that a world without work areas reports the same workable facts.
_NO_FACTS: frozenset[str] = frozenset()


class ReportedFacts:
    """The facts of ``kitchen`` as a world of ``arms`` reports them (see the module docstring).

    ``objects`` are the kitchen's objects in the order of the places :meth:`read` is given,
    ``taken_from`` where each graspable object was last taken from (the world's own dictionary,
    which it updates), ``tolerance_m`` how far objects move before the workable facts are
    worked out again.
    """

    def __init__(
        self,
        kitchen: KitchenSim,
        arms: tuple[str, ...],
        work_areas: WorkAreas | None,
        objects: tuple[str, ...],
        taken_from: Mapping[str, FloatArray],
        tolerance_m: float,
    ) -> None:
        self._kitchen = kitchen
        self._arms = arms
        #: The prefixes of the facts of the robot's other arms, which the world leaves out.
        self._others = tuple(f"{arm}." for arm in kitchen.robot.arm_names if arm not in arms)
        self._work_areas = work_areas
        self._objects = objects
        self._object_index = {name: k for k, name in enumerate(objects)}
        self._taken_from = taken_from
        self._tolerance_m = tolerance_m
        #: The held objects, their places (rows) and the workable facts last worked out.
        self._workable_known: tuple[set[str], list[list[float]], frozenset[str]] | None = None
        #: The physical facts last asked and those of them that are not the other arms'.
        self._own_known: tuple[frozenset[str], frozenset[str]] | None = None
        #: The physical facts last asked and the objects they say are held.
        self._held_known: tuple[frozenset[str], set[str]] | None = None
        #: The physical and workable facts last asked and their union.
        self._facts_known: tuple[frozenset[str], frozenset[str], frozenset[str]] | None = None

    def read(self, places: list[list[float]]) -> frozenset[str]:
        """The facts, given the objects' places now (their rows, in Python floats: a list of
        the caller's that this may write into): the same set as last time while neither the
        physical nor the workable facts changed."""
        physical = self._kitchen.facts()
        if self._others:  # the other arms' facts left out, again only when the facts changed
            if self._own_known is None or self._own_known[0] is not physical:
                own = frozenset(f for f in physical if not f.startswith(self._others))
                self._own_known = (physical, own)
            physical = self._own_known[1]
        workable = self._workable(physical, places)
        last = self._facts_known
        if last is None or last[0] is not physical or last[1] is not workable:
            last = (physical, workable, physical | workable)
            self._facts_known = last
        return last[2]

    def _workable(self, physical: frozenset[str], places: list[list[float]]) -> frozenset[str]:
        """``A.O.workable`` (:mod:`sas.world.workable`) for the objects standing in an area
        that some arm does not work in (a held bottle, one ``physical`` says is taken: where it
        was taken from, where it goes back), so the executive knows which arm can do what
        before it asks; ``places`` are the objects' positions now (rows of a list of the caller's,
        replaced here by the held ones' places). Asked every control period, it is worked out
        again only when an object was taken or let go, or moved beyond the tolerance."""
        if self._work_areas is None:
            return _NO_FACTS
        if self._held_known is None or self._held_known[0] is not physical:
            held_in = self._kitchen.fact_bindings.hand_facts.held_in
            found = {match[1] for fact in physical if (match := held_in(fact)) is not None}
            self._held_known = (physical, found)
        held = self._held_known[1]
        for name in held:
            places[self._object_index[name]] = self._taken_from[name].tolist()
        last = self._workable_known
        if last is None or last[0] != held or self._beyond_tolerance(places, last[1]):
            areas = self._work_areas
            allowed = {
                name: [arm for arm in self._arms if not areas.refusal(arm, name, where)]
                for name, where in zip(self._objects, np.array(places), strict=True)
            }
            last = (held, places, workable_facts(allowed, self._arms))
            self._workable_known = last
        return last[2]

    def _beyond_tolerance(self, places: list[list[float]], before: list[list[float]]) -> bool:
        """Whether any coordinate of ``places`` is farther than the tolerance from the same of
        ``before`` (in Python floats: a few numbers, asked every control period)."""
        tolerance = self._tolerance_m
        for (x, y, z), (bx, by, bz) in zip(places, before, strict=True):
            if abs(x - bx) > tolerance or abs(y - by) > tolerance or abs(z - bz) > tolerance:
                return True
        return False

"""The facts of a physical state: every binding grounded on the world's arms, objects and
areas, tested now, or over time for a binding with ``for_s`` or ``latched``.

A world calls :meth:`FactMonitor.update` as its time advances (the MuJoCo kitchen after every
physics step, the teaching world at every sample) and :meth:`FactMonitor.facts` when it is
asked for its facts. A world may have some untimed bindings tested less often than it is asked
(``sampled``, every ``sample_period_s`` of the elapsed time, and when first asked): the MuJoCo
kitchen tests the relations between objects (``on``, ``inside``: tens of pairs) at 20 Hz,
which the executive, at 100 Hz, sees at most 50 ms late. The other untimed bindings whose
predicate reads only what the hands hold (``held``, ``hand_free``: :attr:`~sas.predicates.
library.Predicate.holding_only`) are tested again only when some arm's ``held_by`` changed.
A timed fact becomes true once its test has held for ``for_s`` without a break (measured by
the elapsed times ``update`` is given, with a nanosecond's slack for their rounding); a
latched one then stays true, another one is false again as soon as its test fails. A timed
test that holds only for an object in a hand (:attr:`~sas.predicates.library.Predicate.
held_role`: ``poured_onto``) is not asked while no hand holds it: it would fail.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass

from sas.predicates.binding import FactBinding, FactBindings
from sas.predicates.library import Params, RoleKind, Test
from sas.predicates.state import PhysicalState

#: Slack on ``for_s``: a sum of time steps may fall short of it by rounding.
TIME_SLACK_S = 1e-9


@dataclass(frozen=True)
class GroundFact:
    """A binding with every variable given a value: its fact and its roles' names."""

    fact: str
    binding: FactBinding
    of: Mapping[str, str]


def ground(
    bindings: FactBindings, arms: Iterable[str], objects: Iterable[str], areas: Iterable[str]
) -> tuple[GroundFact, ...]:
    """Every ground fact of ``bindings`` over these names (one object never fills two roles)."""
    domain = {
        RoleKind.ARM: tuple(arms),
        RoleKind.OBJECT: tuple(objects),
        RoleKind.AREA: tuple(areas),
    }
    found: list[GroundFact] = []
    for binding in bindings:
        kinds = binding.role_kinds()
        variables = binding.template.variables
        role_kind = dict(binding.predicate.roles)
        if any(not v and c not in domain[role_kind[r]] for r, v, c in binding.fillers):
            continue
        for values in itertools.product(*(domain[kinds[v]] for v in variables)):
            value_of = dict(zip(variables, values, strict=True))
            of = {role: value_of[v] if is_var else v for role, is_var, v in binding.fillers}
            objects_named = [of[r] for r, k in binding.predicate.roles if k is RoleKind.OBJECT]
            if len(set(objects_named)) == len(objects_named):
                found.append(GroundFact(binding.template.ground(value_of), binding, of))
    return tuple(found)


#: An untimed ground fact as the monitor asks it: fact, test, roles, parameters.
_Untimed = tuple[str, Test, Mapping[str, str], Params]


class FactMonitor:
    """The facts of one world's state over its run (see the module docstring)."""

    def __init__(
        self,
        bindings: FactBindings,
        arms: Iterable[str],
        objects: Iterable[str],
        areas: Iterable[str] = (),
        sampled: Callable[[FactBinding], bool] | None = None,
        sample_period_s: float = 0.0,
    ) -> None:
        arms = tuple(arms)
        self.ground_facts = ground(bindings, arms, objects, areas)
        # (fact, test, roles, parameters): asked every control step, so looked up once.
        instant: list[_Untimed] = []
        slow: list[_Untimed] = []
        by_holding: list[_Untimed] = []
        for g in self.ground_facts:
            if g.binding.timed:
                continue
            item = (g.fact, g.binding.predicate.test, g.of, g.binding.params)
            if sampled is not None and sample_period_s > 0.0 and sampled(g.binding):
                slow.append(item)
            elif g.binding.predicate.holding_only:
                by_holding.append(item)
            else:
                instant.append(item)
        self._instant = tuple(instant)
        self._sampled = tuple(slow)
        #: Those that read only what the hands hold: tested again when that changed.
        self._by_holding = tuple(by_holding)
        self._arms = arms
        self._holding: tuple[str | None, ...] | None = None
        self._holding_true: frozenset[str] = frozenset()
        self._sample_period_s = sample_period_s
        self._since_sample_s = 0.0
        self._sampled_true: frozenset[str] | None = None
        # (fact, test, roles, parameters, for_s, ground fact, the object a hand must hold for
        # the test to hold or None): looked up once too
        self._timed = tuple(
            (
                g.fact,
                g.binding.predicate.test,
                g.of,
                g.binding.params,
                g.binding.for_s,
                g,
                _held_object(g),
            )
            for g in self.ground_facts
            if g.binding.timed
        )
        #: The objects a hand must hold for a timed fact not latched yet to hold (None among
        #: them: one needs no hand): while no hand holds one and no fact's time runs, an
        #: update has nothing to do.
        self._awaited = {item[6] for item in self._timed}
        self._held_s: dict[str, float] = {}
        self._true: set[str] = set()
        #: ``_true`` as a frozenset, ``None`` once it changed (made again when next asked).
        self._true_now: frozenset[str] | None = frozenset()
        self._latched: set[str] = set()
        #: The parts of the facts last returned (instant, holding, sampled, timed) and their
        #: union: while no part changed, :meth:`facts` returns that same set (a world that
        #: reads the facts every period then sees at once, by identity, that none changed).
        self._facts_now: tuple[frozenset[str], ...] | None = None

    def update(self, state: PhysicalState, elapsed_s: float) -> list[GroundFact]:
        """Advance the timed facts by ``elapsed_s`` of ``state`` (and test the sampled ones if
        their period has passed); the timed facts that became true."""
        if self._sampled:
            self._since_sample_s += elapsed_s
            if self._since_sample_s >= self._sample_period_s - TIME_SLACK_S:
                found = self._test(self._sampled, state)
                if found != self._sampled_true:  # the same set kept while nothing changed
                    self._sampled_true = found
                self._since_sample_s = 0.0
        latched, true, held = self._latched, self._true, self._held_s
        # what the hands hold, read once for the tests that hold only for an object in a hand
        in_hands = set(map(state.held_by, state.arms))
        awaited = self._awaited
        if not held and None not in awaited and awaited.isdisjoint(in_hands):
            return []  # every test would fail before it started a time (most physics steps)
        became: list[GroundFact] = []
        for fact, test, of, params, for_s, item, needed in self._timed:
            if fact in latched:
                continue
            if (needed is not None and needed not in in_hands) or not test(state, of, params):
                if fact in held:  # the test broke off (a fact is true only while timed in held)
                    del held[fact]
                    if fact in true:
                        true.discard(fact)
                        self._true_now = None
                continue
            held_s = held.get(fact, 0.0) + elapsed_s
            held[fact] = held_s
            if held_s >= for_s - TIME_SLACK_S and fact not in true:
                true.add(fact)
                self._true_now = None
                became.append(item)
                if item.binding.latched:  # true from now on, never tested again
                    latched.add(fact)
                    del held[fact]
                    self._awaited = {i[6] for i in self._timed if i[0] not in latched}
        return became

    def resample(self) -> None:
        """Test the sampled bindings again when next asked: what a hand holds changed, and a
        relation read before it (``cup.on.mat`` false while the hand held the cup) would
        contradict the hand facts, read every time, for up to a sample period."""
        self._sampled_true = None

    def facts(self, state: PhysicalState) -> frozenset[str]:
        """The facts that hold now: the untimed ones tested on ``state``, the sampled and the
        timed ones as the last :meth:`update` left them (the same set as last time if none of
        them changed)."""
        sampled = self._sampled_true
        if sampled is None:
            sampled = self._sampled_true = self._test(self._sampled, state)
        if self._by_holding:
            holding = tuple(map(state.held_by, self._arms))
            if holding != self._holding:
                self._holding = holding
                self._holding_true = self._test(self._by_holding, state)
        instant = self._test(self._instant, state) if self._instant else frozenset()
        in_hands, timed = self._holding_true, self._true_now
        if timed is None:
            timed = self._true_now = frozenset(self._true)
        last = self._facts_now
        if (
            last is None
            or last[0] != instant
            or last[1] is not in_hands
            or last[2] is not sampled
            or last[3] is not timed
        ):
            last = (instant, in_hands, sampled, timed, instant.union(in_hands, sampled, timed))
            self._facts_now = last
        return last[4]

    @staticmethod
    def _test(items: tuple[_Untimed, ...], state: PhysicalState) -> frozenset[str]:
        return frozenset(fact for fact, test, of, params in items if test(state, of, params))


def _held_object(fact: GroundFact) -> str | None:
    """The object that some hand must hold for ``fact``'s test to hold (its predicate's
    :attr:`~sas.predicates.library.Predicate.held_role`), ``None`` if none must."""
    role = fact.binding.predicate.held_role
    return None if role is None else fact.of[role]

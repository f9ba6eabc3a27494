"""A scene's fact bindings: which predicate makes each fact shape true.

A scene file binds a fact shape (a dotted template whose ``{X}`` parts are variables) to a
predicate of :mod:`sas.predicates.library`, naming what fills each of its roles and giving its
parameters::

    [facts."{A}.{O}.taken"]
    predicate = "held"          # roles arm, object: filled by {A}, {O} in order

    [facts."{O}.used"]
    predicate = "poured_onto"
    onto = "pizza"              # a role given a constant; object is filled by {O}
    tilt_deg = 100.0            # the predicate's parameters
    for_s = 1.0                 # true once the test held this long without a break
    latched = true              # and true from then on

A role not given by a key is filled by the template's next variable not given to another role;
every variable must fill a role. ``for_s`` (default 0) and ``latched`` (default false) say how
the test's truth over time makes the fact (:mod:`sas.predicates.monitor`).

Two bindings have a meaning of their own for the executive, the checker, the invariants and the
fault injector (:class:`HandFacts`): the one whose predicate is ``held`` with both roles
variables says which fact means "arm A holds object O", and the one whose predicate is
``hand_free`` which fact means "arm A's hand is free".
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass, field

from sas.io.typed import Fields
from sas.predicates.library import PREDICATES, Predicate, RoleKind
from sas.predicates.template import DEFAULT_FACTS, NAME, VARIABLE, FactTemplate

#: The longest a binding may make a test wait (for_s), s.
MAX_FOR_S = 3600.0


@dataclass(frozen=True)
class FactBinding:
    """One fact shape bound to a predicate: each role's filler (a template variable or a
    constant name), the parameters, and how long the test must hold (``for_s``, ``latched``)."""

    template: FactTemplate
    predicate: Predicate
    fillers: tuple[tuple[str, bool, str], ...]  # (role, is a variable, variable or name)
    params: Mapping[str, float | None] = field(default_factory=dict)
    for_s: float = 0.0
    latched: bool = False

    @property
    def timed(self) -> bool:
        """Whether the fact depends on the test's history, not only on the state now."""
        return self.for_s > 0.0 or self.latched

    def filler(self, role: str) -> tuple[bool, str]:
        for name, is_variable, value in self.fillers:
            if name == role:
                return is_variable, value
        raise KeyError(role)

    def role_kinds(self) -> dict[str, RoleKind]:
        """Each template variable's kind (what it ranges over)."""
        kinds = dict(self.predicate.roles)
        return {value: kinds[role] for role, is_var, value in self.fillers if is_var}


@dataclass(frozen=True)
class HandFacts:
    """Which facts mean "arm A holds O" and "arm A's hand is free" (see the module docstring);
    either is ``None`` when the scene binds none."""

    holding: tuple[FactTemplate, str, str] | None = None  # template, arm variable, object variable
    free: tuple[FactTemplate, str] | None = None  # template, arm variable

    def holding_fact(self, arm: str, name: str) -> str | None:
        """The fact saying ``arm`` holds ``name``."""
        if self.holding is None:
            return None
        template, arm_var, object_var = self.holding
        return template.ground({arm_var: arm, object_var: name})

    def held_in(self, fact: str) -> tuple[str, str] | None:
        """(arm, object) if ``fact`` says an arm holds an object."""
        if self.holding is None:
            return None
        template, arm_var, object_var = self.holding
        values = template.match(fact)
        return None if values is None else (values[arm_var], values[object_var])

    def free_fact(self, arm: str) -> str | None:
        """The fact saying ``arm``'s hand is free."""
        if self.free is None:
            return None
        template, arm_var = self.free
        return template.ground({arm_var: arm})

    def is_free_fact(self, fact: str) -> bool:
        return self.free is not None and self.free[0].match(fact) is not None


@dataclass(frozen=True)
class FactBindings:
    """A scene's bindings, in the file's order."""

    bindings: tuple[FactBinding, ...] = ()

    def __iter__(self):  # type: ignore[no-untyped-def]
        return iter(self.bindings)

    def __len__(self) -> int:
        return len(self.bindings)

    @property
    def shapes(self) -> tuple[tuple[str | None, ...], ...]:
        """The fact shapes the bindings can make true (for the checker)."""
        return tuple(b.template.shape for b in self.bindings)

    @functools.cached_property
    def hand_facts(self) -> HandFacts:
        """The holding and free-hand facts of these bindings (worked out once: the executive
        and the worlds ask for them every cycle)."""
        holding: tuple[FactTemplate, str, str] | None = None
        free: tuple[FactTemplate, str] | None = None
        for binding in self.bindings:
            fillers = {role: (is_var, value) for role, is_var, value in binding.fillers}
            if binding.predicate.name == "held" and holding is None:
                (arm_var, arm), (obj_var, obj) = fillers["arm"], fillers["object"]
                if arm_var and obj_var:
                    holding = (binding.template, arm, obj)
            elif binding.predicate.name == "hand_free" and free is None:
                arm_var, arm = fillers["arm"]
                if arm_var:
                    free = (binding.template, arm)
        return HandFacts(holding, free)


def default_bindings() -> FactBindings:
    """The bindings of :data:`DEFAULT_FACTS`."""
    return read_bindings(
        Fields({"facts": DEFAULT_FACTS}, "the default fact bindings").table("facts")
    )


def bindings_to_data(bindings: FactBindings) -> dict[str, dict[str, object]]:
    """The bindings as the ``[facts]`` table's data (inverse of :func:`read_bindings`)."""
    data: dict[str, dict[str, object]] = {}
    for binding in bindings:
        table: dict[str, object] = {"predicate": binding.predicate.name}
        for role, is_variable, value in binding.fillers:
            table[role] = f"{{{value}}}" if is_variable else value
        table.update({k: v for k, v in binding.params.items() if v is not None})
        if binding.for_s:
            table["for_s"] = binding.for_s
        if binding.latched:
            table["latched"] = True
        data[binding.template.text] = table
    return data


def read_bindings(facts: Fields) -> FactBindings:
    """The bindings of a scene's ``[facts]`` table (every key checked: an unknown predicate,
    role or parameter is an :class:`~sas.errors.InputError` naming its key path and the valid
    names)."""
    bindings = []
    for text in list(facts.data):
        facts.has(text)
        spec = Fields(facts.data[text], facts.source, f"{facts.path or 'facts'}.{text!r}")
        bindings.append(_binding(str(text), spec))
    facts.done()
    return FactBindings(tuple(bindings))


def _binding(text: str, spec: Fields) -> FactBinding:
    try:
        template = FactTemplate.parse(text)
    except ValueError as error:
        raise spec.error(str(error)) from None
    name = spec.string("predicate", None, tuple(sorted(PREDICATES)))
    chosen = PREDICATES[name]
    given: dict[str, tuple[bool, str]] = {}
    for role, _ in chosen.roles:
        if spec.has(role):
            value = spec.string(role)
            variable = VARIABLE.fullmatch(value)
            if variable is not None:
                if variable.group(1) not in template.variables:
                    raise spec.error(f"{value} is not a variable of {text}", role)
                given[role] = (True, variable.group(1))
            elif NAME.fullmatch(value):
                given[role] = (False, value)
            else:
                raise spec.error(f"must be a name or a {{Variable}} of {text}, not {value!r}", role)
    params: dict[str, float | None] = chosen.defaults()
    for parameter in chosen.parameters:
        if spec.has(parameter.name):
            params[parameter.name] = spec.number(
                parameter.name, None, parameter.low, parameter.high
            )
    for_s = spec.number("for_s", 0.0, 0.0, MAX_FOR_S)
    latched = spec.flag("latched", False)
    spec.done()
    left = [v for v in template.variables if (True, v) not in given.values()]
    for role, _ in chosen.roles:
        if role not in given and left:
            given[role] = (True, left.pop(0))
    missing = [role for role, _ in chosen.roles if role not in given]
    if missing:
        roles = ", ".join(chosen.role_names)
        raise spec.error(f"predicate {name} (roles {roles}): nothing fills {', '.join(missing)}")
    if left:
        raise spec.error(
            f"variable {{{left[0]}}} fills no role of {name} ({', '.join(chosen.role_names)})"
        )
    kinds: dict[str, RoleKind] = {}
    for role, kind in chosen.roles:
        is_var, value = given[role]
        if is_var and kinds.setdefault(value, kind) is not kind:
            raise spec.error(f"variable {{{value}}} fills roles of different kinds")
    fillers = tuple((role, *given[role]) for role in chosen.role_names)
    return FactBinding(template, chosen, fillers, params, for_s, latched)

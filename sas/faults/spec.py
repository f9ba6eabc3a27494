"""Faults as data: what goes wrong, to what, and when (world time, seconds).

Five kinds, after the ways a pizza run can go wrong in a kitchen:

* ``object_moved(obj, at_s, to)``: someone moves ``obj`` to ``to`` (metres, shape (3,)), e.g.
  while an arm reaches for it; the executive re-targets the reach online;
* ``object_dropped(obj, at_s)``: ``obj`` slips from the hand holding it, at the first moment
  from ``at_s`` on that a hand holds it ("in transit"); it lies where it fell;
* ``arm_disabled(arm, at_s)``: ``arm`` breaks down: its running behaviour fails, and so does
  every later one;
* ``unreachable(obj)``: no arm can reach ``obj`` (out of the workspace, IK fails), from the
  start: every behaviour that has to go to it fails;
* ``object_removed(obj, at_s)``: ``obj`` leaves the scene (out of a hand if one held it): every
  behaviour that needs it fails, and the world no longer reports it.

A fault is written the same way on the command line, ``object_moved(tomato, 2.5, 0.45,
0.30, 0.75)`` or ``arm_disabled(left, 4)`` (:func:`parse_fault`, :func:`fault_str`).
"""

from __future__ import annotations

import enum
import math
import re
from dataclasses import dataclass

from sas.errors import InputError


class FaultKind(enum.Enum):
    """The kinds of fault, by the name they are written with."""

    OBJECT_MOVED = "object_moved"
    OBJECT_DROPPED = "object_dropped"
    ARM_DISABLED = "arm_disabled"
    UNREACHABLE = "unreachable"
    OBJECT_REMOVED = "object_removed"


@dataclass(frozen=True)
class ObjectMoved:
    """At ``at_s``, ``obj`` is moved to ``to_m`` (metres) unless a hand holds it."""

    obj: str
    at_s: float
    to_m: tuple[float, float, float]

    @property
    def kind(self) -> FaultKind:
        return FaultKind.OBJECT_MOVED


@dataclass(frozen=True)
class ObjectDropped:
    """From ``at_s`` on, the first time a hand holds ``obj``, it slips out of it."""

    obj: str
    at_s: float

    @property
    def kind(self) -> FaultKind:
        return FaultKind.OBJECT_DROPPED


@dataclass(frozen=True)
class ArmDisabled:
    """At ``at_s``, ``arm`` stops working for the rest of the run."""

    arm: str
    at_s: float

    @property
    def kind(self) -> FaultKind:
        return FaultKind.ARM_DISABLED


@dataclass(frozen=True)
class Unreachable:
    """No arm reaches ``obj``: every behaviour that must go to it fails (IK fails)."""

    obj: str

    @property
    def kind(self) -> FaultKind:
        return FaultKind.UNREACHABLE

    @property
    def at_s(self) -> float:
        """In force from the start."""
        return 0.0


@dataclass(frozen=True)
class ObjectRemoved:
    """At ``at_s``, ``obj`` leaves the scene for good."""

    obj: str
    at_s: float

    @property
    def kind(self) -> FaultKind:
        return FaultKind.OBJECT_REMOVED


Fault = ObjectMoved | ObjectDropped | ArmDisabled | Unreachable | ObjectRemoved


def _time(at_s: float) -> float:
    value = float(at_s)
    if not math.isfinite(value) or value < 0.0:
        raise InputError(f"a fault time must be a finite number of seconds >= 0, not {at_s}")
    return value


def _name(name: str, what: str) -> str:
    if not re.fullmatch(r"[a-z][A-Za-z0-9_]*", name):
        raise InputError(f"{what} must be a name like tomato or left, not {name!r}")
    return name


def object_moved(obj: str, at_s: float, to: tuple[float, float, float]) -> ObjectMoved:
    """``obj`` moved to ``to`` (metres, shape (3,)) at ``at_s``."""
    values = tuple(float(v) for v in to)
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise InputError(f"object_moved needs a finite position x, y, z in metres, not {to}")
    x, y, z = values
    return ObjectMoved(_name(obj, "an object"), _time(at_s), (x, y, z))


def object_dropped(obj: str, at_s: float) -> ObjectDropped:
    """``obj`` slips from its hand, the first time one holds it from ``at_s`` on."""
    return ObjectDropped(_name(obj, "an object"), _time(at_s))


def arm_disabled(arm: str, at_s: float) -> ArmDisabled:
    """``arm`` breaks down at ``at_s``."""
    return ArmDisabled(_name(arm, "an arm"), _time(at_s))


def unreachable(obj: str) -> Unreachable:
    """``obj`` lies out of every arm's workspace."""
    return Unreachable(_name(obj, "an object"))


def object_removed(obj: str, at_s: float) -> ObjectRemoved:
    """``obj`` leaves the scene at ``at_s``."""
    return ObjectRemoved(_name(obj, "an object"), _time(at_s))


#: How each kind is written: its arguments after the name.
SIGNATURES: dict[FaultKind, str] = {
    FaultKind.OBJECT_MOVED: "object_moved(OBJ, AT_S, X, Y, Z)",
    FaultKind.OBJECT_DROPPED: "object_dropped(OBJ, AT_S)",
    FaultKind.ARM_DISABLED: "arm_disabled(ARM, AT_S)",
    FaultKind.UNREACHABLE: "unreachable(OBJ)",
    FaultKind.OBJECT_REMOVED: "object_removed(OBJ, AT_S)",
}


def parse_fault(text: str) -> Fault:
    """The fault written in ``text``, e.g. ``arm_disabled(left, 4.0)``; InputError if malformed."""
    match = re.fullmatch(r"\s*([a-z_]+)\s*\(([^()]*)\)\s*", text)
    usage = "; ".join(SIGNATURES.values())
    if match is None:
        raise InputError(f"not a fault: {text!r} (write one of: {usage})")
    try:
        kind = FaultKind(match.group(1))
    except ValueError:
        raise InputError(f"unknown fault {match.group(1)!r} (faults: {usage})") from None
    args = [a.strip() for a in match.group(2).split(",")] if match.group(2).strip() else []
    wanted = SIGNATURES[kind].count(",") + 1
    if len(args) != wanted:
        raise InputError(f"{kind.value} takes {wanted} argument(s): {SIGNATURES[kind]}")
    try:
        numbers = [float(a) for a in args[1:]]
    except ValueError:
        raise InputError(f"{text!r}: times and positions must be numbers") from None
    if kind is FaultKind.OBJECT_MOVED:
        return object_moved(args[0], numbers[0], (numbers[1], numbers[2], numbers[3]))
    if kind is FaultKind.OBJECT_DROPPED:
        return object_dropped(args[0], numbers[0])
    if kind is FaultKind.ARM_DISABLED:
        return arm_disabled(args[0], numbers[0])
    if kind is FaultKind.OBJECT_REMOVED:
        return object_removed(args[0], numbers[0])
    return unreachable(args[0])


def fault_str(fault: Fault) -> str:
    """``fault`` written as :func:`parse_fault` reads it."""
    if isinstance(fault, ObjectMoved):
        x, y, z = fault.to_m
        return f"object_moved({fault.obj}, {fault.at_s!r}, {x!r}, {y!r}, {z!r})"
    if isinstance(fault, ArmDisabled):
        return f"arm_disabled({fault.arm}, {fault.at_s!r})"
    if isinstance(fault, Unreachable):
        return f"unreachable({fault.obj})"
    return f"{fault.kind.value}({fault.obj}, {fault.at_s!r})"

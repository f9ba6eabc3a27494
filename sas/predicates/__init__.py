"""Facts declared, not hard-coded: a library of predicates over a physical state, and the
bindings of a scene's fact shapes to them (``{A}.{O}.taken`` is ``held(arm={A}, object={O})``).

The same library is evaluated by every world that has a physical state (the MuJoCo kitchen on
its physics, the teaching world on the demonstrated hand and the objects it moves), so that a
task's facts mean the same thing wherever they are read.
"""

from sas.predicates.binding import FactBinding, FactBindings, FactTemplate, HandFacts, read_bindings
from sas.predicates.library import PREDICATES, Predicate, predicate, register_predicate
from sas.predicates.monitor import FactMonitor
from sas.predicates.state import Geometry, PhysicalState, Region, ShapeKind, Snapshot

__all__ = [
    "PREDICATES",
    "FactBinding",
    "FactBindings",
    "FactMonitor",
    "FactTemplate",
    "Geometry",
    "HandFacts",
    "PhysicalState",
    "Predicate",
    "Region",
    "ShapeKind",
    "Snapshot",
    "predicate",
    "read_bindings",
    "register_predicate",
]

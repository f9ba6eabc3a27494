"""Faults injectable by name and time into any world, and the recovery they call for.

:mod:`sas.faults.spec` (faults as data), :mod:`sas.faults.injector` (a World decorator that makes
them happen), :mod:`sas.faults.actuator` (their physical side, per world),
:mod:`sas.faults.recovery` (online re-targeting) and :mod:`sas.faults.supervisor` (a run that
always ends: done, failed with reasons, or hung by a watchdog).
"""

from sas.faults.injector import FaultInjector, FiredFault
from sas.faults.spec import (
    ArmDisabled,
    Fault,
    FaultKind,
    ObjectDropped,
    ObjectMoved,
    ObjectRemoved,
    Unreachable,
    arm_disabled,
    fault_str,
    object_dropped,
    object_moved,
    object_removed,
    parse_fault,
    unreachable,
)
from sas.faults.supervisor import SupervisedRun, Verdict, Watchdog, supervise

__all__ = [
    "ArmDisabled",
    "Fault",
    "FaultInjector",
    "FaultKind",
    "FiredFault",
    "ObjectDropped",
    "ObjectMoved",
    "ObjectRemoved",
    "SupervisedRun",
    "Unreachable",
    "Verdict",
    "Watchdog",
    "arm_disabled",
    "fault_str",
    "object_dropped",
    "object_moved",
    "object_removed",
    "parse_fault",
    "supervise",
    "unreachable",
]

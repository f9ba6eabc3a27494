"""Contention scheduling: exclusive resources, winner-takes-all, decision records."""

from sas.contention.decision import Decision, Outcome
from sas.contention.resources import Holder, HoldKind, Resource, ResourceKind
from sas.contention.winner import Candidate, contend

__all__ = [
    "Candidate",
    "Decision",
    "HoldKind",
    "Holder",
    "Outcome",
    "Resource",
    "ResourceKind",
    "contend",
]

"""Schedules of units of work: the critical path of the best order of their sharings."""

from sas.schedule.critical_path import Chain, Unit, critical_path

__all__ = ["Chain", "Unit", "critical_path"]

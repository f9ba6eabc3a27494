"""The attentional executive: the cycle tying WM, alive, attention and contention together."""

from sas.executive.config import ExecutiveConfig
from sas.executive.executive import Executive
from sas.executive.report import Allocation, CycleInputs, CycleReport, Ended, Retired
from sas.executive.run import RunResult, RunStatus, run_until_done

__all__ = [
    "Allocation",
    "CycleInputs",
    "CycleReport",
    "Ended",
    "Executive",
    "ExecutiveConfig",
    "Retired",
    "RunResult",
    "RunStatus",
    "run_until_done",
]

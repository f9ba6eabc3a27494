"""One trial of ``sas experiment faults``: a fault planned on the nominal run, injected into
a supervised run, and how that run ended (:class:`FaultTrialResult`)."""

from __future__ import annotations

import enum
import time
import traceback
from dataclasses import asdict, dataclass
from typing import Any

from sas.errors import SasError
from sas.executive import Executive, ExecutiveConfig
from sas.experiment.fault_plan import Nominal, nominal_run, plan_fault, step_s
from sas.faults import FaultInjector, FaultKind, Verdict, Watchdog, fault_str, supervise
from sas.ltm import LTM
from sas.scene import Scene
from sas.world.factory import WorldRequest, make_world


class FaultOutcome(enum.Enum):
    """How a trial under a fault ended (the columns of the table)."""

    RECOVERED = "recovered"
    REPORTED = "reported"
    HUNG = "hung"
    CRASHED = "crashed"


@dataclass(frozen=True)
class FaultTrialResult:
    """One trial: the fault injected, how the run ended and why."""

    kind: str
    seed: int
    world: str
    fault: str
    outcome: str
    verdict: str
    time_s: float
    reasons: tuple[str, ...]
    recoveries: tuple[str, ...]
    wall_s: float

    def to_data(self) -> dict[str, Any]:
        data = asdict(self)
        data["reasons"] = list(self.reasons)
        data["recoveries"] = list(self.recoveries)
        return data

    @classmethod
    def from_data(cls, data: dict[str, Any]) -> FaultTrialResult:
        fields = dict(data)
        fields["reasons"] = tuple(fields["reasons"])
        fields["recoveries"] = tuple(fields["recoveries"])
        return cls(**fields)


def run_fault_trial(
    ltm: LTM,
    scene: Scene,
    kind: FaultKind,
    seed: int,
    world_name: str = "symbolic",
    watchdog: Watchdog | None = None,
    nominal: Nominal | None = None,
) -> FaultTrialResult:
    """One trial (see the module docstring); never raises for a fault the run could not take.
    ``nominal``: the fault-free run of ``seed``, if already run (it is the same for every kind).
    """
    started = time.perf_counter()
    fault_text = ""
    try:
        if nominal is None:
            nominal = nominal_run(ltm, scene, seed, world_name)
        fault = plan_fault(kind, seed, scene, nominal)
        fault_text = fault_str(fault)
        world = FaultInjector(make_world(world_name, WorldRequest(ltm, scene, seed)), [fault])
        executive = Executive(ltm, world, ExecutiveConfig(keep_going=True))
        run = supervise(executive, step_s(world_name), watchdog or Watchdog())
    except SasError as error:
        return _result(
            kind,
            seed,
            world_name,
            fault_text,
            FaultOutcome.REPORTED,
            "failed",
            0.0,
            (str(error),),
            (),
            started,
        )
    except Exception as error:  # a bug: counted as a crash, with its traceback as the reason
        lines = traceback.format_exception_only(type(error), error)
        return _result(
            kind,
            seed,
            world_name,
            fault_text,
            FaultOutcome.CRASHED,
            "crashed",
            0.0,
            tuple(line.strip() for line in lines),
            (),
            started,
        )
    outcome = {
        Verdict.DONE: FaultOutcome.RECOVERED,
        Verdict.FAILED: FaultOutcome.REPORTED,
        Verdict.HUNG: FaultOutcome.HUNG,
    }[run.verdict]
    if outcome is FaultOutcome.REPORTED and not run.reasons:
        outcome = FaultOutcome.HUNG
    return _result(
        kind,
        seed,
        world_name,
        fault_text,
        outcome,
        run.verdict.value,
        run.time_s,
        run.reasons,
        run.recoveries,
        started,
    )


def _result(
    kind: FaultKind,
    seed: int,
    world: str,
    fault: str,
    outcome: FaultOutcome,
    verdict: str,
    time_s: float,
    reasons: tuple[str, ...],
    recoveries: tuple[str, ...],
    started: float,
) -> FaultTrialResult:
    return FaultTrialResult(
        kind.value,
        seed,
        world,
        fault,
        outcome.value,
        verdict,
        time_s,
        reasons,
        recoveries,
        time.perf_counter() - started,
    )

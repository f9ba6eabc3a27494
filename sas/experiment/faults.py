"""``sas experiment faults``: each kind of fault over N seeds, and how every run ended.

A trial is a pure function of (kind, seed, world): the seed draws the scene's object positions,
then a fault-free run of the same scene (the *nominal* run) tells when things happen, and the
fault is placed where it hurts (:func:`plan_fault`):

* ``object_moved``: a bottle moved to another free spot of its areas, a third of the way into
  a reach for it (a take, or a segment of a learned one);
* ``object_dropped``: a bottle slips a third of the way into a carry of it to the pizza (a
  pour, or a segment of a learned one);
* ``arm_disabled``: a random arm breaks at a random time in the first 70 % of the nominal run;
* ``unreachable``: a random bottle is out of every arm's workspace;
* ``object_removed``: a random bottle leaves the scene at a random time before an arm first
  goes for it.

The faulty run is supervised (:func:`sas.faults.supervise`, ``keep_going`` on) and ends
*recovered* (the pizza is done), *reported* (failed with reasons), *hung* (the watchdog stopped
it) or *crashed* (an exception that is not a :class:`~sas.errors.SasError`). The target is
recovered-or-reported 100 %, hung 0, crashed 0.

The planning is :mod:`sas.experiment.fault_plan`, one trial :mod:`sas.experiment.fault_trial`;
this module runs every (kind, seed), tables them and resumes: finished trials go to a JSON Lines
file (rewritten atomically after each trial), and a resumed experiment keeps the trials already
in it and runs only the rest. ``sas experiment faults`` (:mod:`sas.cli.experiment_faults`)
parses the options and prints the table.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from pathlib import Path

from sas.errors import InputError, SasError
from sas.experiment.fault_plan import Nominal, Span, nominal_run, plan_fault
from sas.experiment.fault_trial import FaultOutcome, FaultTrialResult, run_fault_trial
from sas.faults import FaultKind
from sas.io.atomic import write_atomic
from sas.ltm import LTM
from sas.scene import Scene

__all__ = [
    "FaultOutcome",
    "FaultTrialResult",
    "Nominal",
    "Span",
    "fault_table",
    "load_results",
    "nominal_run",
    "plan_fault",
    "run_experiment",
    "run_fault_trial",
    "save_results",
]


def fault_table(results: Sequence[FaultTrialResult]) -> list[tuple[str, dict[str, int]]]:
    """Per fault kind (in declaration order), the count of each outcome."""
    rows = []
    for kind in FaultKind:
        counts = dict.fromkeys((o.value for o in FaultOutcome), 0)
        for result in results:
            if result.kind == kind.value:
                counts[result.outcome] += 1
        if sum(counts.values()):
            rows.append((kind.value, counts))
    return rows


def run_experiment(
    ltm: LTM,
    scene: Scene,
    kinds: Sequence[FaultKind],
    seeds: Sequence[int],
    world_name: str,
    out: Path | None = None,
    resume: bool = False,
    on_result: Callable[[FaultTrialResult], None] | None = None,
) -> list[FaultTrialResult]:
    """Every (kind, seed) trial, keeping finished ones from ``out`` when resuming."""
    results = load_results(out) if (out is not None and resume) else []
    done = {(r.kind, r.seed, r.world) for r in results}
    for seed in seeds:
        nominal: Nominal | None = None
        for kind in kinds:
            if (kind.value, seed, world_name) in done:
                continue
            if nominal is None:
                try:
                    nominal = nominal_run(ltm, scene, seed, world_name)
                except SasError:
                    nominal = None  # the trial itself reports it
            result = run_fault_trial(ltm, scene, kind, seed, world_name, nominal=nominal)
            results.append(result)
            if out is not None:
                save_results(out, results)
            if on_result is not None:
                on_result(result)
    return results


def load_results(path: Path) -> list[FaultTrialResult]:
    """The trials saved in ``path`` (none if it does not exist yet)."""
    if not path.exists():
        return []
    results = []
    try:
        for line in path.read_text(encoding="utf-8").splitlines():
            if line.strip():
                results.append(FaultTrialResult.from_data(json.loads(line)))
    except (OSError, ValueError, KeyError, TypeError) as error:
        raise InputError(
            f"{path}: not a results file of sas experiment faults ({error})"
        ) from error
    return results


def save_results(path: Path, results: Sequence[FaultTrialResult]) -> None:
    """Write every trial as one JSON line, atomically (an interrupted write keeps the old file)."""
    lines = [json.dumps(r.to_data(), separators=(",", ":")) for r in results]
    write_atomic(path, "\n".join(lines) + "\n")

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
this module runs every (kind, seed), tables them and resumes. Finished trials go to
``--out FILE.jsonl`` (rewritten atomically after each trial); with
``--resume`` the trials already in it are kept and only the rest run.
"""

from __future__ import annotations

import argparse
import json
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path

from sas.errors import InputError, SasError
from sas.experiment.fault_plan import Nominal, Span, nominal_run, plan_fault
from sas.experiment.fault_trial import FaultOutcome, FaultTrialResult, run_fault_trial
from sas.faults import FaultKind
from sas.io.atomic import write_atomic
from sas.ltm import LTM, load_ltm
from sas.world.scene import Scene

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


# ------------------------------------------------------------------------------ command line


def register(parser: argparse.ArgumentParser) -> None:
    """Options and handler of ``sas experiment faults``."""
    from sas.experiment.pizza import TEACH_SEED
    from sas.world.factory import world_names

    parser.add_argument("--trials", type=int, default=10, help="seeds per fault kind (N, 10)")
    parser.add_argument("--seed", type=int, default=0, help="first seed; trials use seed..seed+N-1")
    parser.add_argument("--world", default="symbolic", choices=world_names(), help="world")
    parser.add_argument(
        "--faults",
        default=",".join(k.value for k in FaultKind),
        help="comma-separated fault kinds (default: all five)",
    )
    parser.add_argument(
        "--ltm",
        metavar="FILE.schema",
        help="task LTM (default: the shipped pizza; with --world mujoco, a pizza taught by the "
        "synthetic teacher)",
    )
    parser.add_argument(
        "--teach-seed",
        type=int,
        default=TEACH_SEED,
        help=f"synthetic teacher's seed ({TEACH_SEED})",
    )
    parser.add_argument("--scene", help="scene file (default: the LTM's .scene.toml)")
    parser.add_argument("--out", metavar="FILE.jsonl", help="keep finished trials in this file")
    parser.add_argument("--resume", action="store_true", help="keep the trials already in --out")
    parser.add_argument("--verbose", action="store_true", help="print every trial's reasons")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    from sas.cli.run import scene_path_for
    from sas.io.atomic import check_writable
    from sas.world.scene import load_scene

    if args.trials < 1:
        raise InputError(f"--trials must be at least 1, not {args.trials}")
    if args.seed < 0:
        raise InputError(f"--seed must not be negative, not {args.seed}")
    if args.resume and args.out is None:
        raise InputError("--resume needs --out FILE.jsonl")
    kinds = _kinds(args.faults)
    out = Path(args.out) if args.out else None
    if out is not None:
        check_writable(out)
    with tempfile.TemporaryDirectory() as scratch:
        schema_file = _ltm_file(args, out, Path(scratch))
        ltm = load_ltm(schema_file)
        scene = load_scene(scene_path_for(schema_file, args.scene))
        seeds = range(args.seed, args.seed + args.trials)

        def show(result: FaultTrialResult) -> None:
            if args.verbose:
                print(f"{result.kind} seed {result.seed}: {result.outcome}  {result.fault}")
                for reason in result.reasons:
                    print(f"    {reason}")

        results = run_experiment(ltm, scene, kinds, seeds, args.world, out, args.resume, show)
    wanted = {k.value for k in kinds}
    results = [r for r in results if r.kind in wanted and r.world == args.world]
    print_table(results, args.world)
    bad = sum(r.outcome in ("hung", "crashed") for r in results)
    return 1 if bad else 0


def _ltm_file(args: argparse.Namespace, out: Path | None, scratch: Path) -> Path:
    """``--ltm``, else the shipped pizza, else (MuJoCo) a pizza taught by the synthetic
    teacher, kept next to ``--out`` so that a resumed experiment runs the same LTM."""
    from sas.experiment.pizza import learned_ltm
    from sas.resources import shipped_ltm

    if args.ltm:
        return Path(args.ltm)
    if args.world == "symbolic":
        return shipped_ltm("pizza.schema")
    folder = out.with_name(out.name + ".learned") if out is not None else scratch
    return learned_ltm(folder, args.teach_seed)


def _kinds(text: str) -> list[FaultKind]:
    kinds = []
    for name in (n.strip() for n in text.split(",") if n.strip()):
        try:
            kinds.append(FaultKind(name))
        except ValueError:
            known = ", ".join(k.value for k in FaultKind)
            raise InputError(f"unknown fault {name!r} (faults: {known})") from None
    if not kinds:
        raise InputError("--faults names no fault")
    return kinds


def print_table(results: Sequence[FaultTrialResult], world: str) -> None:
    """The table: per fault, recovered / reported-with-reason / hung / crashed, and totals."""
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"faults in the {world} world", show_edge=False)
    for column in ("fault", "trials", "recovered", "reported", "hung", "crashed", "ok %"):
        table.add_column(column, justify="left" if column == "fault" else "right")
    for kind, counts in fault_table(results):
        trials = sum(counts.values())
        ok = counts["recovered"] + counts["reported"]
        table.add_row(
            kind,
            str(trials),
            str(counts["recovered"]),
            str(counts["reported"]),
            str(counts["hung"]),
            str(counts["crashed"]),
            f"{100.0 * ok / trials:.0f}",
        )
    Console(highlight=False).print(table)

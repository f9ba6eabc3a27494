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

Finished trials go to ``--out FILE.jsonl`` (rewritten atomically after each trial); with
``--resume`` the trials already in it are kept and only the rest run.
"""

from __future__ import annotations

import argparse
import enum
import json
import tempfile
import time
import traceback
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sas.errors import InputError, SasError
from sas.executive import Executive, ExecutiveConfig
from sas.executive.report import CycleReport
from sas.faults import (
    Fault,
    FaultInjector,
    FaultKind,
    Verdict,
    Watchdog,
    arm_disabled,
    fault_str,
    object_dropped,
    object_moved,
    object_removed,
    supervise,
    unreachable,
)
from sas.io.atomic import write_atomic
from sas.ltm import LTM
from sas.world.factory import WorldRequest, make_world
from sas.world.scene import Scene

#: Objects a fault may hit: the bottles (the pizza is shared and never carried).
SUBJECTS = ("tomato", "oil", "cheese", "basil")

#: Actions that reach for an object from afar: the symbolic take, a learned far-object action.
REACHES = ("take", "foa")

#: Least distance (m) between a moved object's new spot and the other objects: a hand's width,
#: so that the reach that follows the move does not knock another bottle over.
MOVE_CLEARANCE_M = 0.15


class FaultOutcome(enum.Enum):
    """How a trial under a fault ended (the columns of the table)."""

    RECOVERED = "recovered"
    REPORTED = "reported"
    HUNG = "hung"
    CRASHED = "crashed"


@dataclass(frozen=True)
class Span:
    """One behaviour of the nominal run: its action (verb or primitive kind), on which arm,
    aimed at which object, holding which bottle when it started (None: an empty hand), from
    when to when (world time, s).

    A *reach* goes from afar to a bottle with an empty hand (a take, or the FOA of a learned
    one); a *carry* goes to the pizza holding a bottle (a pour, or its segments).
    """

    action: str
    arm: str
    target: str | None
    held: str | None
    start_s: float
    end_s: float


@dataclass(frozen=True)
class Nominal:
    """The fault-free run of a seed: its behaviours, its end (s) and the objects at the start."""

    spans: tuple[Span, ...]
    end_s: float
    positions_m: Mapping[str, tuple[float, float, float]]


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


def nominal_run(ltm: LTM, scene: Scene, seed: int, world_name: str) -> Nominal:
    """The fault-free run of the scene drawn from ``seed`` (see :class:`Nominal`)."""
    world = make_world(world_name, WorldRequest(ltm, scene, seed))
    positions = {n: (float(p[0]), float(p[1]), float(p[2])) for n, p in world.positions().items()}
    executive = Executive(ltm, world, ExecutiveConfig(keep_going=True))
    open_spans: dict[int, tuple[str, str, str | None, str | None, float]] = {}
    spans: list[Span] = []

    def record(report: CycleReport) -> None:
        for ended in (*report.ended, *report.stopped):
            if ended.node_id in open_spans:
                action, arm, target, held, start_s = open_spans.pop(ended.node_id)
                spans.append(Span(action, arm, target, held, start_s, report.time_s))
        facts = executive.facts()
        for spec in report.started:
            held = next((b for b in SUBJECTS if f"{spec.arm}.{b}.taken" in facts), None)
            open_spans[spec.node_id] = (spec.action, spec.arm, spec.target, held, report.time_s)

    run = supervise(executive, _step_s(world_name), on_report=record)
    return Nominal(tuple(spans), run.time_s, positions)


def plan_fault(kind: FaultKind, seed: int, scene: Scene, nominal: Nominal) -> Fault:
    """Where and when the fault of ``kind`` hits the run of ``seed`` (see the module docstring)."""
    rng = np.random.default_rng([seed, list(FaultKind).index(kind)])
    if kind is FaultKind.OBJECT_MOVED:
        reaches = [
            s
            for s in nominal.spans
            if s.held is None and s.target in SUBJECTS and s.action in REACHES
        ]
        span = _pick(reaches, rng, f"the nominal run of seed {seed} reaches for no bottle")
        assert span.target is not None
        to = _free_spot(scene, span.target, nominal.positions_m, rng)
        return object_moved(span.target, _third_into(span), to)
    if kind is FaultKind.OBJECT_DROPPED:
        carries = [s for s in nominal.spans if s.held is not None and s.target not in SUBJECTS]
        span = _pick(carries, rng, f"the nominal run of seed {seed} carries no bottle")
        assert span.held is not None
        return object_dropped(span.held, _third_into(span))
    if kind is FaultKind.ARM_DISABLED:
        arm = sorted(scene.arms)[int(rng.integers(len(scene.arms)))]
        return arm_disabled(arm, float(rng.uniform(0.0, 0.7 * nominal.end_s)))
    subject = SUBJECTS[int(rng.integers(len(SUBJECTS)))]
    if kind is FaultKind.UNREACHABLE:
        return unreachable(subject)
    first = min((s.start_s for s in nominal.spans if s.target == subject), default=nominal.end_s)
    return object_removed(subject, float(rng.uniform(0.0, first)))


def _pick(spans: Sequence[Span], rng: np.random.Generator, empty: str) -> Span:
    if not spans:
        raise InputError(empty)
    return spans[int(rng.integers(len(spans)))]


def _third_into(span: Span) -> float:
    return span.start_s + (span.end_s - span.start_s) / 3.0


def _free_spot(
    scene: Scene,
    subject: str,
    positions_m: Mapping[str, tuple[float, float, float]],
    rng: np.random.Generator,
) -> tuple[float, float, float]:
    """A point on the table in one of ``subject``'s areas, at least :data:`MOVE_CLEARANCE_M`
    from the other objects if one of 200 draws is, else the draw farthest from them (m)."""
    areas = scene.objects[subject].areas
    others = [
        np.array(p[:2]) for n, p in positions_m.items() if n != subject and n in scene.objects
    ]
    best, best_gap = (0.0, 0.0, scene.table_height_m), -1.0
    for _ in range(200):
        area = scene.areas[areas[int(rng.integers(len(areas)))]]
        x = float(rng.uniform(area.min_m[0], area.max_m[0]))
        y = float(rng.uniform(area.min_m[1], area.max_m[1]))
        gap = min((float(np.linalg.norm(np.array((x, y)) - o)) for o in others), default=np.inf)
        if gap > best_gap:
            best, best_gap = (x, y, scene.table_height_m), gap
        if gap >= MOVE_CLEARANCE_M:
            break
    return best


def _step_s(world_name: str) -> float | None:
    """How a world advances: the symbolic one from event to event, the others at 100 Hz."""
    return None if world_name == "symbolic" else ExecutiveConfig().period_s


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
        run = supervise(executive, _step_s(world_name), watchdog or Watchdog())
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
        ltm = LTM.load(schema_file)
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

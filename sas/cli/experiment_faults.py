"""``sas experiment faults``: each fault kind over N seeds (:mod:`sas.experiment.faults`), its
options and its table.

``--ltm`` defaults to the shipped pizza, and with ``--world mujoco`` to a pizza taught by the
synthetic teacher, kept next to ``--out`` so that a resumed experiment runs the same LTM.
"""

from __future__ import annotations

import argparse
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from sas.errors import InputError


def register(parser: argparse.ArgumentParser) -> None:
    """Options and handler of ``sas experiment faults``."""
    from sas.faults import FaultKind
    from sas.teaching import TEACH_SEED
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
    from sas.experiment.faults import run_experiment
    from sas.io.atomic import check_writable
    from sas.ltm import load_ltm
    from sas.scene import load_scene, scene_path_for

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

        def show(result: Any) -> None:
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
    from sas.resources import shipped_ltm
    from sas.teaching.teach import teach_pizza

    if args.ltm:
        return Path(args.ltm)
    if args.world == "symbolic":
        return shipped_ltm("pizza.schema")
    folder = out.with_name(out.name + ".learned") if out is not None else scratch
    return teach_pizza(folder, args.teach_seed)


def _kinds(text: str) -> list[Any]:
    from sas.faults import FaultKind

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


def print_table(results: Sequence[Any], world: str) -> None:
    """The table: per fault, recovered / reported-with-reason / hung / crashed, and totals."""
    from rich.console import Console
    from rich.table import Table

    from sas.experiment.faults import fault_table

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

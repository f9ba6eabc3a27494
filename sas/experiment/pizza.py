"""``sas experiment pizza``: the paper's Table I, single- against dual-arm pizza trials.

For seeds ``S .. S+N-1`` each seed's scene (objects drawn in their areas, every one reachable by
either arm) is run twice, with both arms and with one (alternating left and right with the
seed), by the learned pizza task in the MuJoCo world. The learned LTM is ``--ltm`` or, by
default, the one the shipped synthetic teacher teaches (``sas teach --synthetic``, both arms),
kept in ``OUT/learned/``. Trials run on the chosen backend (:mod:`sas.experiment.backends`) with
a progress bar, each finished trial is kept in ``OUT/trials/`` (an interrupted experiment
resumes where it stopped), and at the end the table is printed and written with the results
(:mod:`sas.experiment.store`) and the figures (:mod:`sas.experiment.figure`).
"""

from __future__ import annotations

import argparse
import hashlib
import os
from pathlib import Path
from typing import Any

from sas.cli.numbers import integer_in, number_in
from sas.errors import InputError

#: The synthetic teacher's seed used by default; why 2, and Table I over teacher seeds 0-4:
#: docs/execution.md.
TEACH_SEED = 2


def register(parser: argparse.ArgumentParser) -> None:
    """Options and handler of ``sas experiment pizza``."""
    from sas.cli.options import add_look_ahead_option

    parser.add_argument(
        "--trials",
        type=int,
        help="trials (seeds) per condition (10; with --protocol paper 5)",
    )
    parser.add_argument("--seed", type=int, default=0, help="first seed (0)")
    parser.add_argument(
        "--workers",
        type=integer_in(1, 1024),
        default=os.cpu_count() or 1,
        help="worker processes (all cores)",
    )
    parser.add_argument("--backend", default="local", choices=("local", "ray"), help="backend")
    parser.add_argument("--address", help="Ray cluster address (with --backend ray)")
    parser.add_argument(
        "--out", default="sas-pizza-experiment", help="output folder (resumes if it exists)"
    )
    parser.add_argument(
        "--ltm", metavar="FILE.schema", help="learned LTM (default: teach it synthetically)"
    )
    parser.add_argument(
        "--teach-seed",
        type=int,
        default=TEACH_SEED,
        help=f"synthetic teacher's seed ({TEACH_SEED})",
    )
    parser.add_argument("--task", help="task to run (default: the LTM's top-level task)")
    parser.add_argument(
        "--conditions", default="both", choices=("both", "dual", "single"), help="conditions"
    )
    parser.add_argument(
        "--max-time",
        type=number_in(0.0, 86_400.0, low_open=True),
        default=300.0,
        help="simulated time limit per trial (s)",
    )
    parser.add_argument(
        "--protocol",
        default="randomised",
        choices=("randomised", "paper"),
        help="randomised: every seed in both conditions, two bottles a side (default); paper: "
        "single-arm trials with every bottle in that arm's area, 3 left and 2 right in 5",
    )
    add_look_ahead_option(parser)
    parser.set_defaults(handler=run)


def learned_ltm(folder: Path, teach_seed: int) -> Path:
    """The learned pizza LTM in ``folder``, taught by the synthetic teacher if not there yet."""
    from sas.cli.main import main as sas_main

    schema = folder / "learned.schema"
    if not schema.is_file():
        folder.mkdir(parents=True, exist_ok=True)
        status = sas_main(["teach", "--synthetic", "--seed", str(teach_seed), "--out", str(schema)])
        if status != 0 or not schema.is_file():
            raise InputError(f"teaching the pizza task failed (sas teach exit status {status})")
    return schema


def scene_of(schema: Path) -> Path:
    """The scene of a learned LTM: its sibling ``.scene.toml``, else the shipped pizza scene."""
    from sas.resources import shipped_ltm

    sibling = schema.with_name(schema.name.removesuffix(".schema") + ".scene.toml")
    return sibling if sibling.is_file() else shipped_ltm("pizza.scene.toml")


def run(args: argparse.Namespace) -> int:
    from rich.console import Console

    from sas.experiment.backends import make_backend
    from sas.experiment.store import ResultStore
    from sas.experiment.trial import Condition, Protocol, TrialConfig

    protocol = Protocol(args.protocol)
    trials = protocol.trials if args.trials is None else args.trials
    if trials < 1:
        raise InputError(f"--trials must be at least 1, not {trials}")
    if args.seed < 0:
        raise InputError(f"--seed must not be negative, not {args.seed}")
    console = Console(highlight=False)
    out = Path(args.out)
    schema = Path(args.ltm) if args.ltm else learned_ltm(out / "learned", args.teach_seed)
    if not schema.is_file():
        raise InputError(f"no learned LTM {schema}")
    config = TrialConfig(
        str(schema.resolve()),
        str(scene_of(schema).resolve()),
        task=args.task,
        max_time_s=args.max_time,
        look_ahead=args.look_ahead,
        protocol=protocol,
    )
    store = ResultStore(out, _identity(config))
    store.open()
    conditions = {
        "both": (Condition.DUAL, Condition.SINGLE),
        "dual": (Condition.DUAL,),
        "single": (Condition.SINGLE,),
    }[args.conditions]
    seeds = range(args.seed, args.seed + trials)
    finished = store.finished()
    wanted = [(condition, seed) for seed in seeds for condition in conditions]
    jobs = [job for job in wanted if job not in finished]
    console.print(
        f"[bold]sas experiment pizza[/bold]: {len(wanted)} trials ({len(wanted) - len(jobs)} "
        f"already in {out}), protocol {protocol.value}, look-ahead "
        f"{'on' if config.look_ahead else 'off'}, backend {args.backend}, {args.workers} workers"
    )
    backend = make_backend(args.backend, args.workers, args.address)
    _run_with_progress(backend, config, jobs, store, finished, console)
    results = sorted((finished[job] for job in wanted), key=lambda r: (r.seed, r.condition.value))
    _report(results, store, out, console)
    return 0


def _identity(config: Any) -> dict[str, Any]:
    """What makes two runs' trials comparable: the files' contents and the trial settings."""
    from sas.ltm.learned import sidecar_path

    def digest(path: str) -> str:
        hasher = hashlib.sha256(Path(path).read_bytes())
        sidecar = sidecar_path(path)
        if path.endswith(".schema") and sidecar.is_file():
            hasher.update(sidecar.read_bytes())
        return hasher.hexdigest()

    return {
        "experiment": "pizza",
        "ltm": config.ltm_path,
        "ltm_sha256": digest(config.ltm_path),
        "scene_sha256": digest(config.scene_path),
        "world": config.world,
        "task": config.task,
        "max_time_s": config.max_time_s,
        "single_arms": list(config.single_arms),
        "look_ahead": config.look_ahead,
        "protocol": config.protocol.value,
    }


def _run_with_progress(
    backend: Any, config: Any, jobs: list[Any], store: Any, finished: dict[Any, Any], console: Any
) -> None:
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

    if not jobs:
        return
    with Progress(
        "trials",
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=console,
        transient=False,
    ) as progress:
        task = progress.add_task("trials", total=len(jobs))

        def keep(result: Any) -> None:
            store.save(result)
            finished[(result.condition, result.seed)] = result
            progress.advance(task)
            if not result.success:
                progress.console.print(
                    f"  {result.condition.value} seed {result.seed}: {result.failure_reason}",
                    soft_wrap=True,
                )

        backend.run(config, jobs, keep)


def _report(results: list[Any], store: Any, out: Path, console: Any) -> None:
    from sas.experiment.figure import write_bar_chart, write_gantt
    from sas.experiment.table import render_lines, table_one
    from sas.experiment.trial import Condition

    table = table_one(results)
    store.write_results(results, table.to_data())
    write_bar_chart(table, out / "table1.png", f"Table I, {len(results)} trials")
    dual = [r for r in results if r.condition is Condition.DUAL]
    shown = next((r for r in dual if r.success), dual[0] if dual else None)
    written = ["results.csv", "results.json", "table1.png"]
    if shown is not None:
        write_gantt(shown, out / "gantt_dual.png")
        written.append("gantt_dual.png")
    console.print()
    for line in render_lines(table):
        console.print(line, markup=False, soft_wrap=True)
    console.print(f"wrote {', '.join(written)} in {out}/")

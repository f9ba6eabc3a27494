"""``sas experiment pizza``: the paper's Table I (:mod:`sas.experiment.pizza`), its options,
its progress bar and its table.

The learned LTM is ``--ltm`` or, by default, the one the shipped synthetic teacher teaches
(both arms, ``--teach-seed``), kept in ``OUT/learned/``.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any

from sas.cli.numbers import integer_in, number_in
from sas.errors import InputError


def register(parser: argparse.ArgumentParser) -> None:
    """Options and handler of ``sas experiment pizza``."""
    from sas.cli.options import add_look_ahead_option
    from sas.teaching import TEACH_SEED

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


def run(args: argparse.Namespace) -> int:
    from rich.console import Console

    from sas.experiment.backends import make_backend
    from sas.experiment.pizza import CONDITIONS, open_store, pizza_config, wanted_jobs
    from sas.experiment.trial import Protocol
    from sas.teaching.teach import teach_pizza

    protocol = Protocol(args.protocol)
    trials = protocol.trials if args.trials is None else args.trials
    if trials < 1:
        raise InputError(f"--trials must be at least 1, not {trials}")
    if args.seed < 0:
        raise InputError(f"--seed must not be negative, not {args.seed}")
    console = Console(highlight=False)
    out = Path(args.out)
    if args.ltm:
        schema = Path(args.ltm)
    else:
        with console.status("teaching the pizza (synthetic teacher, both arms)"):
            schema = teach_pizza(out / "learned", args.teach_seed)
    if not schema.is_file():
        raise InputError(f"no learned LTM {schema}")
    config = pizza_config(schema, args.task, args.max_time, args.look_ahead, protocol)
    store = open_store(out, config)
    seeds = range(args.seed, args.seed + trials)
    finished = store.finished()
    wanted = wanted_jobs(seeds, CONDITIONS[args.conditions])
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


def _run_with_progress(
    backend: Any, config: Any, jobs: list[Any], store: Any, finished: dict[Any, Any], console: Any
) -> None:
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

    from sas.experiment.pizza import run_jobs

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

        def show(result: Any) -> None:
            progress.advance(task)
            if not result.success:
                progress.console.print(
                    f"  {result.condition.value} seed {result.seed}: {result.failure_reason}",
                    soft_wrap=True,
                )

        run_jobs(backend, config, jobs, store, finished, show)


def _report(results: list[Any], store: Any, out: Path, console: Any) -> None:
    from sas.experiment.pizza import write_report
    from sas.experiment.table import render_lines

    table, written = write_report(results, store, out)
    console.print()
    for line in render_lines(table):
        console.print(line, markup=False, soft_wrap=True)
    console.print(f"wrote {', '.join(written)} in {out}/")

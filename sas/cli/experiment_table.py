"""``sas experiment table FILE``: a Table-I-like table of any learned task
(:mod:`sas.experiment.task_table`), its options, the progress bar and the table.

``FILE`` is a learned LTM (its scene beside it, or shipped). The options, the run and the
report are shared with ``sas experiment pizza`` (:mod:`sas.cli.experiment_pizza`), the paper's
case.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any

from sas.cli.numbers import integer_in, number_in
from sas.errors import InputError


def register(parser: argparse.ArgumentParser) -> None:
    """Options and handler of ``sas experiment table``."""
    parser.add_argument(
        "file",
        metavar="FILE.schema",
        help="learned LTM (written by sas teach; its .scene.toml beside it, or shipped)",
    )
    add_options(parser, "sas-table-experiment")
    parser.set_defaults(handler=run_table)


def add_options(parser: argparse.ArgumentParser, default_out: str) -> None:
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
    parser.add_argument("--out", default=default_out, help="output folder (resumes if it exists)")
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
        help="randomised: every seed in both conditions, the objects dealt over both sides "
        "(default); paper: single-arm trials with every object in that arm's area, 3 left and "
        "2 right in 5",
    )
    add_look_ahead_option(parser)


def run_table(args: argparse.Namespace) -> int:
    from sas.experiment.task_table import task_config

    schema = learned(Path(args.file))
    config = task_config(schema, args.task, args.max_time, args.look_ahead, protocol_of(args))
    return run_experiment(args, config, "table")


def protocol_of(args: argparse.Namespace) -> Any:
    from sas.experiment.trial import Protocol

    return Protocol(args.protocol)


def learned(schema: Path) -> Path:
    """``schema`` if it is a learned LTM (a .schema file with the sidecar of its primitives)."""
    from sas.ltm.learned import sidecar_path

    if not schema.is_file():
        raise InputError(f"no learned LTM {schema}")
    if not sidecar_path(schema).is_file():
        raise InputError(
            f"{schema} is not a learned LTM (no {sidecar_path(schema).name} beside it): teach "
            f"it first, e.g. sas teach --synthetic --ltm {schema} --out DIR/learned.schema"
        )
    return schema


def check_counts(args: argparse.Namespace) -> int:
    """The trials per condition (``--trials`` or the protocol's), checked with ``--seed``."""
    trials = protocol_of(args).trials if args.trials is None else args.trials
    if trials < 1:
        raise InputError(f"--trials must be at least 1, not {trials}")
    if args.seed < 0:
        raise InputError(f"--seed must not be negative, not {args.seed}")
    return int(trials)


def run_experiment(
    args: argparse.Namespace, config: Any, experiment: str, backend: Any = None
) -> int:
    """Run the experiment's trials still missing from ``--out`` on ``backend`` (default: the
    one the options name) and print and write its table."""
    from rich.console import Console

    from sas.experiment.backends import make_backend
    from sas.experiment.task_table import CONDITIONS, open_store, single_arm_refusal, wanted_jobs
    from sas.experiment.trial import Condition

    trials = check_counts(args)
    if Condition.SINGLE in CONDITIONS[args.conditions]:
        refusal = single_arm_refusal(config)
        if refusal is not None:
            raise InputError(
                f"no single-arm trials of a task that needs two arms:\n{refusal}\n"
                "run its dual-arm trials only: --conditions dual"
            )
    console = Console(highlight=False)
    out = Path(args.out)
    store = open_store(out, config, experiment)
    seeds = range(args.seed, args.seed + trials)
    finished = store.finished()
    wanted = wanted_jobs(seeds, CONDITIONS[args.conditions])
    jobs = [job for job in wanted if job not in finished]
    console.print(
        f"[bold]sas experiment {experiment}[/bold]: {len(wanted)} trials "
        f"({len(wanted) - len(jobs)} already in {out}), protocol {config.protocol.value}, "
        f"look-ahead {'on' if config.look_ahead else 'off'}, backend {args.backend}, "
        f"{args.workers} workers"
    )
    if backend is None:
        backend = make_backend(args.backend, args.workers, args.address)
    _run_with_progress(backend, config, jobs, store, finished, console)
    results = sorted((finished[job] for job in wanted), key=lambda r: (r.seed, r.condition.value))
    _report(results, store, out, console, paper=experiment == "pizza")
    return 0


def _run_with_progress(
    backend: Any, config: Any, jobs: list[Any], store: Any, finished: dict[Any, Any], console: Any
) -> None:
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

    from sas.experiment.task_table import run_jobs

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


def _report(results: list[Any], store: Any, out: Path, console: Any, paper: bool) -> None:
    from sas.experiment.table import render_lines
    from sas.experiment.task_table import write_report
    from sas.experiment.two_arm import two_arm_lines

    table, written = write_report(results, store, out)
    console.print()
    for line in render_lines(table, paper):
        console.print(line, markup=False, soft_wrap=True)
    two_arm = two_arm_lines(r.two_arm for r in results)
    if two_arm:
        episodes = [r.object_contact_episodes for r in results]
        two_arm.append(
            f"arm-object contact episodes per trial: mean {sum(episodes) / len(episodes):.1f} "
            f"({min(episodes)}-{max(episodes)})"
        )
    for line in two_arm:
        console.print(line, markup=False, soft_wrap=True)
    console.print(f"wrote {', '.join(written)} in {out}/")

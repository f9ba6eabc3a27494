"""``sas experiment pizza``: the paper's Table I (:mod:`sas.experiment.pizza`), with the
options, progress and table of ``sas experiment table`` (:mod:`sas.cli.experiment_table`).

The learned LTM is ``--ltm`` or, by default, the one the shipped synthetic teacher teaches
(both arms, ``--teach-seed``), kept in ``OUT/learned/``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from sas.cli.experiment_table import (
    add_options,
    check_counts,
    learned,
    protocol_of,
    run_experiment,
)


def register(parser: argparse.ArgumentParser) -> None:
    """Options and handler of ``sas experiment pizza``."""
    from sas.teaching import TEACH_SEED

    add_options(parser, "sas-pizza-experiment")
    parser.add_argument(
        "--ltm", metavar="FILE.schema", help="learned LTM (default: teach it synthetically)"
    )
    parser.add_argument(
        "--teach-seed",
        type=int,
        default=TEACH_SEED,
        help=f"synthetic teacher's seed ({TEACH_SEED})",
    )
    parser.set_defaults(handler=run_pizza)


def run_pizza(args: argparse.Namespace) -> int:
    """Teach the pizza unless ``--ltm`` gives it, then run Table I. The local workers start
    before the teaching, so that they import what a trial runs while it goes on."""
    from rich.console import Console

    from sas.experiment.backends import make_backend, started
    from sas.experiment.pizza import PIZZA, pizza_config
    from sas.experiment.task_table import CONDITIONS
    from sas.experiment.trial import DEFAULT_WORLD
    from sas.teaching.teach import teach_pizza

    protocol = protocol_of(args)
    if args.ltm:
        schema = learned(Path(args.ltm))
        config = pizza_config(schema, args.task, args.max_time, args.look_ahead, protocol)
        return run_experiment(args, config, PIZZA)
    trials = check_counts(args) * len(CONDITIONS[args.conditions])
    backend = make_backend(args.backend, args.workers, args.address)
    with started(backend, DEFAULT_WORLD, trials):
        with Console(highlight=False).status("teaching the pizza (synthetic teacher, both arms)"):
            schema = teach_pizza(Path(args.out) / "learned", args.teach_seed)
        config = pizza_config(schema, args.task, args.max_time, args.look_ahead, protocol)
        return run_experiment(args, config, PIZZA, backend)

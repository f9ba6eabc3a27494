"""``sas experiment NAME ...``: run a registered experiment (:mod:`sas.experiment.registry`).

``sas experiment pizza --trials 10 --seed 0 [--workers N] [--backend local|ray] [--out DIR]``
prints the paper's Table I; each experiment adds its own options.
"""

from __future__ import annotations

import functools
from typing import Any

from sas.cli.lazy import LazyParser


def register(subparsers: Any) -> None:
    from sas.experiment.registry import DESCRIPTIONS, experiment_names, register_experiment

    parser = subparsers.add_parser(
        "experiment",
        help="run an experiment (pizza: the paper's Table I)",
        description="Run a registered experiment and write its results.",
    )
    # Each experiment's module (which may import the executive) is imported only when that
    # experiment is on the command line: see LazyParser.
    experiments = parser.add_subparsers(
        dest="experiment", required=True, metavar="NAME", parser_class=LazyParser
    )
    for name in experiment_names():
        experiments.add_parser(
            name,
            help=DESCRIPTIONS.get(name, ""),
            description=DESCRIPTIONS.get(name, ""),
            configure=functools.partial(register_experiment, name),
        )

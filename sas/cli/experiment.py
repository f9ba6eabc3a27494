"""``sas experiment NAME ...``: run an experiment of :mod:`sas.experiment`.

``sas experiment pizza --trials 10 --seed 0 [--workers N] [--backend local|ray] [--out DIR]``
prints the paper's Table I; each experiment has its own options. An experiment's sub-command
is a module of this package (:data:`EXPERIMENTS`): its ``register(parser)`` adds the options
and the handler, and it is imported only when that experiment is on the command line.
"""

from __future__ import annotations

import functools
import importlib
from typing import Any

from sas.cli.lazy import LazyParser

#: Experiment name -> (the module of its sub-command, its one-line help).
EXPERIMENTS: dict[str, tuple[str, str]] = {
    "pizza": (
        "sas.cli.experiment_pizza",
        "the paper's Table I: single- and dual-arm pizza trials on the same scenes",
    ),
    "faults": (
        "sas.cli.experiment_faults",
        "each fault kind over N seeds: recovered, reported with reason, hung, crashed",
    ),
}


def register(subparsers: Any) -> None:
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
    for name, (module, description) in EXPERIMENTS.items():
        experiments.add_parser(
            name,
            help=description,
            description=description,
            configure=functools.partial(_configure, module),
        )


def _configure(module: str, parser: Any) -> None:
    importlib.import_module(module).register(parser)

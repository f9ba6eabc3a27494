"""Experiments by name, for ``sas experiment NAME``: a table of entry points imported on demand.

Each entry maps an experiment name to ``"module:function"``. The function is called as
``function(subparsers_entry)``: it receives the :class:`argparse.ArgumentParser` of
``sas experiment NAME``, adds its own options and sets ``handler`` (a function of the parsed
arguments returning the exit status), exactly like a CLI sub-command's ``register``. Modules are
imported only when ``sas experiment`` builds its parser, so ``sas --help`` stays fast if they
import little at module level (import MuJoCo, Ray inside handlers).

To add an experiment, add one line to :data:`EXPERIMENTS`; for example the faults experiment::

    "faults": "sas.experiment.faults:register",
"""

from __future__ import annotations

import argparse
import importlib
from collections.abc import Callable
from typing import cast

#: Experiment name -> "module:function" that configures the experiment's argument parser.
EXPERIMENTS: dict[str, str] = {
    "pizza": "sas.experiment.pizza:register",
    "faults": "sas.experiment.faults:register",
}

#: One-line help of each experiment, shown by ``sas experiment --help``.
DESCRIPTIONS: dict[str, str] = {
    "pizza": "the paper's Table I: single- and dual-arm pizza trials on the same scenes",
    "faults": "each fault kind over N seeds: recovered, reported with reason, hung, crashed",
}


def experiment_names() -> tuple[str, ...]:
    """Names of the registered experiments, in registration order."""
    return tuple(EXPERIMENTS)


def register_experiment(name: str, parser: argparse.ArgumentParser) -> None:
    """Let experiment ``name`` add its options and handler to ``parser``."""
    module_name, function_name = EXPERIMENTS[name].split(":")
    configure = cast(
        Callable[[argparse.ArgumentParser], None],
        getattr(importlib.import_module(module_name), function_name),
    )
    configure(parser)

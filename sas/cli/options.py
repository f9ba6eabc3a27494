"""Options that several sub-commands share, defined once so that their help reads the same."""

from __future__ import annotations

import argparse

LOOK_AHEAD_HELP = (
    "promise a shared object (the pizza) to the job with the shortest estimated rest of the "
    "task, sas's addition (default); --no-look-ahead: contention alone decides, the paper's "
    "mechanism"
)


def add_look_ahead_option(parser: argparse.ArgumentParser) -> None:
    """``--look-ahead / --no-look-ahead`` (on by default; docs/executive.md, *Contention*)."""
    parser.add_argument(
        "--look-ahead", action=argparse.BooleanOptionalAction, default=True, help=LOOK_AHEAD_HELP
    )

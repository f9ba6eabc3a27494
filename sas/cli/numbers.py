"""Numeric command-line flags checked when parsed: finite and in a documented range.

``type=number_in(low, high)`` (or ``integer_in``) turns ``nan``, ``inf``, ``1e999`` and values
out of range into argparse's usage error (``argument --dpi: must be a finite number in [10,
600], not 'nan'``, exit 2), before a handler allocates anything from them: a width times a dpi
is a picture's size in pixels, so both are bounded.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable


def number_in(low: float, high: float, low_open: bool = False) -> Callable[[str], float]:
    """An argparse type: a finite float in [low, high] (``low_open``: (low, high])."""
    bracket = "(" if low_open else "["

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be a number, not {text!r}") from None
        if not math.isfinite(value) or not low <= value <= high or (low_open and value == low):
            raise argparse.ArgumentTypeError(
                f"must be a finite number in {bracket}{low:g}, {high:g}], not {text!r}"
            )
        return value

    return parse


def integer_in(low: int, high: int) -> Callable[[str], int]:
    """An argparse type: an integer in [low, high]."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be an integer, not {text!r}") from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"must be between {low} and {high}, not {value}")
        return value

    return parse


#: Seeds: any non-negative 32-bit integer.
SEED = integer_in(0, 2**32 - 1)
#: Pixels per inch of a picture.
DPI = number_in(10.0, 600.0)

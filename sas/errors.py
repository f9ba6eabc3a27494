"""The root of every error sas raises on purpose.

Anything derived from :class:`SasError` is a user-facing problem (bad input, impossible request)
that the CLI reports in one clear message without a traceback; anything else is a bug in sas.
"""

from __future__ import annotations

import unicodedata


class SasError(Exception):
    """Base class of all errors that sas reports to its user."""


class InputError(SasError):
    """Bad input from the user (a file, an argument, a demonstration): CLI exit status 2."""


def escape_controls(text: str, keep: str = "\n\t") -> str:
    """``text`` with control and format characters (escape sequences, bidirectional overrides)
    written as Python escapes (``\\x1b``, ``\\u202e``), except those in ``keep``: what sas
    echoes of a user's file reaches a terminal, which must not obey it."""
    if text.isprintable():
        return text
    return "".join(
        ch
        if ch in keep or unicodedata.category(ch) not in ("Cc", "Cf", "Cs", "Co", "Zl", "Zp")
        else ch.encode("unicode_escape").decode("ascii")
        for ch in text
    )

"""The root of every error sas raises on purpose.

Anything derived from :class:`SasError` is a user-facing problem (bad input, impossible request)
that the CLI reports in one clear message without a traceback; anything else is a bug in sas.
"""

from __future__ import annotations


class SasError(Exception):
    """Base class of all errors that sas reports to its user."""


class InputError(SasError):
    """Bad input from the user (a file, an argument, a demonstration): CLI exit status 2."""

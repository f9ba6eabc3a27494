"""Loading an LTM for use: parse the files (with their includes), run every static check, and
give the :class:`~sas.ltm.repository.LTM` only if no error was found.

This is the entry point of the package (:func:`load_ltm`, :func:`ltm_from_text`); the
repository itself only indexes what it is given, and knows nothing of the checks.
"""

from __future__ import annotations

from pathlib import Path

from sas.ltm.checks import check
from sas.ltm.diagnostics import SchemaCheckError
from sas.ltm.loader import LoadedFiles, bulk_allocation, load_files, load_text, source_chars
from sas.ltm.repository import LTM


def load_ltm(*paths: str | Path) -> LTM:
    """Parse ``paths`` (with their includes) and run the static checks.

    Raises :class:`SchemaCheckError` (with all diagnostics) if any error is found; the
    warnings of a successful load are in :attr:`LTM.diagnostics`.
    """
    with bulk_allocation(source_chars(paths)):
        return _checked(load_files(paths))


def ltm_from_text(text: str, file: str = "<string>") -> LTM:
    """Like :func:`load_ltm` for text; includes are resolved relative to ``file``'s folder."""
    with bulk_allocation(len(text)):
        return _checked(load_text(text, file))


def _checked(loaded: LoadedFiles) -> LTM:
    ltm, diagnostics = check(loaded)
    if ltm is None or any(d.is_error for d in diagnostics):
        raise SchemaCheckError(diagnostics)
    return ltm

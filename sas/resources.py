"""Locate the data that sas ships (grammar, LTM files, robot models) in any kind of install.

In a source checkout or an editable install the folders sit at the repository root, next to
the ``sas`` package; a built wheel carries them inside the package as ``sas/assets/<folder>``
(see ``setup.py``). Both layouts are tried, the wheel's first.
"""

from __future__ import annotations

from pathlib import Path

from sas.errors import SasError

_PACKAGE = Path(__file__).resolve().parent


def asset_folder(folder: str) -> Path:
    """Folder of shipped data named ``folder`` (``grammar``, ``ltm`` or ``robots``)."""
    for candidate in (_PACKAGE / "assets" / folder, _PACKAGE.parent / folder):
        if candidate.is_dir():
            return candidate
    raise SasError(
        f"sas is installed without its '{folder}' data folder (looked next to {_PACKAGE})"
    )


def grammar_text(name: str = "schema.lark") -> str:
    """Text of a grammar file from ``grammar/``."""
    return (asset_folder("grammar") / name).read_text(encoding="utf-8")


def shipped_ltm(name: str) -> Path:
    """Path of a shipped ``.schema`` or scene file from ``ltm/``."""
    return asset_folder("ltm") / name


def robot_file(name: str) -> Path:
    """Path of a shipped robot model or scene from ``robots/``."""
    return asset_folder("robots") / name

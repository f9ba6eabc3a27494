"""Locate the data that sas ships (grammar, LTM files, robot models) in any kind of install,
and the one place that finds a task file's scene (beside it, or shipped).

In a source checkout or an editable install the folders sit at the repository root, next to
the ``sas`` package; a built wheel carries them inside the package as ``sas/assets/<folder>``
(see ``setup.py``). Both layouts are tried, the wheel's first.
"""

from __future__ import annotations

from pathlib import Path

from sas.errors import InputError, SasError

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


#: A task file's scene is named like it: ``pizza.schema`` -> ``pizza.scene.toml``.
SCENE_SUFFIX = ".scene.toml"


def scene_sibling(schema_file: str | Path) -> Path:
    """Where the scene of ``schema_file`` goes: beside it, named like it (it may not exist)."""
    path = Path(schema_file)
    return path.with_name(path.name.removesuffix(".schema") + SCENE_SUFFIX)


def scene_path_for(
    schema_file: str | Path, scene: str | Path | None = None, fallback: Path | None = None
) -> Path:
    """The scene file of a task file: ``scene`` if given, else the task file's sibling, else the
    shipped scene of that name, else ``fallback``; :class:`InputError` if there is none."""
    if scene is not None:
        return Path(scene)
    sibling = scene_sibling(schema_file)
    shipped = shipped_ltm(sibling.name)
    for candidate in (sibling, shipped, fallback):
        if candidate is not None and candidate.is_file():
            return candidate
    raise InputError(f"no scene file {sibling.name} next to {schema_file} or shipped; pass --scene")

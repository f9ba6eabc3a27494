"""The one place that finds the scene of a task file: beside it, named like it, or shipped."""

from __future__ import annotations

from pathlib import Path

from sas.errors import InputError
from sas.resources import shipped_ltm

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

"""Reading a learned LTM: a ``.schema`` file and the sidecar of its primitives' parameters.

A learned LTM (written by :mod:`sas.teaching.learned_ltm`) binds each learned leaf to parameters
``<ref>.position`` and ``<ref>.orientation`` in ``<name>.primitives.npz`` next to the schema
file (the versioned format of :mod:`sas.primitives.storage`). Every reader (the MuJoCo world,
teaching on top of a learned LTM, experiments) finds the sidecar and checks it against the
schema here, so none of them needs the teaching package.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from sas.errors import InputError
from sas.language.ast import PrimitiveKind
from sas.language.printer import term_str
from sas.ltm.checked import load_ltm
from sas.ltm.repository import LTM
from sas.primitives.base import Primitive as MotionPrimitive
from sas.primitives.storage import load_many

SIDECAR_SUFFIX = ".primitives.npz"


def sidecar_path(schema_path: str | Path) -> Path:
    """``learned.schema`` -> ``learned.primitives.npz`` (next to it)."""
    path = Path(schema_path)
    return path.with_name(path.stem + SIDECAR_SUFFIX)


def check_parameters(ltm: LTM, parameters: Mapping[str, MotionPrimitive], where: str) -> None:
    """:class:`InputError` unless every FOA/NOA of ``ltm`` has its position and orientation
    parameters in ``parameters`` (a sidecar that does not match its ``.schema`` file)."""
    for primitive in ltm.primitives:
        if primitive.kind in (PrimitiveKind.FOA, PrimitiveKind.NOA):
            for part in ("position", "orientation"):
                if f"{primitive.ref}.{part}" not in parameters:
                    raise InputError(
                        f"{where}: primitive {term_str(primitive.task)} has no "
                        f"'{primitive.ref}.{part}' parameters in its sidecar"
                    )


def load_learned_ltm(path: str | Path) -> tuple[LTM, dict[str, MotionPrimitive]]:
    """Load a learned ``.schema`` and its sidecar; every FOA/NOA must have its parameters."""
    ltm = load_ltm(path)
    sidecar = sidecar_path(path)
    parameters = load_many(sidecar) if ltm.primitives else {}
    check_parameters(ltm, parameters, str(path))
    return ltm, parameters


def learned_parameters(ltm: LTM) -> dict[str, MotionPrimitive]:
    """The primitive parameters of every learned file of ``ltm`` (their sidecars), merged."""
    files = sorted({p.span.file for p in ltm.primitives if p.span is not None})
    parameters: dict[str, MotionPrimitive] = {}
    for file in files:
        sidecar = sidecar_path(file)
        if not Path(sidecar).exists():
            raise InputError(f"{file} names learned primitives but {sidecar} is missing")
        parameters.update(_sidecar(Path(sidecar)))
    check_parameters(ltm, parameters, ", ".join(files))
    return parameters


#: Sidecars read in this process: (path, inode, mtime, size) -> primitives. An experiment's
#: worker builds a world per trial from the same sidecar, and reading its thousand arrays cost
#: more than building the kitchen; primitives are immutable, so the worlds can share them.
_SIDECARS: dict[tuple[str, int, int, int], dict[str, MotionPrimitive]] = {}


def _sidecar(path: Path) -> dict[str, MotionPrimitive]:
    """:func:`load_many` of ``path``, read again only when the file changed (a new inode,
    modification time or size: teaching rewrites it atomically, so a new inode)."""
    status = path.stat()
    key = (str(path.resolve()), status.st_ino, status.st_mtime_ns, status.st_size)
    found = _SIDECARS.get(key)
    if found is None:
        found = load_many(path)
        if len(_SIDECARS) >= 8:
            _SIDECARS.clear()
        _SIDECARS[key] = found
    return dict(found)

"""A learned LTM's files: a ``.schema`` file and the sidecar of its primitives' parameters.

A learned LTM (composed by :mod:`sas.teaching.learned_ltm`) binds each learned leaf to
parameters ``<ref>.position`` and ``<ref>.orientation`` in ``<name>.primitives.npz`` next to
the schema file (the versioned format of :mod:`sas.primitives.storage`), and each learned two-arm
leaf (a ``pair`` primitive, arm ``both(L,F)``) to the :class:`~sas.primitives.paired.
PairedPrimitive` ``<ref>`` of that sidecar (:func:`learned_pairs`: a world running a behaviour
whose spec has kind ``pair`` finds its phases under the spec's ``params_ref``). Both files are
read and written here, and the sidecar is checked against the schema here, so no reader (the MuJoCo
world, teaching on top of a learned LTM, experiments) needs the teaching package.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from sas.errors import InputError
from sas.io.atomic import write_atomic
from sas.language.ast import ArmsDecl, ObjectsDecl, PrimitiveKind, Schema
from sas.language.printer import statement_str, term_str
from sas.ltm.checked import load_ltm, ltm_from_text
from sas.ltm.repository import LTM
from sas.primitives.base import Primitive as MotionPrimitive
from sas.primitives.paired import PairedPrimitive
from sas.primitives.storage import load_sidecar, to_bytes

SIDECAR_SUFFIX = ".primitives.npz"


def sidecar_path(schema_path: str | Path) -> Path:
    """``learned.schema`` -> ``learned.primitives.npz`` (next to it)."""
    path = Path(schema_path)
    return path.with_name(path.stem + SIDECAR_SUFFIX)


def check_parameters(
    ltm: LTM,
    parameters: Mapping[str, MotionPrimitive],
    where: str,
    pairs: Mapping[str, PairedPrimitive] | None = None,
) -> None:
    """:class:`InputError` unless every FOA/NOA of ``ltm`` has its position and orientation
    parameters in ``parameters`` and every ``pair`` its paired primitive in ``pairs`` (a
    sidecar that does not match its ``.schema`` file)."""
    for primitive in ltm.primitives:
        if primitive.kind is PrimitiveKind.PAIR and primitive.ref not in (pairs or {}):
            raise InputError(
                f"{where}: pair primitive {term_str(primitive.task)} has no paired primitive "
                f"'{primitive.ref}' in its sidecar"
            )
        if primitive.kind in (PrimitiveKind.FOA, PrimitiveKind.NOA):
            for part in ("position", "orientation"):
                if f"{primitive.ref}.{part}" not in parameters:
                    raise InputError(
                        f"{where}: primitive {term_str(primitive.task)} has no "
                        f"'{primitive.ref}.{part}' parameters in its sidecar"
                    )


def load_learned_ltm(path: str | Path) -> tuple[LTM, dict[str, MotionPrimitive]]:
    """Load a learned ``.schema`` and its sidecar; every FOA/NOA must have its parameters and
    every pair its paired primitive (:func:`learned_pairs` gives those)."""
    ltm = load_ltm(path)
    sidecar = sidecar_path(path)
    parameters, pairs = load_sidecar(sidecar) if ltm.primitives else ({}, {})
    check_parameters(ltm, parameters, str(path), pairs)
    return ltm, parameters


def save_learned_ltm(
    path: str | Path,
    text: str,
    parameters: Mapping[str, MotionPrimitive],
    pairs: Mapping[str, PairedPrimitive] | None = None,
) -> LTM:
    """Write a learned LTM's ``.schema`` ``text`` and its sidecar of ``parameters`` and
    paired primitives ``pairs`` (by ref) atomically; returns the checked LTM.

    The text is parsed and checked against the parameters before anything is written: on an
    error nothing is written. The sidecar is written first, so a schema file never names
    parameters that are not there.
    """
    target = Path(path)
    ltm = ltm_from_text(text, str(target))
    check_parameters(ltm, parameters, str(target), pairs)
    write_atomic(sidecar_path(target), to_bytes(parameters, pairs))
    write_atomic(target, text)
    return ltm


def is_learned(schema: Schema, ltm: LTM) -> bool:
    """Whether ``schema`` is a learned subtask: a body of leaves that all have primitives."""
    return bool(schema.body) and all(ltm.primitive(item.task) is not None for item in schema.body)


def abstract_view(ltm: LTM) -> LTM:
    """``ltm`` with every learned subtask turned back into a leaf and no primitives.

    The teaching phase binds segments to leaves: teaching on top of a learned LTM sees its learned
    subtasks as the (ground) leaves they were.
    """
    if not ltm.primitives:
        return ltm
    lines = [statement_str(ArmsDecl(ltm.arms)), statement_str(ObjectsDecl(ltm.objects))]
    for schema in ltm.schemas:
        if is_learned(schema, ltm):
            schema = Schema(schema.head, (), schema.postcondition, schema.uses)
        lines.append(statement_str(schema))
    return ltm_from_text("\n".join(lines) + "\n", "<abstract view>")


def learned_parameters(ltm: LTM) -> dict[str, MotionPrimitive]:
    """The primitive parameters of every learned file of ``ltm`` (their sidecars), merged."""
    return _learned(ltm)[0]


def learned_pairs(ltm: LTM) -> dict[str, PairedPrimitive]:
    """The paired primitives of every learned file of ``ltm`` (their sidecars) by ref, merged:
    what a world needs to run the learned two-arm leaves (``pair`` primitives)."""
    return _learned(ltm)[1]


def _learned(ltm: LTM) -> tuple[dict[str, MotionPrimitive], dict[str, PairedPrimitive]]:
    files = sorted({p.span.file for p in ltm.primitives if p.span is not None})
    parameters: dict[str, MotionPrimitive] = {}
    pairs: dict[str, PairedPrimitive] = {}
    for file in files:
        sidecar = sidecar_path(file)
        if not Path(sidecar).exists():
            raise InputError(f"{file} names learned primitives but {sidecar} is missing")
        found, paired = _sidecar(Path(sidecar))
        parameters.update(found)
        pairs.update(paired)
    check_parameters(ltm, parameters, ", ".join(files), pairs)
    return parameters, pairs


#: Sidecars read in this process: (path, inode, mtime, size) -> primitives. An experiment's
#: worker builds a world per trial from the same sidecar, and reading its thousand arrays cost
#: more than building the kitchen; primitives are immutable, so the worlds can share them.
_SIDECARS: dict[
    tuple[str, int, int, int], tuple[dict[str, MotionPrimitive], dict[str, PairedPrimitive]]
] = {}


def _sidecar(path: Path) -> tuple[dict[str, MotionPrimitive], dict[str, PairedPrimitive]]:
    """:func:`load_sidecar` of ``path``, read again only when the file changed (a new inode,
    modification time or size: teaching rewrites it atomically, so a new inode)."""
    status = path.stat()
    key = (str(path.resolve()), status.st_ino, status.st_mtime_ns, status.st_size)
    found = _SIDECARS.get(key)
    if found is None:
        found = load_sidecar(path)
        if len(_SIDECARS) >= 8:
            _SIDECARS.clear()
        _SIDECARS[key] = found
    return dict(found[0]), dict(found[1])

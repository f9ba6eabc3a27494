"""The saved format of learned primitives: explicit, versioned, never pickled.

A file is a numpy ``.npz`` archive of plain float64 arrays plus one string array ``__meta__``
holding JSON::

    {"format": "sas-primitives", "version": 1,
     "primitives": {"<name>": {"class": "DMP", "keys": ["weights", ...]}, ...}}

and, for every primitive ``<name>`` and key ``<key>`` of its ``to_arrays()``, an array
``<name>/<key>``. One file can hold many primitives (the teaching phase writes one sidecar with
every segment: :func:`save_many`/:func:`load_many`); :func:`save`/:func:`load` handle one.

Version 2 adds paired primitives (:mod:`sas.primitives.paired`, the motions of two-arm leaves),
a ``"paired"`` table ``{"<ref>": [{"leader": STEP, "follower": STEP}, ...]}`` with one entry
per phase, ``STEP = {"action": "move", "frame": "cup"}``. A step's primitives are ordinary
entries named ``<ref>.phase<N>.<role>.position`` and ``.orientation``; a ``follow`` step's grip
is the arrays ``<ref>.phase<N>.<role>.grip/position_m`` and ``/quat``. A file without paired
primitives is written as version 1, so one-arm sidecars are unchanged; both versions are read
(:func:`to_bytes`, :func:`load_sidecar`).
Files are read with ``allow_pickle=False`` and written atomically. A wrong format or version,
a missing key, a non-float or non-finite array, an archive larger than
:data:`MAX_PRIMITIVE_FILE_BYTES` uncompressed or an array header claiming more than its data
raise :class:`InputError` naming file and key.
"""

from __future__ import annotations

import io
import json
import os
import zipfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from sas.arrays import FloatArray
from sas.errors import InputError
from sas.io.atomic import write_atomic
from sas.io.reading import regular_size
from sas.primitives.base import Primitive
from sas.primitives.dmp import DMP
from sas.primitives.euler_dmp import EulerDMP
from sas.primitives.linear_ds import LinearDS
from sas.primitives.paired import ROLES, ArmStep, PairedPhase, PairedPrimitive, step_key
from sas.primitives.quaternion_dmp import QuaternionDMP

FORMAT_NAME = "sas-primitives"
#: The newest version, written when a file holds paired primitives; without them
#: :data:`PLAIN_VERSION`.
FORMAT_VERSION = 2
PLAIN_VERSION = 1
READABLE_VERSIONS = (PLAIN_VERSION, FORMAT_VERSION)
META_KEY = "__meta__"
SINGLE_NAME = "primitive"

CLASSES: dict[str, type[Primitive]] = {
    "LinearDS": LinearDS,
    "DMP": DMP,
    "EulerDMP": EulerDMP,
    "QuaternionDMP": QuaternionDMP,
}


def save(path: str | os.PathLike[str], primitive: Primitive) -> None:
    """Write one primitive to ``path`` (.npz) atomically."""
    save_many(path, {SINGLE_NAME: primitive})


def load(path: str | os.PathLike[str]) -> Primitive:
    """Read the one primitive in ``path``."""
    primitives = load_many(path)
    if len(primitives) != 1:
        raise InputError(f"{path}: holds {len(primitives)} primitives, expected one")
    return next(iter(primitives.values()))


def save_many(path: str | os.PathLike[str], primitives: Mapping[str, Primitive]) -> None:
    """Write named primitives to one ``.npz`` file atomically (names must not contain '/')."""
    write_atomic(path, to_bytes(primitives))


def to_bytes(
    primitives: Mapping[str, Primitive], paired: Mapping[str, PairedPrimitive] | None = None
) -> bytes:
    """The ``.npz`` content of :func:`save_many`, with the ``paired`` primitives (by ref) if
    any (then as version 2)."""
    arrays: dict[str, np.ndarray[Any, Any]] = {}
    everything = dict(primitives)
    table: dict[str, list[dict[str, dict[str, str]]]] = {}
    for ref, pair in (paired or {}).items():
        table[ref] = []
        for number, phase in enumerate(pair.phases, start=1):
            entry: dict[str, dict[str, str]] = {}
            for role in ROLES:
                step = phase.step(role)
                entry[role] = {"action": step.action, "frame": step.frame}
                if step.position is not None and step.orientation is not None:
                    everything[step_key(ref, number, role, "position")] = step.position
                    everything[step_key(ref, number, role, "orientation")] = step.orientation
                if step.grip_m is not None and step.grip_quat is not None:
                    grip = step_key(ref, number, role, "grip")
                    arrays[f"{grip}/position_m"] = np.asarray(step.grip_m, dtype=np.float64)
                    arrays[f"{grip}/quat"] = np.asarray(step.grip_quat, dtype=np.float64)
            table[ref].append(entry)
    version = FORMAT_VERSION if table else PLAIN_VERSION
    meta: dict[str, Any] = {"format": FORMAT_NAME, "version": version, "primitives": {}}
    if table:
        meta["paired"] = table
    for name, primitive in everything.items():
        if not name or "/" in name or name == META_KEY:
            raise InputError(f"primitive name {name!r} must be non-empty and contain no '/'")
        class_name = type(primitive).__name__
        if CLASSES.get(class_name) is not type(primitive):
            raise InputError(f"cannot save a {class_name}; savable: {', '.join(CLASSES)}")
        parameters = primitive.to_arrays()
        meta["primitives"][name] = {"class": class_name, "keys": sorted(parameters)}
        for key, value in parameters.items():
            arrays[f"{name}/{key}"] = np.asarray(value, dtype=np.float64)
    arrays[META_KEY] = np.array(json.dumps(meta, sort_keys=True))
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)  # type: ignore[arg-type]
    return buffer.getvalue()


#: The most a primitive file may hold, uncompressed (every array together). A taught pizza's
#: sidecar holds well under 1 MiB; the limit is checked on the sizes the archive declares and on
#: each array's header, before anything is decompressed.
MAX_PRIMITIVE_FILE_BYTES = 64 << 20


def load_many(path: str | os.PathLike[str]) -> dict[str, Primitive]:
    """Read every primitive in ``path``, by name (a paired primitive's steps among them)."""
    return load_sidecar(path)[0]


def load_sidecar(
    path: str | os.PathLike[str],
) -> tuple[dict[str, Primitive], dict[str, PairedPrimitive]]:
    """Read every primitive in ``path`` by name, and its paired primitives by ref."""
    source = Path(path)
    if not source.exists() and not source.is_symlink():
        raise InputError(f"{source}: no such primitive file")
    try:
        regular_size(source, "")
        with zipfile.ZipFile(source) as archive:
            arrays = _read_arrays(source, archive)
    except (InputError, OSError, ValueError, EOFError, zipfile.BadZipFile) as error:
        raise InputError(f"{source}: not a sas primitive file (.npz): {error}") from error
    meta = _meta(source, arrays)
    loaded: dict[str, Primitive] = {}
    for name, entry in meta["primitives"].items():
        found = entry.get("class") if isinstance(entry, dict) else entry
        if not isinstance(found, str) or found not in CLASSES:
            raise InputError(
                f"{source}: primitive {name!r} has class {found!r}; known: {', '.join(CLASSES)}"
            )
        keys = entry.get("keys")
        if not isinstance(keys, list) or not all(isinstance(k, str) for k in keys):
            raise InputError(f"{source}: primitive {name!r}: 'keys' must be a list of names")
        cls = CLASSES[found]
        parameters = {key: _array(source, arrays, f"{name}/{key}") for key in keys}
        try:
            loaded[name] = cls.from_arrays(parameters)
        except KeyError as error:
            raise InputError(f"{source}: missing key {name}/{error.args[0]}") from error
        except InputError as error:
            raise InputError(f"{source}: primitive {name!r}: {error}") from error
    return loaded, _paired(source, meta, arrays, loaded)


def _paired(
    source: Path,
    meta: Mapping[str, Any],
    arrays: Mapping[str, np.ndarray[Any, Any]],
    loaded: Mapping[str, Primitive],
) -> dict[str, PairedPrimitive]:
    table = meta.get("paired", {})
    if not isinstance(table, dict):
        raise InputError(f"{source}: key {META_KEY!r} has a 'paired' entry that is no table")
    found: dict[str, PairedPrimitive] = {}
    for ref, phases in table.items():
        if not isinstance(phases, list):
            raise InputError(f"{source}: paired primitive {ref!r} is not a list of phases")
        built = []
        for number, entry in enumerate(phases, start=1):
            if not isinstance(entry, dict):
                raise InputError(f"{source}: paired primitive {ref!r}: phase {number} is no table")
            steps = []
            for role in ROLES:
                step = entry.get(role)
                where = f"{source}: paired primitive {ref!r}, phase {number}, {role}"
                if not isinstance(step, dict) or not isinstance(step.get("action"), str):
                    raise InputError(f"{where}: no step with an action")
                steps.append(_step(source, where, (ref, number, role), step, arrays, loaded))
            try:
                built.append(PairedPhase(*steps))
            except InputError as error:
                raise InputError(
                    f"{source}: paired primitive {ref!r}, phase {number}: {error}"
                ) from error
        try:
            found[ref] = PairedPrimitive(tuple(built))
        except InputError as error:
            raise InputError(f"{source}: paired primitive {ref!r}: {error}") from error
    return found


def _step(
    source: Path,
    where: str,
    place: tuple[str, int, str],
    step: Mapping[str, Any],
    arrays: Mapping[str, np.ndarray[Any, Any]],
    loaded: Mapping[str, Primitive],
) -> ArmStep:
    ref, number, role = place
    action = str(step["action"])
    frame = step.get("frame", "")
    if not isinstance(frame, str):
        raise InputError(f"{where}: its frame must be an object's name")
    position = orientation = None
    if action == "move":
        keys = [step_key(ref, number, role, part) for part in ("position", "orientation")]
        missing = [key for key in keys if key not in loaded]
        if missing:
            raise InputError(f"{where}: missing primitive {missing[0]!r}")
        position, orientation = loaded[keys[0]], loaded[keys[1]]
    grip_m = grip_quat = None
    if action == "follow":
        grip = step_key(ref, number, role, "grip")
        grip_m = _array(source, arrays, f"{grip}/position_m")
        grip_quat = _array(source, arrays, f"{grip}/quat")
    try:
        return ArmStep(action, position, orientation, frame, grip_m, grip_quat)
    except InputError as error:
        raise InputError(f"{where}: {error}") from error


def _read_arrays(source: Path, archive: zipfile.ZipFile) -> dict[str, np.ndarray[Any, Any]]:
    """The arrays of an ``.npz`` archive, refused before decompression if the archive declares
    more than :data:`MAX_PRIMITIVE_FILE_BYTES` or an array's header a larger shape than its
    member holds."""
    members = archive.infolist()
    declared = sum(member.file_size for member in members)
    if declared > MAX_PRIMITIVE_FILE_BYTES:
        raise ValueError(
            f"it declares {declared / (1 << 20):.1f} MiB of arrays, more than the limit "
            f"of {MAX_PRIMITIVE_FILE_BYTES >> 20} MiB"
        )
    arrays: dict[str, np.ndarray[Any, Any]] = {}
    for member in members:
        key = member.filename.removesuffix(".npy")
        with archive.open(member) as handle:
            version = np.lib.format.read_magic(handle)
            if version == (1, 0):
                shape, _, dtype = np.lib.format.read_array_header_1_0(handle)
            elif version == (2, 0):
                shape, _, dtype = np.lib.format.read_array_header_2_0(handle)
            else:
                raise ValueError(f"key {key!r} has .npy format version {version}")
            if dtype.hasobject:
                raise InputError(
                    f"{source}: key {key!r} holds Python objects (not a sas primitive file)"
                )
            size = int(np.prod(shape, dtype=object)) * dtype.itemsize
            if size > member.file_size:
                raise ValueError(
                    f"key {key!r} claims shape {shape}, more than its {member.file_size} bytes hold"
                )
        with archive.open(member) as handle:
            arrays[key] = np.lib.format.read_array(handle, allow_pickle=False)
    return arrays


def _meta(source: Path, arrays: Mapping[str, np.ndarray[Any, Any]]) -> dict[str, Any]:
    if META_KEY not in arrays:
        raise InputError(f"{source}: missing key {META_KEY!r} (not a sas primitive file)")
    try:
        meta = json.loads(str(arrays[META_KEY]))
    except json.JSONDecodeError as error:
        raise InputError(f"{source}: key {META_KEY!r} is not valid JSON: {error}") from error
    if not isinstance(meta, dict) or meta.get("format") != FORMAT_NAME:
        raise InputError(f"{source}: key {META_KEY!r} does not name the format {FORMAT_NAME!r}")
    if meta.get("version") not in READABLE_VERSIONS:
        raise InputError(
            f"{source}: key {META_KEY!r} has format version {meta.get('version')!r}; "
            f"this sas reads versions {', '.join(map(str, READABLE_VERSIONS))}"
        )
    if not isinstance(meta.get("primitives"), dict):
        raise InputError(f"{source}: key {META_KEY!r} has no 'primitives' table")
    return meta


def _array(source: Path, arrays: Mapping[str, np.ndarray[Any, Any]], key: str) -> FloatArray:
    if key not in arrays:
        raise InputError(f"{source}: missing key {key!r}")
    value = arrays[key]
    if value.dtype != np.float64:
        raise InputError(f"{source}: key {key!r} has dtype {value.dtype}, expected float64")
    if not np.all(np.isfinite(value)):
        raise InputError(f"{source}: key {key!r} holds NaN or infinite values")
    return value

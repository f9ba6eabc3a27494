"""A learned LTM whose sidecar is missing, truncated, of another version, not matching the file
or holding NaN: a clear error naming the file (and key), from the loader and from every command
that reads a learned LTM (``sas run --world mujoco``, ``sas teach --ltm``): exit 2, no traceback."""

from __future__ import annotations

import json
import re
import shutil
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from sas.cli.main import main
from sas.errors import InputError
from sas.ltm.learned import load_learned_ltm, sidecar_path
from sas.primitives.storage import META_KEY
from sas.teaching.learned_ltm import write_learned_ltm

from .conftest import TaughtPizza


@pytest.fixture(scope="module")
def learned_folder(taught_pizza: TaughtPizza, tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("learned")
    write_learned_ltm(
        folder / "pizza.schema",
        taught_pizza.base,
        [o.teaching for o in taught_pizza.outcomes.values()],
    )
    return folder


@pytest.fixture
def learned(learned_folder: Path, tmp_path: Path) -> Path:
    """A fresh copy of the learned pizza LTM (schema + sidecar) to break."""
    for item in learned_folder.iterdir():
        shutil.copy(item, tmp_path / item.name)
    return tmp_path / "pizza.schema"


def rewrite(sidecar: Path, change: Callable[[dict[str, np.ndarray]], None]) -> None:
    with np.load(sidecar, allow_pickle=False) as archive:
        arrays = {key: archive[key] for key in archive.files}
    change(arrays)
    with sidecar.open("wb") as handle:
        np.savez(handle, **arrays)  # type: ignore[arg-type]


def set_version(arrays: dict[str, np.ndarray]) -> None:
    meta = json.loads(str(arrays[META_KEY]))
    meta["version"] = 99
    arrays[META_KEY] = np.array(json.dumps(meta))


def poison(arrays: dict[str, np.ndarray]) -> None:
    key = next(k for k in sorted(arrays) if k != META_KEY and arrays[k].size > 1)
    arrays[key] = arrays[key].copy()
    arrays[key].flat[0] = np.nan


def drop_one_primitive(arrays: dict[str, np.ndarray]) -> None:
    meta = json.loads(str(arrays[META_KEY]))
    name = sorted(meta["primitives"])[0]
    del meta["primitives"][name]
    for key in [k for k in arrays if k.startswith(name + "/")]:
        del arrays[key]
    arrays[META_KEY] = np.array(json.dumps(meta))


def drop_one_key(arrays: dict[str, np.ndarray]) -> None:
    key = sorted(k for k in arrays if k != META_KEY)[0]
    del arrays[key]


def as_integers(arrays: dict[str, np.ndarray]) -> None:
    key = sorted(k for k in arrays if k != META_KEY)[0]
    arrays[key] = arrays[key].astype(np.int64)


def truncate(sidecar: Path) -> None:
    data = sidecar.read_bytes()
    sidecar.write_bytes(data[: len(data) // 2])


def empty(sidecar: Path) -> None:
    sidecar.write_bytes(b"")


def remove(sidecar: Path) -> None:
    sidecar.unlink()


def folder_instead(sidecar: Path) -> None:
    sidecar.unlink()
    sidecar.mkdir()


DEFECTS: list[tuple[str, Callable[[Path], None], str]] = [
    ("missing", remove, r"pizza\.primitives\.npz( is missing|: no such primitive file)"),
    ("a folder", folder_instead, r"pizza\.primitives\.npz: not a sas primitive file"),
    ("truncated", truncate, r"pizza\.primitives\.npz: not a sas primitive file \(\.npz\)"),
    ("empty", empty, r"pizza\.primitives\.npz: not a sas primitive file"),
    ("version 99", lambda p: rewrite(p, set_version), r"format version 99; this sas reads"),
    ("NaN", lambda p: rewrite(p, poison), r"holds NaN or infinite values"),
    ("integers", lambda p: rewrite(p, as_integers), r"has dtype int64, expected float64"),
    ("a key gone", lambda p: rewrite(p, drop_one_key), r"missing key"),
    ("not matching", lambda p: rewrite(p, drop_one_primitive), r"has no '.*' parameters in its"),
]


@pytest.mark.parametrize(("defect", "damage", "message"), DEFECTS, ids=[d for d, _, _ in DEFECTS])
def test_the_loader_names_the_file_and_what_is_wrong(
    learned: Path, defect: str, damage: Callable[[Path], None], message: str
) -> None:
    damage(sidecar_path(learned))
    with pytest.raises(InputError, match=message):
        load_learned_ltm(learned)


@pytest.mark.parametrize(("defect", "damage", "message"), DEFECTS, ids=[d for d, _, _ in DEFECTS])
@pytest.mark.parametrize("command", ["run", "teach"])
def test_commands_reading_a_learned_ltm_exit_2_without_a_traceback(
    learned: Path,
    capsys: pytest.CaptureFixture[str],
    command: str,
    defect: str,
    damage: Callable[[Path], None],
    message: str,
) -> None:
    damage(sidecar_path(learned))
    argv = {
        "run": ["run", str(learned), "--world", "mujoco", "--quiet"],
        "teach": ["teach", "--ltm", str(learned), "--synthetic", "--out", str(learned)],
    }[command]
    before = learned.read_bytes()
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert "Traceback" not in captured.out + captured.err
    assert captured.err.startswith(f"sas {command}: error: ")
    assert re.search(message, captured.err), captured.err
    assert learned.read_bytes() == before  # nothing was overwritten

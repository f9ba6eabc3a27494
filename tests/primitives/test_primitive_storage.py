"""The saved format: bit-for-bit round trips, many primitives in one file, clear errors."""

from __future__ import annotations

import io
import json
import tracemalloc
import zipfile
from pathlib import Path

import numpy as np
import pytest
from primitive_demos import curved_demo

from sas.errors import InputError
from sas.primitives import DMP, EulerDMP, LinearDS, QuaternionDMP, load, load_many, save, save_many
from sas.primitives.rotations import matrix_from_rotation_vector, quaternion_from_matrix
from sas.primitives.storage import FORMAT_VERSION, META_KEY, PLAIN_VERSION, to_bytes


def _all_kinds() -> dict[str, LinearDS | DMP | EulerDMP | QuaternionDMP]:
    times, positions = curved_demo(3, samples=120)
    rotations = np.stack([matrix_from_rotation_vector(p) for p in positions])
    return {
        "reach": LinearDS.fit(times, positions),
        "approach": DMP.fit(times, positions),
        "tilt": EulerDMP.fit_rotations(times, rotations),
        "turn": QuaternionDMP.fit(times, quaternion_from_matrix(rotations)),
    }


def _rollout(primitive: LinearDS | DMP | EulerDMP | QuaternionDMP) -> np.ndarray:
    return primitive.rollout(primitive.start, primitive.goal, 0.01).positions


def test_save_then_load_gives_the_same_rollout_bit_for_bit(tmp_path: Path) -> None:
    for name, primitive in _all_kinds().items():
        path = tmp_path / f"{name}.npz"
        save(path, primitive)
        loaded = load(path)
        assert type(loaded) is type(primitive)
        np.testing.assert_array_equal(_rollout(loaded), _rollout(primitive))


def test_one_sidecar_holds_many_primitives(tmp_path: Path) -> None:
    primitives = _all_kinds()
    path = tmp_path / "segments.npz"
    save_many(path, primitives)
    loaded = load_many(path)
    assert sorted(loaded) == sorted(primitives)
    for name, primitive in primitives.items():
        np.testing.assert_array_equal(_rollout(loaded[name]), _rollout(primitive))
    with pytest.raises(InputError, match="holds 4 primitives"):
        load(path)


def test_the_file_is_plain_arrays_and_json_without_pickles(tmp_path: Path) -> None:
    path = tmp_path / "reach.npz"
    save(path, _all_kinds()["reach"])
    with np.load(path, allow_pickle=False) as archive:
        meta = json.loads(str(archive[META_KEY]))
        assert meta["version"] == PLAIN_VERSION  # one-arm files stay version 1
        assert meta["primitives"]["primitive"]["class"] == "LinearDS"
        assert all(archive[key].dtype == np.float64 for key in archive.files if key != META_KEY)


def _rewrite(path: Path, change: dict[str, np.ndarray], drop: str | None = None) -> None:
    with np.load(path, allow_pickle=False) as archive:
        arrays = {key: archive[key] for key in archive.files if key != drop}
    arrays.update(change)
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    path.write_bytes(buffer.getvalue())


def _meta_with(path: Path, **changes: object) -> np.ndarray:
    with np.load(path, allow_pickle=False) as archive:
        meta = json.loads(str(archive[META_KEY]))
    meta.update(changes)
    return np.array(json.dumps(meta))


def test_bad_files_are_reported_with_file_and_key(tmp_path: Path) -> None:
    path = tmp_path / "approach.npz"
    save(path, _all_kinds()["approach"])
    _rewrite(path, {META_KEY: _meta_with(path, version=FORMAT_VERSION + 1)})
    with pytest.raises(InputError, match=rf"approach\.npz.*'{META_KEY}'.*version 3"):
        load(path)
    save(path, _all_kinds()["approach"])
    _rewrite(path, {}, drop="primitive/weights")
    with pytest.raises(InputError, match=r"approach\.npz: missing key 'primitive/weights'"):
        load(path)
    save(path, _all_kinds()["approach"])
    with np.load(path, allow_pickle=False) as archive:
        goal = archive["primitive/goal"].copy()
    goal[0] = np.nan
    _rewrite(path, {"primitive/goal": goal})
    with pytest.raises(InputError, match=r"approach\.npz: key 'primitive/goal' holds NaN"):
        load(path)
    with pytest.raises(InputError, match="no such primitive file"):
        load(tmp_path / "missing.npz")
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    with pytest.raises(InputError, match=r"junk\.npz: not a sas primitive file"):
        load(tmp_path / "junk.npz")


def test_object_arrays_are_refused_not_unpickled(tmp_path: Path) -> None:
    path = tmp_path / "pickled.npz"
    buffer = io.BytesIO()
    np.savez(buffer, **{META_KEY: np.array([{"format": "x"}], dtype=object)})
    path.write_bytes(buffer.getvalue())
    with pytest.raises(InputError, match="not a sas primitive file"):
        load(path)


def test_a_wrong_shape_is_reported(tmp_path: Path) -> None:
    path = tmp_path / "reach.npz"
    save(path, _all_kinds()["reach"])
    _rewrite(path, {"primitive/gain": np.eye(2)})
    with pytest.raises(InputError, match=r"reach\.npz: primitive 'primitive'.*'gain' has shape"):
        load(path)


def test_names_with_slashes_are_refused() -> None:
    with pytest.raises(InputError, match="contain no '/'"):
        to_bytes({"a/b": _all_kinds()["reach"]})


def bomb(path: Path, shape_text: str, payload: bytes, compress: bool) -> None:
    """An .npz whose one array's header claims ``shape_text`` over ``payload``."""
    header = "{'descr': '<f8', 'fortran_order': False, 'shape': " + shape_text + ", }"
    header += " " * (63 - (len(header) + 10) % 64) + "\n"
    npy = b"\x93NUMPY\x01\x00" + len(header).to_bytes(2, "little") + header.encode() + payload
    method = zipfile.ZIP_DEFLATED if compress else zipfile.ZIP_STORED
    with zipfile.ZipFile(path, "w", method) as archive:
        archive.writestr("p/weights.npy", npy)


def test_a_header_claiming_a_huge_shape_is_refused_before_allocating(tmp_path: Path) -> None:
    path = tmp_path / "huge.npz"
    bomb(path, "(1000000000000,)", b"\0" * 64, compress=False)
    with pytest.raises(InputError, match=r"claims shape \(1000000000000,\), more than"):
        load_many(path)


def test_a_decompression_bomb_is_refused_from_its_declared_size(tmp_path: Path) -> None:
    """A few hundred KiB that inflate to 200 MiB (2.2 GB of memory before it was rejected)."""
    path = tmp_path / "bomb.npz"
    bomb(path, "(26214400,)", bytes(200 << 20), compress=True)
    assert path.stat().st_size < 1 << 20
    tracemalloc.start()
    try:
        with pytest.raises(InputError, match=r"it declares 200\.0 MiB of arrays, more than the"):
            load_many(path)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < 8 << 20


@pytest.mark.parametrize(
    ("meta", "message"),
    [
        ({"p": {"class": "DMP"}}, "'keys' must be a list of names"),
        ({"p": {"class": "DMP", "keys": 3}}, "'keys' must be a list of names"),
        ({"p": {"class": "DMP", "keys": [1]}}, "'keys' must be a list of names"),
        ({"p": {"class": ["DMP"], "keys": []}}, r"has class \['DMP'\]"),
        ({"p": 7}, "has class 7"),
    ],
)
def test_wrong_json_types_in_the_metadata_are_input_errors(
    tmp_path: Path, meta: dict[str, object], message: str
) -> None:
    path = tmp_path / "meta.npz"
    text = json.dumps({"format": "sas-primitives", "version": 1, "primitives": meta})
    np.savez(path, __meta__=np.array(text))
    with pytest.raises(InputError, match=message):
        load_many(path)


def test_paired_primitives_are_version_2_and_bad_ones_are_reported(tmp_path: Path) -> None:
    from sas.primitives.storage import load_sidecar
    from tests.world.learned_pairs import pairs

    path = tmp_path / "pairs.npz"
    path.write_bytes(to_bytes({}, pairs()))
    primitives, paired = load_sidecar(path)
    assert sorted(paired) == ["carry.tray.1", "handover.cup.1", "lift.tray.1"]
    assert "handover.cup.1.phase1.follower.position" in primitives
    with np.load(path, allow_pickle=False) as archive:
        assert json.loads(str(archive[META_KEY]))["version"] == FORMAT_VERSION == 2
    _rewrite(path, {}, drop="carry.tray.1.phase1.follower.grip/quat")
    with pytest.raises(
        InputError, match=r"missing key 'carry\.tray\.1\.phase1\.follower\.grip/quat'"
    ):
        load_sidecar(path)
    path.write_bytes(to_bytes({}, pairs()))
    meta = json.loads(str(np.load(path, allow_pickle=False)[META_KEY]))
    meta["paired"]["lift.tray.1"][1]["leader"]["action"] = "wave"
    _rewrite(path, {META_KEY: np.array(json.dumps(meta))})
    with pytest.raises(
        InputError, match=r"'lift\.tray\.1', phase 2, leader: arm step action 'wave'"
    ):
        load_sidecar(path)

"""Offscreen frames show the scene; PNG, MP4 and GIF files are written whole."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

from sas.errors import InputError
from sas.io.atomic import plain_file_mode
from sas.sim.kitchen import KitchenSim
from sas.sim.render import VideoWriter, open_viewer, write_png


@pytest.fixture(scope="module")
def kitchen() -> Iterator[KitchenSim]:
    scene = KitchenSim.build(seed=0)
    yield scene
    scene.close()


def test_a_rendered_frame_is_not_blank(kitchen: KitchenSim) -> None:
    frame = kitchen.render("overview", 320, 240)
    assert frame.shape == (240, 320, 3) and frame.dtype == np.uint8
    assert frame.std() > 20.0
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 100


def test_the_head_camera_sees_the_table(kitchen: KitchenSim) -> None:
    frame = kitchen.render("head_camera", 320, 240).astype(float)
    table_brown = np.array([0.6, 0.45, 0.3]) * 255
    close = np.linalg.norm(frame - table_brown, axis=2) < 60
    assert close.mean() > 0.1


def test_unknown_camera_lists_the_cameras(kitchen: KitchenSim) -> None:
    with pytest.raises(InputError, match="overview"):
        kitchen.render("ceiling", 320, 240)


def test_png_round_trip(kitchen: KitchenSim, tmp_path: Path) -> None:
    frame = kitchen.render("top", 320, 240)
    write_png(tmp_path / "frame.png", frame)
    np.testing.assert_array_equal(iio.imread(tmp_path / "frame.png"), frame)


@pytest.mark.parametrize("suffix", [".mp4", ".gif"])
def test_video_is_written_with_all_frames(kitchen: KitchenSim, tmp_path: Path, suffix: str) -> None:
    path = tmp_path / f"clip{suffix}"
    with VideoWriter(path, fps=10) as video:
        for _ in range(5):
            kitchen.step(50)
            video.append(kitchen.render("overview", 320, 240))
    assert video.frames_written == 5
    assert len(iio.imread(path, index=None)) == 5
    assert [p.name for p in tmp_path.iterdir()] == [path.name]
    assert path.stat().st_mode & 0o777 == plain_file_mode(tmp_path / "never-written")


def test_failed_video_leaves_no_file(kitchen: KitchenSim, tmp_path: Path) -> None:
    path = tmp_path / "clip.mp4"
    with pytest.raises(RuntimeError), VideoWriter(path, fps=10) as video:
        video.append(kitchen.render("overview", 320, 240))
        raise RuntimeError("stop")
    assert list(tmp_path.iterdir()) == []


def test_viewer_without_a_display_says_so(
    kitchen: KitchenSim, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(InputError, match="no display"):
        open_viewer(kitchen.model, kitchen.data)

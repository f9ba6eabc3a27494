"""Offscreen rendering of a MuJoCo scene to frames, PNG files and MP4/GIF videos.

MuJoCo renders offscreen here through EGL (``MUJOCO_GL=egl``, which the ``sas`` command sets
unless the environment names another, before MuJoCo's first import: :mod:`sas.cli.main`;
osmesa does not work on this machine). Shadows and reflections are switched off: with
them a 640x480 frame costs several times more on software OpenGL (about 20-40 ms without).
Videos are written by imageio (``imageio-ffmpeg`` for MP4, Pillow for GIF) to a temporary file
renamed into place when the writer closes, so a reader never sees half a video.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path
from types import TracebackType
from typing import Any

import imageio.v2 as imageio
import imageio.v3 as iio
import mujoco
import numpy as np

from sas.errors import InputError
from sas.io.atomic import plain_file_mode, write_atomic, write_target

#: Video formats :class:`VideoWriter` can write, by file suffix.
VIDEO_SUFFIXES = (".mp4", ".gif")


class SceneRenderer:
    """One offscreen renderer of fixed size for a model, shadows and reflections off."""

    def __init__(self, model: mujoco.MjModel, width: int = 640, height: int = 480) -> None:
        if width > model.vis.global_.offwidth or height > model.vis.global_.offheight:
            raise InputError(
                f"frame {width}x{height} is larger than the model's offscreen buffer "
                f"{model.vis.global_.offwidth}x{model.vis.global_.offheight}"
            )
        self.model = model
        self._renderer = mujoco.Renderer(model, height=height, width=width)
        self._renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False
        self._renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = False

    def render(self, data: mujoco.MjData, camera: str) -> np.ndarray:
        """RGB frame (height, width, 3) uint8 of ``data`` seen from the named camera."""
        if mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_CAMERA, camera) < 0:
            cameras = [self.model.camera(i).name for i in range(self.model.ncam)]
            raise InputError(f"no camera {camera!r}; cameras: {', '.join(cameras)}")
        self._renderer.update_scene(data, camera=camera)
        self._renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False
        self._renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = False
        return np.array(self._renderer.render(), dtype=np.uint8)

    def close(self) -> None:
        """Release the GL context."""
        self._renderer.close()


def write_png(path: str | os.PathLike[str], frame: np.ndarray) -> None:
    """Write an RGB frame (height, width, 3) uint8 as a PNG file, atomically."""
    write_atomic(path, iio.imwrite("<bytes>", frame, extension=".png"))


class VideoWriter(contextlib.AbstractContextManager["VideoWriter"]):
    """Append RGB frames to an MP4 or GIF at ``fps`` frames per second.

    Use as a context manager; the video appears at ``path`` only when the block ends without
    an error (it is written to a temporary file in the same folder, then renamed).
    """

    def __init__(self, path: str | os.PathLike[str], fps: float) -> None:
        self.path = Path(path)
        if self.path.suffix.lower() not in VIDEO_SUFFIXES:
            raise InputError(f"video {self.path} must end in one of {', '.join(VIDEO_SUFFIXES)}")
        if fps <= 0:
            raise InputError(f"video frame rate must be positive, not {fps}")
        self.fps = fps
        self.frames_written = 0
        self._writer: Any = None
        self._tmp_path: Path | None = None
        self._target = self.path

    def __enter__(self) -> VideoWriter:
        target = write_target(self.path)
        try:
            handle, name = tempfile.mkstemp(
                prefix=f".{target.stem}.", suffix=target.suffix, dir=target.parent
            )
        except OSError as error:
            raise InputError(f"cannot write {self.path}: {error.strerror}") from error
        os.close(handle)
        os.chmod(name, plain_file_mode(target))
        self._target = target
        self._tmp_path = Path(name)
        if self.path.suffix.lower() == ".gif":
            self._writer = imageio.get_writer(name, mode="I", duration=1000.0 / self.fps, loop=0)
        else:
            self._writer = imageio.get_writer(
                name, fps=self.fps, codec="libx264", macro_block_size=1, quality=7
            )
        return self

    def append(self, frame: np.ndarray) -> None:
        """Add one RGB frame (height, width, 3) uint8."""
        if self._writer is None:
            raise InputError("VideoWriter.append outside its with-block")
        self._writer.append_data(frame)
        self.frames_written += 1

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        assert self._tmp_path is not None
        self._writer.close()
        self._writer = None
        if exc_type is None:
            os.replace(self._tmp_path, self._target)
        else:
            self._tmp_path.unlink(missing_ok=True)


def open_viewer(model: mujoco.MjModel, data: mujoco.MjData) -> Any:
    """MuJoCo's interactive viewer on ``model``/``data``, if a display exists.

    Returns the passive viewer handle (call ``sync()`` after stepping, ``close()`` at the end);
    raises :class:`InputError` when there is no display (``DISPLAY`` / ``WAYLAND_DISPLAY``
    unset), as on this headless machine, where offscreen rendering is the way to look.
    """
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise InputError("no display for the interactive viewer; render frames or a video instead")
    import mujoco.viewer

    return mujoco.viewer.launch_passive(model, data)

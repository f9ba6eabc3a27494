"""A video of a MuJoCo run: a frame every ``1/fps`` of simulated time, each arm's subtask on it.

:class:`VideoRecorder` is an observer of a :class:`~sas.sim.mujoco_world.MujocoWorld` (called
after every control step): when the simulated time reaches the next frame time it renders the
kitchen from a camera, writes the time and each arm's current subtask on the frame
(:func:`sas.viz.overlay.overlay_text`) and appends it to a :class:`~sas.sim.render.VideoWriter`
(which makes the file appear only when the video is complete). A modest rate such as 10 frames
per second of simulated time keeps rendering short. :func:`video_recording` wraps it for
``sas run --video`` and ``sas demo``.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from sas.errors import InputError
from sas.viz.overlay import subtask_of


class VideoRecorder:
    """Renders ``world`` into ``writer`` at ``fps`` frames per simulated second."""

    def __init__(
        self,
        world: Any,
        writer: Any,
        fps: float = 10.0,
        camera: str = "overview",
        width: int = 640,
        height: int = 480,
    ) -> None:
        if fps <= 0:
            raise InputError(f"the video frame rate must be positive, not {fps}")
        self.world = world
        self.writer = writer
        self.period_s = 1.0 / fps
        self.camera = camera
        self.width = width
        self.height = height
        self._next_s = world.time_s()

    def __call__(self, world: Any) -> None:
        now = world.time_s()
        if now + 1e-9 < self._next_s:
            return
        self.capture()
        while self._next_s <= now + 1e-9:
            self._next_s += self.period_s

    def capture(self) -> None:
        """Render, caption and append one frame now."""
        from sas.viz.overlay import caption_lines, overlay_text

        world = self.world
        frame = world.kitchen.render(self.camera, self.width, self.height)
        running = {arm: world.running_task(arm) for arm in world.arms}
        shown = {arm: subtask_of(task) if task else None for arm, task in running.items()}
        self.writer.append(overlay_text(frame, caption_lines(world.time_s(), shown)))


@contextlib.contextmanager
def video_recording(world: Any, path: str | Path | None, fps: float = 10.0) -> Iterator[None]:
    """Record ``world`` to ``path`` (MP4 or GIF) while the block runs; nothing if ``path`` is
    ``None``. The last frame is the world at the end of the block."""
    if path is None:
        yield
        return
    if not hasattr(world, "add_observer") or not hasattr(world, "kitchen"):
        raise InputError("--video records the MuJoCo world: use it with --world mujoco")
    from sas.sim.render import VideoWriter

    with VideoWriter(path, fps) as writer:
        recorder = VideoRecorder(world, writer, fps)
        world.add_observer(recorder)
        yield
        recorder.capture()

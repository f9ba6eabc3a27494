"""Camera frames of a MuJoCo run, each arm's subtask written on them: live for the page, or
recorded next to the trace (:mod:`sas.web.frames`) for ``sas serve``.

Both are observers of the world (called after every control step, like the video recorder).
:class:`CameraFeed` renders at most ``fps`` times a second of wall time for a live page, so the
page sees a few frames per second without slowing the run much; :class:`FrameRecorder` renders
``fps`` times a second of simulated time (the same frames whatever the machine's speed), and
only when asked (``sas run --frames FPS``): rendering a 480x360 frame costs a few milliseconds,
so the default run renders nothing. They know the world only by what they call (``kitchen``,
``running_task``, ``time_s``, ``arms``), and MuJoCo is imported by the world, not here.
"""

from __future__ import annotations

import contextlib
import io
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from sas.errors import InputError
from sas.web.frames import FrameWriter, frames_path
from sas.web.session import Session

#: Size of the page's frames, pixels.
FRAME_SIZE = (480, 360)


def camera_jpeg(world: Any, camera: str = "overview", size: tuple[int, int] = FRAME_SIZE) -> bytes:
    """The world seen from ``camera`` now, with the time and each arm's subtask, as a JPEG."""
    from PIL import Image

    from sas.viz.overlay import caption_lines, overlay_text, subtask_of

    width, height = size
    frame = world.kitchen.render(camera, width, height)
    running = {arm: world.running_task(arm) for arm in world.arms}
    shown = {arm: subtask_of(task) if task else None for arm, task in running.items()}
    captioned = overlay_text(frame, caption_lines(world.time_s(), shown))
    buffer = io.BytesIO()
    Image.fromarray(captioned).save(buffer, format="JPEG", quality=80)
    return buffer.getvalue()


class CameraFeed:
    """Renders ``world`` from ``camera`` into ``session`` at most ``fps`` times a second."""

    def __init__(
        self,
        session: Session,
        world: Any,
        fps: float = 4.0,
        camera: str = "overview",
        size: tuple[int, int] = FRAME_SIZE,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        if fps <= 0:
            raise ValueError("fps must be positive")
        self.session = session
        self.world = world
        self.period_s = 1.0 / fps
        self.camera = camera
        self.size = size
        self.clock = clock
        self.frames = 0
        self._shot_at = -float("inf")

    def __call__(self, world: Any) -> None:
        now = self.clock()
        if now - self._shot_at < self.period_s:
            return
        self._shot_at = now
        self.capture()

    def capture(self) -> None:
        """Render, caption and publish one frame now."""
        jpeg = camera_jpeg(self.world, self.camera, self.size)
        self.frames += 1
        self.session.publish_frame(jpeg)


class FrameRecorder:
    """Renders ``world`` into ``writer`` at ``fps`` frames per simulated second."""

    def __init__(self, world: Any, writer: FrameWriter, fps: float) -> None:
        self.world = world
        self.writer = writer
        self.period_s = 1.0 / fps
        self._next_s = world.time_s()

    def __call__(self, world: Any) -> None:
        now = world.time_s()
        if now + 1e-9 < self._next_s:
            return
        self.writer.add(now, camera_jpeg(world))
        while self._next_s <= now + 1e-9:
            self._next_s += self.period_s


@contextlib.contextmanager
def frame_recording(world: Any, trace: str, fps: float, header: dict[str, Any]) -> Iterator[None]:
    """Keep ``fps`` camera frames a simulated second next to ``trace`` while the block runs
    (``sas run --frames``)."""
    if not hasattr(world, "add_observer") or not hasattr(world, "kitchen"):
        raise InputError("--frames records the MuJoCo camera: use it with --world mujoco")
    with FrameWriter(frames_path(Path(trace)), header, fps) as writer:
        recorder = FrameRecorder(world, writer, fps)
        recorder(world)  # the world as the run starts: cycle 0 has a frame
        world.add_observer(recorder)
        yield

"""The camera frames of a MuJoCo run for the page, each arm's subtask written on them.

An observer of the world (called after every control step, like the video recorder) that
renders a frame at most ``fps`` times a second of wall time, so the page sees a few frames per
second without slowing the run much. It knows the world only by what it calls (``kitchen``,
``running_task``, ``time_s``, ``arms``), and MuJoCo is imported by the world, not here.
"""

from __future__ import annotations

import io
import time
from collections.abc import Callable
from typing import Any

from sas.web.session import Session


class CameraFeed:
    """Renders ``world`` from ``camera`` into ``session`` at most ``fps`` times a second."""

    def __init__(
        self,
        session: Session,
        world: Any,
        fps: float = 4.0,
        camera: str = "overview",
        size: tuple[int, int] = (480, 360),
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
        from PIL import Image

        from sas.viz.overlay import caption_lines, overlay_text, subtask_of

        world = self.world
        width, height = self.size
        frame = world.kitchen.render(self.camera, width, height)
        running = {arm: world.running_task(arm) for arm in world.arms}
        shown = {arm: subtask_of(task) if task else None for arm, task in running.items()}
        captioned = overlay_text(frame, caption_lines(world.time_s(), shown))
        buffer = io.BytesIO()
        Image.fromarray(captioned).save(buffer, format="JPEG", quality=80)
        self.frames += 1
        self.session.publish_frame(buffer.getvalue())

"""MuJoCo renders offscreen through EGL here: select it before anything imports mujoco."""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

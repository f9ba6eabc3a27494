"""Simulated worlds: the MuJoCo kitchen (physics facts, grasp welds, pouring) and rendering.

Import-light on purpose: MuJoCo is imported by ``sas.sim.kitchen`` and ``sas.sim.render``, not
here, so that symbolic users of ``sas.sim`` do not pay for it. What this does do is choose
MuJoCo's EGL backend (unless the user chose another) before any submodule imports MuJoCo, which
fixes its OpenGL platform at import: offscreen rendering works here only with EGL.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")

"""The dual-arm robot: its description, MuJoCo + Pinocchio models, whole-body IK and controllers.

Import-light on purpose: MuJoCo and Pinocchio are imported by the submodules that need them
(``sas.robot.model``, ``sas.robot.ik``, ``sas.robot.controller``), not here. What this does do
is choose MuJoCo's EGL backend (unless the user chose another) before any submodule imports
MuJoCo, which fixes its OpenGL platform at import: offscreen rendering works here only with EGL.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")

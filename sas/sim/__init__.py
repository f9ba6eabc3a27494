"""Simulated worlds: the MuJoCo kitchen (physics facts, grasp welds, pouring) and rendering.

Import-light on purpose: MuJoCo is imported by ``sas.sim.kitchen`` and ``sas.sim.render``, not
here, so that symbolic users of ``sas.sim`` do not pay for it. MuJoCo's OpenGL platform
(``MUJOCO_GL``) is the program's choice: the ``sas`` command sets it (:mod:`sas.cli.main`).
"""

"""Simulated worlds: the MuJoCo kitchen (physics facts, grasp welds, pouring) and rendering.

Import-light on purpose: MuJoCo is imported by ``sas.sim.kitchen`` and ``sas.sim.render``, not
here, so that symbolic users of ``sas.sim`` do not pay for it.
"""

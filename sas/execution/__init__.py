"""Executing learned primitives on a robot: segment frames, clearance arches, behaviours.

A learned segment (:mod:`sas.teaching.learned_ltm`) stores its positions relative to its target
object and its orientations in the robot base frame. :mod:`sas.execution.frames` re-targets
both to where the object is now, :mod:`sas.execution.clearance` lifts far-object motions over
what is in the way, and :mod:`sas.execution.behaviours` turns a winner of the contention into a
:class:`~sas.world.behaviour.Behaviour` that drives one arm of a
:class:`~sas.execution.plant.Plant` (the MuJoCo world implements it).
"""

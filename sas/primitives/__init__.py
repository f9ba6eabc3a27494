"""Motion primitives learned from one demonstrated segment (the paper's Section III-B).

* :class:`LinearDS` — Far-Object-Actions: a globally stable linear dynamical system
  ``ṗ = −A(p − g)`` (A symmetric positive definite) with a smoothly moving attractor.
* :class:`DMP` — Near-Object-Actions: the paper's Eq. (2), a DMP with Gaussian basis functions.
* :class:`EulerDMP` — the paper's orientation DMP on unwrapped ZYX Euler angles.
* :class:`QuaternionDMP` — a unit-quaternion orientation DMP, free of the Euler singularity.

All share :class:`~sas.primitives.base.Primitive`: ``fit``, ``rollout``, ``initial_state``,
``step`` and a versioned save format (:mod:`sas.primitives.storage`).
"""

from sas.primitives.base import Primitive, PrimitiveState, Trajectory
from sas.primitives.dmp import DMP
from sas.primitives.euler_dmp import EulerDMP
from sas.primitives.linear_ds import LinearDS
from sas.primitives.quaternion_dmp import QuaternionDMP
from sas.primitives.storage import load, load_many, save, save_many

__all__ = [
    "DMP",
    "EulerDMP",
    "LinearDS",
    "Primitive",
    "PrimitiveState",
    "QuaternionDMP",
    "Trajectory",
    "load",
    "load_many",
    "save",
    "save_many",
]

"""A unit-quaternion orientation DMP (Ude et al. 2014), the singularity-free option beyond the
paper's Euler-angle DMP.

Eq. (2) carried over to orientations, in normalised time u = t/τ, with η = τω (ω the angular
velocity in the world frame, rad/s) and e(q) = 2 log(g ∗ q̄) the rotation vector from q to g:

    q' = ½ η ∗ q
    η' = K e(q) − D η − K e(q0) s + K f(s)
    s' = −γ s

f is the same Gaussian-basis forcing term as the position DMP (:mod:`sas.primitives.basis`).
As s → 0 it is the rotational spring-damper K e − D η, which converges to g from any q
(log taken on the short way, so it turns by at most π). Integration: substeps of at most
MAX_SUBSTEP (normalised time) with the exact rotation q ← exp(½ h η) ∗ q and semi-implicit
Euler for η; ``rollout`` is repeated ``step`` (the system is nonlinear).

Fitting: ω and ω̇ from finite differences of the demonstration (on its own time stamps), the
target forcing term f = (η' + D η)/K − e(q) + e(q0) s, and least squares on the basis functions.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Self

import numpy as np
import numpy.typing as npt

from sas.arrays import FloatArray
from sas.errors import InputError
from sas.primitives.base import (
    PrimitiveState,
    Trajectory,
    sample_times,
    validate_demonstration,
    validate_point,
    validate_step,
)
from sas.primitives.basis import DEFAULT_OVERLAP, GaussianBasis
from sas.primitives.dmp import (
    DEFAULT_BASIS_COUNT,
    DEFAULT_FINAL_PHASE,
    DEFAULT_RIDGE,
    DEFAULT_STIFFNESS,
)
from sas.primitives.phase import CanonicalSystem
from sas.primitives.rotations import quaternion_conjugate, quaternion_exp, quaternion_log
from sas.primitives.rotations import quaternion_multiply as qmul

MAX_SUBSTEP = 1e-3
"""Largest integration substep, in normalised time (a thousandth of the duration)."""


@dataclass(frozen=True, eq=False)
class QuaternionDMP:
    """A learned quaternion DMP: ``weights`` shape (n_basis, 3); ``stiffness``/``damping``
    shape (3,); ``start``/``goal`` unit quaternions (w, x, y, z) of the demonstration."""

    weights: FloatArray
    stiffness: FloatArray
    damping: FloatArray
    canonical: CanonicalSystem
    basis: GaussianBasis
    duration_s: float
    start: FloatArray
    goal: FloatArray

    @classmethod
    def fit(
        cls,
        times_s: npt.ArrayLike,
        quaternions: npt.ArrayLike,
        *,
        n_basis: int = DEFAULT_BASIS_COUNT,
        stiffness: npt.ArrayLike = DEFAULT_STIFFNESS,
        damping: npt.ArrayLike | None = None,
        final_phase: float = DEFAULT_FINAL_PHASE,
        ridge: float = DEFAULT_RIDGE,
    ) -> Self:
        """Learn from unit quaternions shape (n, 4) (w, x, y, z) at times shape (n,)."""
        times, points = validate_demonstration(times_s, quaternions, width=4)
        norms = np.linalg.norm(points, axis=1, keepdims=True)
        if np.any(np.abs(norms - 1.0) > 1e-3):
            raise InputError("orientation demonstration must hold unit quaternions (w, x, y, z)")
        unit = _continuous(points / norms)
        gains_k = np.broadcast_to(np.asarray(stiffness, dtype=np.float64), (3,)).copy()
        gains_d = (
            2.0 * np.sqrt(np.abs(gains_k))
            if damping is None
            else np.broadcast_to(np.asarray(damping, dtype=np.float64), (3,)).copy()
        )
        if not (np.all(gains_k > 0.0) and np.all(gains_d > 0.0)):
            raise InputError(f"gains must be positive, got K {gains_k}, D {gains_d}")
        duration = float(times[-1])
        canonical = CanonicalSystem.reaching(final_phase)
        basis = GaussianBasis.spread(n_basis, canonical, DEFAULT_OVERLAP)
        normalised = times / duration
        scaled_rate = duration * _angular_velocity(times, unit)
        scaled_acceleration = np.gradient(scaled_rate, normalised, axis=0)
        start, goal = unit[0], unit[-1]
        phase = canonical.phase(normalised)
        errors = 2.0 * quaternion_log(qmul(goal[None, :], quaternion_conjugate(unit)))
        initial_error = 2.0 * quaternion_log(qmul(goal, quaternion_conjugate(start)))
        targets = (
            (scaled_acceleration + gains_d * scaled_rate) / gains_k
            - errors
            + initial_error * phase[:, None]
        )
        features = basis.features(phase)
        normal = features.T @ features
        normal[np.diag_indices_from(normal)] += ridge * np.trace(normal) / basis.count
        weights = np.asarray(np.linalg.solve(normal, features.T @ targets), dtype=np.float64)
        return cls(weights, gains_k, gains_d, canonical, basis, duration, start, goal)

    def initial_state(
        self, start: npt.ArrayLike, goal: npt.ArrayLike, *, duration_s: float | None = None
    ) -> PrimitiveState:
        """The state at rest at quaternion ``start`` heading for quaternion ``goal``."""
        tau = self.duration_s if duration_s is None else float(duration_s)
        validate_step(1.0, tau)
        origin = _unit("start", start)
        return PrimitiveState(origin, np.zeros(3), 0.0, origin.copy(), _unit("goal", goal), tau)

    def step(self, state: PrimitiveState, dt_s: float) -> PrimitiveState:
        """Advance by ``dt_s`` (substeps of at most MAX_SUBSTEP of the duration)."""
        tau = state.duration_s
        validate_step(dt_s, tau)
        substeps = max(1, int(np.ceil(dt_s / tau / MAX_SUBSTEP - 1e-9)))
        h = dt_s / tau / substeps
        goal = _unit("goal", state.goal)
        initial_error = 2.0 * quaternion_log(qmul(goal, quaternion_conjugate(state.start)))
        times = state.time_s / tau + h * np.arange(substeps, dtype=np.float64)
        phases = self.canonical.phase(times)
        drive = self.stiffness * (
            self.basis.features(phases) @ self.weights - initial_error * phases[:, None]
        )
        orientation, rate = state.position, tau * state.velocity
        for index in range(substeps):
            error = 2.0 * quaternion_log(qmul(goal, quaternion_conjugate(orientation)))
            acceleration = self.stiffness * error - self.damping * rate + drive[index]
            rate = rate + h * acceleration
            orientation = qmul(quaternion_exp(0.5 * h * rate), orientation)
        orientation = orientation / np.linalg.norm(orientation)
        return PrimitiveState(
            orientation, rate / tau, state.time_s + dt_s, state.start, state.goal, tau
        )

    def rollout(
        self,
        start: npt.ArrayLike,
        goal: npt.ArrayLike,
        dt_s: float,
        *,
        duration_s: float | None = None,
        horizon_s: float | None = None,
    ) -> Trajectory:
        """Quaternions shape (m, 4) and angular velocities shape (m, 3) rad/s every ``dt_s``."""
        state = self.initial_state(start, goal, duration_s=duration_s)
        validate_step(dt_s, state.duration_s)
        times = sample_times(dt_s, state.duration_s if horizon_s is None else float(horizon_s))
        orientations = np.empty((times.shape[0], 4))
        rates = np.empty((times.shape[0], 3))
        orientations[0], rates[0] = state.position, state.velocity
        for index in range(1, times.shape[0]):
            state = self.step(state, dt_s)
            orientations[index], rates[index] = state.position, state.velocity
        return Trajectory(times, orientations, rates)

    def to_arrays(self) -> dict[str, FloatArray]:
        """Parameters as plain float64 arrays (for :mod:`sas.primitives.storage`)."""
        return {
            "weights": self.weights,
            "stiffness": self.stiffness,
            "damping": self.damping,
            "gamma": np.array(self.canonical.gamma),
            "centres": self.basis.centres,
            "widths": self.basis.widths,
            "duration_s": np.array(self.duration_s),
            "start": self.start,
            "goal": self.goal,
        }

    @classmethod
    def from_arrays(cls, arrays: dict[str, FloatArray]) -> Self:
        """Rebuild from :meth:`to_arrays` output (keys and finiteness checked by storage)."""
        expected = {
            "weights": (arrays["centres"].shape[0], 3),
            "stiffness": (3,),
            "damping": (3,),
            "gamma": (),
            "widths": arrays["centres"].shape,
            "duration_s": (),
            "start": (4,),
            "goal": (4,),
        }
        for key, shape in expected.items():
            if arrays[key].shape != shape:
                raise InputError(f"array {key!r} has shape {arrays[key].shape}, expected {shape}")
        return cls(
            arrays["weights"],
            arrays["stiffness"],
            arrays["damping"],
            CanonicalSystem(float(arrays["gamma"])),
            GaussianBasis(arrays["centres"], arrays["widths"]),
            float(arrays["duration_s"]),
            arrays["start"],
            arrays["goal"],
        )


def _unit(name: str, quaternion: npt.ArrayLike) -> FloatArray:
    value = validate_point(name, quaternion, 4)
    norm = float(np.linalg.norm(value))
    if abs(norm - 1.0) > 1e-3:
        raise InputError(f"{name} must be a unit quaternion (w, x, y, z), has norm {norm:.4g}")
    unit: FloatArray = value / norm
    return unit


def _continuous(quaternions: FloatArray) -> FloatArray:
    """Flip signs so consecutive quaternions lie in the same hemisphere (q and −q are equal)."""
    signs = np.sign(np.einsum("ij,ij->i", quaternions[1:], quaternions[:-1]))
    signs[signs == 0.0] = 1.0
    flips = np.concatenate([[1.0], np.cumprod(signs)])
    continuous: FloatArray = quaternions * flips[:, None]
    return continuous


def _angular_velocity(times: FloatArray, quaternions: FloatArray) -> FloatArray:
    """World-frame ω shape (n, 3) rad/s by central differences (one-sided at the ends)."""
    ahead = np.concatenate([quaternions[1:], quaternions[-1:]])
    behind = np.concatenate([quaternions[:1], quaternions[:-1]])
    spans = np.concatenate([times[1:], times[-1:]]) - np.concatenate([times[:1], times[:-1]])
    rotation = 2.0 * quaternion_log(qmul(ahead, quaternion_conjugate(behind)))
    rate: FloatArray = rotation / spans[:, None]
    return rate

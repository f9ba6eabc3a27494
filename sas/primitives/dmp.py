"""The DMP of the paper's Eq. (2), used for Near-Object-Actions.

In normalised time u = t/τ (τ the motion's duration), per dimension:

    p' = v                                             (2a)
    v' = K(g − p) − D v − K(g − p0) s + K f(s)         (2b)
    s' = −γ s                                          (2c)

so in real time ṗ = v/τ: ``tau`` scales the motion in time without changing its path. K and D
are diagonal positive definite gains (default K = 156.25, D = 2√K: critically damped), f is the
Gaussian-basis forcing term of :mod:`sas.primitives.basis`, and the term −K(g − p0)s makes the
motion start smoothly for any new start and goal (Hoffmann et al. 2009). Because f(s) and s decay
to 0, what is left is the stable spring-damper K(g − p) − D v: every rollout converges to g, for
any start, goal and weights, and keeps converging if g is changed while running.

Integration is exact for inputs that are linear over a step (:mod:`sas.primitives.discretise`),
with steps of at most MAX_SUBSTEP of the duration (a coarser ``dt`` is split into substeps), so
``rollout`` and ``step`` agree and depend on the step only through the O(h²) input hold.

Fitting (least squares on the trajectory): the rollout from the demonstration's start at rest
is *linear* in the weights, p_k = c_k + M_k w. The weights minimise Σ_k |p_k − p_demo,k|² over
the demonstration's samples (resampled on a uniform grid when its time stamps are not uniform),
with a tiny ridge term. This fits positions directly (no numerical second derivative of noisy
data), and it fits the very discretisation that ``rollout`` uses.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Self

import numpy as np
import numpy.typing as npt

from sas.arrays import FloatArray
from sas.errors import InputError
from sas.primitives.base import (
    MIN_SAMPLES,
    PrimitiveState,
    Trajectory,
    sample_times,
    validate_demonstration,
    validate_point,
    validate_step,
)
from sas.primitives.basis import DEFAULT_OVERLAP, GaussianBasis
from sas.primitives.discretise import (
    discretise,
    forced_response,
    free_response,
    response_kernel,
    shared_response_kernel,
)
from sas.primitives.phase import CanonicalSystem

DEFAULT_STIFFNESS = 156.25
"""K in normalised time (α_z β_z = 25 · 6.25 of the usual DMP literature)."""
DEFAULT_BASIS_COUNT = 30
DEFAULT_FINAL_PHASE = 0.01
DEFAULT_RIDGE = 1e-12
"""Ridge term of the least-squares fit, relative to the mean diagonal of the normal matrix."""
FIT_TAIL = 0.5
"""Length of the at-rest tail added to the fitted samples, in durations."""
MAX_SUBSTEP = 2e-3
"""Largest integration step in normalised time: coarser ``dt`` are split into substeps, which
keeps the second-order error of the input hold below ~5e-5 of the motion's extent."""
MAX_FIT_SAMPLES = 300
"""The fit uses at most this many samples (the demonstration resampled on a uniform grid)."""
UNIFORM_TOLERANCE = 1e-9
"""Time stamps within this fraction of the duration from a uniform grid count as uniform."""


@dataclass(frozen=True, eq=False)
class DMP:
    """A learned DMP. ``weights`` shape (n_basis, d); ``stiffness``/``damping`` shape (d,)
    (K and D, normalised time); ``start``/``goal`` shape (d,) of the demonstration."""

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
        positions: npt.ArrayLike,
        *,
        n_basis: int = DEFAULT_BASIS_COUNT,
        stiffness: npt.ArrayLike = DEFAULT_STIFFNESS,
        damping: npt.ArrayLike | None = None,
        final_phase: float = DEFAULT_FINAL_PHASE,
        ridge: float = DEFAULT_RIDGE,
        max_fit_samples: int = MAX_FIT_SAMPLES,
    ) -> Self:
        """Learn from one demonstration: times shape (n,) in s, positions shape (n, d).

        ``damping`` defaults to 2√K (critical damping). Time stamps may be non-uniform and noisy
        (strictly increasing); positions may be noisy.
        """
        times, points = validate_demonstration(times_s, positions)
        if max_fit_samples < MIN_SAMPLES:
            raise InputError(
                f"max_fit_samples must be at least {MIN_SAMPLES}, got {max_fit_samples}"
            )
        dims = points.shape[1]
        gains_k, gains_d = _gains(stiffness, damping, dims)
        canonical = CanonicalSystem.reaching(final_phase)
        basis = GaussianBasis.spread(n_basis, canonical, DEFAULT_OVERLAP)
        duration = float(times[-1])
        count = min(times.shape[0], max_fit_samples)
        grid = np.linspace(0.0, duration, count)
        if count != times.shape[0] or np.max(np.abs(times - grid)) > UNIFORM_TOLERANCE * duration:
            points = np.stack([np.interp(grid, times, points[:, j]) for j in range(dims)], axis=1)
        start, goal = points[0].copy(), points[-1].copy()
        weights = _fit_weights(points, gains_k, gains_d, canonical, basis, ridge)
        return cls(weights, gains_k, gains_d, canonical, basis, duration, start, goal)

    @property
    def dims(self) -> int:
        """Number of position dimensions d."""
        return int(self.start.shape[0])

    def forcing(self, phase: FloatArray) -> FloatArray:
        """f(s) for phases shape (m,), shape (m, d)."""
        forcing: FloatArray = self.basis.features(phase) @ self.weights
        return forcing

    def rollout(
        self,
        start: npt.ArrayLike,
        goal: npt.ArrayLike,
        dt_s: float,
        *,
        duration_s: float | None = None,
        horizon_s: float | None = None,
        start_velocity: npt.ArrayLike | None = None,
    ) -> Trajectory:
        """The motion from ``start`` to ``goal`` every ``dt_s`` for ``horizon_s`` (default the
        duration ``duration_s``, default the demonstration's), starting at rest unless
        ``start_velocity`` is given. Vectorised: one FFT convolution per rollout."""
        tau = self.duration_s if duration_s is None else float(duration_s)
        validate_step(dt_s, tau)
        origin = validate_point("start", start, self.dims)
        target = validate_point("goal", goal, self.dims)
        velocity = (
            np.zeros(self.dims)
            if start_velocity is None
            else validate_point("start velocity", start_velocity, self.dims)
        )
        horizon = tau if horizon_s is None else float(horizon_s)
        times = sample_times(dt_s, horizon)
        substeps = substep_count(dt_s / tau)
        fine_count = (times.shape[0] - 1) * substeps + 1
        phase, features = _phase_features(
            self.basis, self.canonical, dt_s / tau / substeps, fine_count
        )
        inputs = self.stiffness * (features @ self.weights - (target - origin) * phase[:, None])
        kernel = shared_response_kernel(
            self.stiffness, self.damping, dt_s / tau / substeps, fine_count
        )
        initial = np.stack([origin - target, tau * velocity], axis=1)
        states = (
            free_response(kernel, initial) + forced_response(kernel, inputs.T[:, None, :])[:, 0]
        )[:, :, ::substeps]
        return Trajectory(times, states[:, 0, :].T + target, states[:, 1, :].T / tau)

    def initial_state(
        self,
        start: npt.ArrayLike,
        goal: npt.ArrayLike,
        *,
        duration_s: float | None = None,
        velocity: npt.ArrayLike | None = None,
    ) -> PrimitiveState:
        """The state at ``start`` (at rest unless ``velocity``) heading for ``goal``."""
        tau = self.duration_s if duration_s is None else float(duration_s)
        validate_step(1.0, tau)
        origin = validate_point("start", start, self.dims)
        speed = (
            np.zeros(self.dims)
            if velocity is None
            else validate_point("velocity", velocity, self.dims)
        )
        target = validate_point("goal", goal, self.dims)
        return PrimitiveState(origin.copy(), speed, 0.0, origin.copy(), target, tau)

    def step(self, state: PrimitiveState, dt_s: float) -> PrimitiveState:
        """Advance by ``dt_s`` with the state's current goal (exact for the spring-damper)."""
        tau = state.duration_s
        validate_step(dt_s, tau)
        substeps = substep_count(dt_s / tau)
        substep = dt_s / tau / substeps
        phase = self.canonical.phase(state.time_s / tau + substep * np.arange(substeps + 1.0))
        inputs = self.stiffness * (
            self.forcing(phase) - (state.goal - state.start) * phase[:, None]
        )
        current = np.stack([state.position - state.goal, tau * state.velocity], axis=1)
        current = discretise(self.stiffness, self.damping, substep).advance(current, inputs)
        return PrimitiveState(
            current[:, 0] + state.goal,
            current[:, 1] / tau,
            state.time_s + dt_s,
            state.start,
            state.goal,
            tau,
        )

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
        weights = arrays["weights"]
        dims = arrays["start"].shape[0] if arrays["start"].ndim == 1 else -1
        expected = {
            "weights": (arrays["centres"].shape[0], dims),
            "stiffness": (dims,),
            "damping": (dims,),
            "gamma": (),
            "widths": arrays["centres"].shape,
            "duration_s": (),
            "goal": (dims,),
        }
        for key, shape in expected.items():
            if arrays[key].shape != shape:
                raise InputError(f"array {key!r} has shape {arrays[key].shape}, expected {shape}")
        return cls(
            weights,
            arrays["stiffness"],
            arrays["damping"],
            CanonicalSystem(float(arrays["gamma"])),
            GaussianBasis(arrays["centres"], arrays["widths"]),
            float(arrays["duration_s"]),
            arrays["start"],
            arrays["goal"],
        )


def _phase_features(
    basis: GaussianBasis, canonical: CanonicalSystem, step: float, count: int
) -> tuple[FloatArray, FloatArray]:
    """The phase at ``count`` samples ``step`` apart (normalised time) and the basis features
    there (:meth:`forcing` before its weights), kept (read-only) for the next rollout that
    asks for the same: DMPs fitted with the default basis share it, so a NOA segment's
    position and orientation DMPs, run over the same duration, work it out once, and a trial
    worker once for all its trials. The same numbers (the same function of the same values)."""
    return _kept_phase_features(
        tuple(basis.centres.tolist()), tuple(basis.widths.tolist()), canonical.gamma, step, count
    )


@functools.lru_cache(maxsize=32)
def _kept_phase_features(
    centres: tuple[float, ...], widths: tuple[float, ...], gamma: float, step: float, count: int
) -> tuple[FloatArray, FloatArray]:
    normalised = np.arange(count, dtype=np.float64) * step  # k * step, as rollout had it
    phase = CanonicalSystem(gamma).phase(normalised)
    features = GaussianBasis(np.array(centres), np.array(widths)).features(phase)
    phase.flags.writeable = False
    features.flags.writeable = False
    return phase, features


def substep_count(step: float) -> int:
    """Substeps that keep each integration step within MAX_SUBSTEP (normalised time)."""
    return max(1, int(np.ceil(step / MAX_SUBSTEP - 1e-9)))


def _gains(
    stiffness: npt.ArrayLike, damping: npt.ArrayLike | None, dims: int
) -> tuple[FloatArray, FloatArray]:
    """K and D as arrays shape (d,), checked positive; D defaults to 2√K."""
    gains_k = np.broadcast_to(np.asarray(stiffness, dtype=np.float64), (dims,)).copy()
    gains_d = (
        2.0 * np.sqrt(np.abs(gains_k))
        if damping is None
        else np.broadcast_to(np.asarray(damping, dtype=np.float64), (dims,)).copy()
    )
    for name, gains in (("stiffness K", gains_k), ("damping D", gains_d)):
        if not (np.all(np.isfinite(gains)) and np.all(gains > 0.0)):
            raise InputError(f"DMP {name} must be positive (positive definite), got {gains}")
    return gains_k, gains_d


def _fit_weights(
    points: FloatArray,
    gains_k: FloatArray,
    gains_d: FloatArray,
    canonical: CanonicalSystem,
    basis: GaussianBasis,
    ridge: float,
) -> FloatArray:
    """Least-squares weights shape (n_basis, d) for uniformly sampled points shape (n, d).

    The fitted samples are the demonstration followed by a tail of ``FIT_TAIL`` durations at
    rest at the goal, so that the learned forcing term does not pull the motion away from the
    goal after the demonstrated duration (while f decays). Dimensions with equal gains share one
    design matrix.
    """
    count, dims = points.shape
    start, goal = points[0], points[-1]
    tail = round(FIT_TAIL * (count - 1))
    phase = canonical.phase(np.arange(count + tail) / (count - 1))
    features = basis.features(phase)
    targets = np.concatenate([points - goal, np.zeros((tail, dims))])
    weights = np.empty((basis.count, dims))
    gains = np.stack([gains_k, gains_d], axis=1)
    for pair in np.unique(gains, axis=0):
        group = np.flatnonzero(np.all(gains == pair, axis=1))
        stiffness = float(pair[0])
        kernel = response_kernel(discretise(pair[:1], pair[1:], 1.0 / (count - 1)), count + tail)
        inputs = stiffness * np.concatenate([features.T, -phase[None, :]])
        responses = forced_response(kernel, inputs[None], positions_only=True)[0, :, 0, :]
        design, phase_response = responses[:-1], responses[-1]
        # free response to (p0 − g, 0) plus response to −K (g − p0) s, both ∝ (g − p0)
        baseline = np.outer(phase_response - kernel.powers[0, :, 0, 0], goal[group] - start[group])
        normal = design @ design.T
        normal[np.diag_indices_from(normal)] += ridge * np.trace(normal) / basis.count
        right = design @ (targets[:, group] - baseline)
        weights[:, group] = np.linalg.solve(normal, right)
    return weights

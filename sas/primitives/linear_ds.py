"""The linear dynamical system of the paper's Far-Object-Actions, shaped like a human reach.

The paper models a FOA as ṗ = −A(p − g) with A symmetric positive definite: globally stable,
it always ends at g. Its speed is largest at the start (an exponential profile), unlike a human
reach (bell-shaped, ~min-jerk). So the attractor moves instead of jumping to g:

    ṗ = sat_vmax(−A (p − r(t))),   r(t) = m(t) + A⁻¹ ṁ(t),
    m(t) = p0 + (g − p0) σ(t/T),   σ(x) = 10x³ − 15x⁴ + 6x⁵ (min-jerk), σ = 1 for t ≥ T.

From p0 the solution is exactly p = m: a smooth start (ṗ(0) = 0, p̈(0) = 0), a bell-shaped
speed profile and arrival at g at t = T, the demonstration's duration (or the ``duration_s``
asked for). Pushed off that path (or given a new goal, or a start other than p0) the DS pulls back
towards it with the fitted gain A. sat_vmax scales the velocity down to the speed limit vmax.

**Global stability.** For t ≥ T, r = g and the system is ṗ = −c(p) A (p − g) with
c = min(1, vmax/|A(p − g)|) ∈ (0, 1]: V = |p − g|² has V̇ = −2c (p − g)ᵀA(p − g) < 0 for p ≠ g,
since A is positive definite, so p → g from anywhere (first at most at speed vmax, then
exponentially). Before T the input r is bounded and the time is finite, so the state stays
bounded. The discrete step inherits this: with E = e^{−A dt} (symmetric, eigenvalues in (0, 1))
a step is p' − g = (I − c(I − E))(p − g), a contraction for every c ∈ (0, 1].

**Fitting A.** As in the paper, least squares of the demonstrated velocities on ṗ = −A(p − g)
(velocities from finite differences on the demo's own time stamps), symmetrised and projected
onto eigenvalues in [GAIN_RANGE[0]/T, GAIN_RANGE[1]/T]. Directions the demonstration does not
excite (a straight reach excites one) get the mean fitted gain. Reproduction: the path is the
straight min-jerk line from p0 to g, so the error to a demonstration is how far the human
deviated from it (stated in docs/primitives.md and tested on a noisy min-jerk reach).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Self

import numpy as np
import numpy.typing as npt

from sas.arrays import FloatArray
from sas.arrays import length as vector_length
from sas.errors import InputError
from sas.primitives.base import (
    PrimitiveState,
    Trajectory,
    sample_times,
    validate_demonstration,
    validate_point,
    validate_step,
)

GAIN_RANGE = (5.0, 100.0)
"""Allowed eigenvalues of A, in units of 1/duration."""
SPEED_LIMIT_FACTOR = 2.0
"""Default speed limit: this many times the demonstration's peak speed."""
EXCITATION = 1e-4
"""Relative spread below which a direction counts as not excited by the demonstration."""


@dataclass(frozen=True, eq=False)
class LinearDS:
    """A learned linear DS. ``gain`` A shape (d, d), symmetric positive definite, 1/s;
    ``max_speed`` the speed limit in position units per second; ``start``/``goal`` shape (d,)
    and ``duration_s`` of the demonstration."""

    gain: FloatArray
    max_speed: float
    duration_s: float
    start: FloatArray
    goal: FloatArray
    #: Step matrices by step size (:meth:`_transition`), filled on first use.
    _transitions: dict[float, tuple[FloatArray, FloatArray]] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )

    def __post_init__(self) -> None:
        if not np.all(np.isfinite(self.gain)):
            raise InputError(f"LinearDS gain must be finite, got {self.gain}")
        eigenvalues = np.linalg.eigvalsh(0.5 * (self.gain + self.gain.T))
        if not np.allclose(self.gain, self.gain.T) or eigenvalues.min() <= 0.0:
            raise InputError(f"LinearDS gain must be symmetric positive definite, got {self.gain}")
        if not (np.isfinite(self.max_speed) and self.max_speed > 0.0):
            raise InputError(f"LinearDS speed limit must be positive, got {self.max_speed!r}")

    @classmethod
    def fit(
        cls,
        times_s: npt.ArrayLike,
        positions: npt.ArrayLike,
        *,
        max_speed: float | None = None,
    ) -> Self:
        """Learn from one demonstration: times shape (n,) in s, positions shape (n, d).

        ``max_speed`` (position units per second; pass the robot's limit) defaults to
        SPEED_LIMIT_FACTOR × the larger of the demonstration's peak speed and the min-jerk
        path's (1.875 |g − p0| / T).
        """
        times, points = validate_demonstration(times_s, positions)
        duration = float(times[-1])
        start, goal = points[0].copy(), points[-1].copy()
        velocities = np.gradient(points, times, axis=0)
        gain = _fit_gain(points - goal, velocities, duration)
        if max_speed is None:
            demo_peak = float(np.max(np.linalg.norm(velocities, axis=1)))
            path_peak = 1.875 * float(np.linalg.norm(goal - start)) / duration
            extent = float(np.max(np.abs(points - start)))
            if extent <= 1e-12 * max(1.0, float(np.max(np.abs(start)))):
                raise InputError("the demonstration does not move: pass max_speed explicitly")
            max_speed = SPEED_LIMIT_FACTOR * max(demo_peak, path_peak)
        return cls(gain, float(max_speed), duration, start, goal)

    @property
    def dims(self) -> int:
        """Number of position dimensions d."""
        return int(self.start.shape[0])

    def attractor(self, state: PrimitiveState, time_s: float) -> FloatArray:
        """r(t) = m(t) + A⁻¹ ṁ(t) for the state's start, goal and duration, shape (d,)."""
        fraction = min(max(time_s / state.duration_s, 0.0), 1.0)
        progress = fraction**3 * (10.0 - 15.0 * fraction + 6.0 * fraction**2)
        rate = 30.0 * fraction**2 * (1.0 - fraction) ** 2 / state.duration_s
        offset = state.goal - state.start
        path: FloatArray = state.start + progress * offset
        return path + np.linalg.solve(self.gain, rate * offset)

    def initial_state(
        self,
        start: npt.ArrayLike,
        goal: npt.ArrayLike,
        *,
        duration_s: float | None = None,
    ) -> PrimitiveState:
        """The state at rest at ``start`` heading for ``goal``."""
        duration = self.duration_s if duration_s is None else float(duration_s)
        validate_step(1.0, duration)
        origin = validate_point("start", start, self.dims)
        target = validate_point("goal", goal, self.dims)
        return PrimitiveState(
            origin.copy(), np.zeros(self.dims), 0.0, origin.copy(), target, duration
        )

    def step(self, state: PrimitiveState, dt_s: float) -> PrimitiveState:
        """Advance by ``dt_s``: exact for an attractor linear over the step, then speed-limited."""
        validate_step(dt_s, state.duration_s)
        return self._advance(state, dt_s, self.attractor(state, state.time_s))[0]

    def _advance(
        self, state: PrimitiveState, dt_s: float, here: FloatArray
    ) -> tuple[PrimitiveState, FloatArray]:
        """:meth:`step` from ``here``, the attractor at the state's time; also the attractor at
        the new time, which is the next step's ``here`` (a rollout computes each once)."""
        transition, lag = self._transition(dt_s)
        there = self.attractor(state, state.time_s + dt_s)
        unlimited = there + transition @ (state.position - here) - lag @ (there - here)
        displacement = unlimited - state.position
        limit = self.max_speed * dt_s
        length = float(np.linalg.norm(displacement))
        if length > limit:
            displacement *= limit / length
        position = state.position + displacement
        velocity = -self.gain @ (position - there)
        speed = float(np.linalg.norm(velocity))
        if speed > self.max_speed:
            velocity *= self.max_speed / speed
        moved = PrimitiveState(
            position, velocity, state.time_s + dt_s, state.start, state.goal, state.duration_s
        )
        return moved, there

    def _transition(self, dt_s: float) -> tuple[FloatArray, FloatArray]:
        """``e^{-A dt}`` and the lag matrix of a step of ``dt_s``, worked out once per step
        size (a rollout takes hundreds of steps of the same size)."""
        found = self._transitions.get(dt_s)
        if found is None:
            eigenvalues, vectors = np.linalg.eigh(self.gain)
            decay = np.exp(-eigenvalues * dt_s)
            transition = (vectors * decay) @ vectors.T
            lag = (vectors * ((1.0 - decay) / (eigenvalues * dt_s))) @ vectors.T
            found = (transition, lag)
            self._transitions[dt_s] = found
        return found

    def rollout(
        self,
        start: npt.ArrayLike,
        goal: npt.ArrayLike,
        dt_s: float,
        *,
        duration_s: float | None = None,
        horizon_s: float | None = None,
    ) -> Trajectory:
        """The motion from ``start`` to ``goal`` every ``dt_s`` for ``horizon_s`` (default the
        duration): repeated :meth:`step`, since the speed limit makes the system nonlinear. The
        attractor does not depend on the state, so it is worked out for every sample first (one
        batched solve, the same numbers as :meth:`attractor`'s), and so is the lag term of each
        step, ``lag (r_k+1 - r_k)``; the loop only steps the positions, and the velocities,
        which do not feed back, follow from them all at once. Batched as stacked matmuls (one
        matrix-vector or dot product per sample, as a step works it out, not einsum or a
        product with a transpose, whose sums may round differently): the same numbers as
        :meth:`step` (tested)."""
        state = self.initial_state(start, goal, duration_s=duration_s)
        validate_step(dt_s, state.duration_s)
        times = sample_times(dt_s, state.duration_s if horizon_s is None else float(horizon_s))
        positions = np.empty((times.shape[0], self.dims))
        velocities = np.empty_like(positions)
        positions[0], velocities[0] = state.position, state.velocity
        clock = [state.time_s]
        for _ in range(1, times.shape[0]):
            clock.append(clock[-1] + dt_s)  # a step's time, as step() advances it
        attractors = self._attractors(state, clock)
        transition, lag = self._transition(dt_s)
        lags = np.matmul(lag, (attractors[1:] - attractors[:-1])[:, :, None])[:, :, 0]
        limit = self.max_speed * dt_s
        position = state.position
        # the rows as lists of views made at once, and the product by ndarray.dot: the same
        # BLAS matrix-vector product as step()'s "@", at half its cost for a 3-vector
        rows = list(attractors)
        steps = zip(range(1, len(rows)), rows[:-1], rows[1:], list(lags), strict=True)
        for index, here, there, lag_term in steps:
            unlimited = there + transition.dot(position - here) - lag_term
            displacement = unlimited - position
            length = vector_length(displacement)
            if length > limit:
                displacement *= limit / length
            position = position + displacement
            positions[index] = position
        velocities[1:] = self._velocities(positions[1:] - attractors[1:])
        return Trajectory(times, positions, velocities)

    def _velocities(self, offsets_m: FloatArray) -> FloatArray:
        """``-A (x - r)`` of each of ``offsets_m`` (n, d: the positions' offsets from their
        attractors), each scaled down to ``max_speed`` if faster: :meth:`step`'s velocity."""
        velocities: FloatArray = np.matmul(-self.gain, offsets_m[:, :, None])[:, :, 0]
        speeds = np.sqrt(np.matmul(velocities[:, None, :], velocities[:, :, None])[:, 0, 0])
        fast = speeds > self.max_speed
        velocities[fast] *= (self.max_speed / speeds[fast])[:, None]
        return velocities

    def _attractors(self, state: PrimitiveState, times_s: list[float]) -> FloatArray:
        """:meth:`attractor` at each of ``times_s``, shape (n, d), batched over the times: its
        scalars as arrays in the same order of operations, the powers by ``pow`` as Python's
        ``**`` takes them (an array exponent: numpy squares for a scalar 2, as ``x * x``,
        which differs from ``pow(x, 2)`` in the last bit of one number in a thousand), and
        its vectors and solve."""
        duration_s = state.duration_s
        fraction = np.minimum(np.maximum(np.array(times_s) / duration_s, 0.0), 1.0)
        square, cube = np.full_like(fraction, 2.0), np.full_like(fraction, 3.0)
        squared = np.power(fraction, square)
        progress = np.power(fraction, cube) * (10.0 - 15.0 * fraction + 6.0 * squared)
        rate = 30.0 * squared * np.power(1.0 - fraction, square) / duration_s
        offset = state.goal - state.start
        paths = state.start + progress[:, None] * offset
        pushes = (rate[:, None] * offset)[:, :, None]
        gains = np.broadcast_to(self.gain, (len(times_s), *self.gain.shape))
        solved: FloatArray = paths + np.linalg.solve(gains, pushes)[:, :, 0]
        return solved

    def to_arrays(self) -> dict[str, FloatArray]:
        """Parameters as plain float64 arrays (for :mod:`sas.primitives.storage`)."""
        return {
            "gain": self.gain,
            "max_speed": np.array(self.max_speed),
            "duration_s": np.array(self.duration_s),
            "start": self.start,
            "goal": self.goal,
        }

    @classmethod
    def from_arrays(cls, arrays: dict[str, FloatArray]) -> Self:
        """Rebuild from :meth:`to_arrays` output (keys and finiteness checked by storage)."""
        dims = arrays["start"].shape[0] if arrays["start"].ndim == 1 else -1
        expected = {"gain": (dims, dims), "max_speed": (), "duration_s": (), "goal": (dims,)}
        for key, shape in expected.items():
            if arrays[key].shape != shape:
                raise InputError(f"array {key!r} has shape {arrays[key].shape}, expected {shape}")
        return cls(
            arrays["gain"],
            float(arrays["max_speed"]),
            float(arrays["duration_s"]),
            arrays["start"],
            arrays["goal"],
        )


def _fit_gain(errors: FloatArray, velocities: FloatArray, duration_s: float) -> FloatArray:
    """Least squares ṗ ≈ −A e over the samples, symmetric, eigenvalues clipped to GAIN_RANGE.

    Fitted in the principal directions of the errors e = p − g that the demonstration excites
    (spread above EXCITATION of the largest); the others get the mean fitted gain.
    """
    spreads, directions = np.linalg.eigh(errors.T @ errors)
    low, high = GAIN_RANGE[0] / duration_s, GAIN_RANGE[1] / duration_s
    excited = spreads > EXCITATION * float(spreads.max())
    if not np.any(excited):
        return low * np.eye(errors.shape[1])  # the hand stood still: the slowest allowed gain
    basis = directions[:, excited]
    coordinates, rates = errors @ basis, velocities @ basis
    raw = -np.linalg.lstsq(coordinates, rates, rcond=None)[0].T
    eigenvalues, vectors = np.linalg.eigh(0.5 * (raw + raw.T))
    clipped = np.clip(eigenvalues, low, high)
    excited_axes = basis @ vectors
    rest = directions[:, ~excited]
    gain: FloatArray = (excited_axes * clipped) @ excited_axes.T + float(np.mean(clipped)) * (
        rest @ rest.T
    )
    return 0.5 * (gain + gain.T)

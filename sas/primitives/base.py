"""What every motion primitive offers: the data it produces and the calls others code against.

A primitive is learned from one demonstrated segment with ``fit(times_s, positions)`` and then
generates motion two ways:

* ``rollout(start, goal, dt_s)`` — a whole :class:`Trajectory` at once (may be vectorised);
* ``initial_state(start, goal)`` then ``step(state, dt_s)`` repeatedly — the online controller's
  use, where the goal may be changed at any step with :meth:`PrimitiveState.with_goal`
  (e.g. the target object moved).

Both give the same samples (tested). ``duration_s`` is the demonstration's duration; passing a
different ``duration_s`` to ``rollout``/``initial_state`` scales the motion in time.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Protocol, Self

import numpy as np
import numpy.typing as npt

from sas.arrays import FloatArray
from sas.errors import InputError

MIN_SAMPLES = 10
"""Fewest samples a demonstration must have to be fitted."""


@dataclass(frozen=True, eq=False)
class Trajectory:
    """Samples of a generated motion.

    ``times_s`` shape (m,) from 0; ``positions`` shape (m, d); ``velocities`` shape (m, d) in
    position units per second. (For :class:`~sas.primitives.QuaternionDMP` positions are unit
    quaternions (w, x, y, z), shape (m, 4), and velocities angular velocities, shape (m, 3), rad/s.)
    """

    times_s: FloatArray
    positions: FloatArray
    velocities: FloatArray


@dataclass(frozen=True, eq=False)
class PrimitiveState:
    """The state the online controller carries from one ``step`` to the next.

    ``position``/``velocity`` shape (d,) are the current values (they may be overwritten with
    measured ones for closed-loop use); ``time_s`` is the time since the primitive started (its
    phase is derived from it); ``start`` is where it started (p0 of Eq. 2); ``goal`` is the current
    goal, settable at any step; ``duration_s`` is the (possibly scaled) duration of the motion.
    """

    position: FloatArray
    velocity: FloatArray
    time_s: float
    start: FloatArray
    goal: FloatArray
    duration_s: float

    def with_goal(self, goal: npt.ArrayLike) -> PrimitiveState:
        """The same state heading for a new goal (the motion adapts from here on)."""
        new_goal = np.asarray(goal, dtype=np.float64)
        if new_goal.shape != self.goal.shape:
            raise InputError(f"new goal has shape {new_goal.shape}, expected {self.goal.shape}")
        return dataclasses.replace(self, goal=new_goal.copy())


class Primitive(Protocol):
    """The interface shared by :class:`LinearDS`, :class:`DMP`, :class:`EulerDMP` and
    :class:`QuaternionDMP`."""

    @property
    def duration_s(self) -> float:
        """Duration of the demonstration it was fitted on."""
        ...

    @property
    def start(self) -> FloatArray:
        """First position of the demonstration, shape (d,)."""
        ...

    @property
    def goal(self) -> FloatArray:
        """Last position of the demonstration, shape (d,)."""
        ...

    @classmethod
    def fit(cls, times_s: npt.ArrayLike, positions: npt.ArrayLike, /) -> Self:
        """Learn from one demonstration: times shape (n,), positions shape (n, d)."""
        ...

    def rollout(
        self,
        start: npt.ArrayLike,
        goal: npt.ArrayLike,
        dt_s: float,
        *,
        duration_s: float | None = None,
        horizon_s: float | None = None,
    ) -> Trajectory:
        """The whole motion from ``start`` to ``goal`` sampled every ``dt_s`` for ``horizon_s``
        (default: the duration)."""
        ...

    def initial_state(
        self, start: npt.ArrayLike, goal: npt.ArrayLike, *, duration_s: float | None = None
    ) -> PrimitiveState:
        """The state at rest at ``start`` heading for ``goal``."""
        ...

    def step(self, state: PrimitiveState, dt_s: float) -> PrimitiveState:
        """Advance the state by ``dt_s`` seconds."""
        ...

    def to_arrays(self) -> dict[str, FloatArray]:
        """Its parameters as plain float arrays (see :mod:`sas.primitives.storage`)."""
        ...

    @classmethod
    def from_arrays(cls, arrays: dict[str, FloatArray]) -> Self:
        """Rebuild from :meth:`to_arrays` output."""
        ...


def validate_demonstration(
    times_s: npt.ArrayLike, positions: npt.ArrayLike, *, width: int | None = None
) -> tuple[FloatArray, FloatArray]:
    """Check a demonstration and return it as float arrays (times from 0, positions (n, d)).

    Raises :class:`InputError` saying what is wrong: shapes, too few samples (fewer than
    :data:`MIN_SAMPLES`), non-finite values, or times that do not strictly increase.
    """
    times = np.asarray(times_s, dtype=np.float64)
    points = np.asarray(positions, dtype=np.float64)
    if times.ndim != 1:
        raise InputError(f"demonstration times must have shape (n,), got {times.shape}")
    if points.ndim == 1:
        points = points[:, None]
    if points.ndim != 2 or points.shape[0] != times.shape[0]:
        raise InputError(
            f"demonstration positions must have shape (n, d) with n = {times.shape[0]} "
            f"(one row per time stamp), got {points.shape}"
        )
    if width is not None and points.shape[1] != width:
        raise InputError(f"demonstration positions must have {width} columns, got {points.shape}")
    if times.shape[0] < MIN_SAMPLES:
        raise InputError(
            f"demonstration has {times.shape[0]} samples, at least {MIN_SAMPLES} are needed"
        )
    if not np.all(np.isfinite(times)):
        raise InputError(f"demonstration times are not finite at index {_first_bad(times)}")
    if not np.all(np.isfinite(points)):
        raise InputError(f"demonstration positions are not finite at row {_first_bad(points)}")
    steps = np.diff(times)
    if np.any(steps <= 0.0):
        index = int(np.argmax(steps <= 0.0))
        raise InputError(
            f"demonstration times must strictly increase; time {times[index + 1]!r} at index "
            f"{index + 1} follows {times[index]!r}"
        )
    return times - times[0], points


def validate_point(name: str, value: npt.ArrayLike, width: int) -> FloatArray:
    """Check a start or goal: finite, shape (width,)."""
    point = np.asarray(value, dtype=np.float64)
    if point.shape != (width,):
        raise InputError(f"{name} must have shape ({width},), got {point.shape}")
    if not np.all(np.isfinite(point)):
        raise InputError(f"{name} must be finite, got {point.tolist()}")
    return point


def validate_step(dt_s: float, duration_s: float) -> None:
    """Check a time step and a duration: both finite and positive."""
    if not (np.isfinite(dt_s) and dt_s > 0.0):
        raise InputError(f"time step must be a positive number of seconds, got {dt_s!r}")
    if not (np.isfinite(duration_s) and duration_s > 0.0):
        raise InputError(f"duration must be a positive number of seconds, got {duration_s!r}")


def sample_times(dt_s: float, horizon_s: float) -> FloatArray:
    """Times 0, dt, 2 dt, … up to ``horizon_s`` (included when it is a whole number of steps)."""
    count = int(np.floor(horizon_s / dt_s + 1e-9)) + 1
    return np.arange(count, dtype=np.float64) * dt_s


def _first_bad(values: FloatArray) -> int:
    bad = ~np.isfinite(values)
    return int(np.argmax(bad.reshape(bad.shape[0], -1).any(axis=1)))

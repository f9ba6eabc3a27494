"""Lifting a far-object action over what is in its way (beyond the paper's straight FOA).

A FOA's linear DS (:class:`~sas.primitives.LinearDS`) moves the hand along the straight line
from where it is to its goal. The teacher's hand did not: it rose from the bottle it had just
left, travelled over the other objects and came down onto the next one, and a carried bottle was
lifted off the table first. Executed straight, a reach would sweep through the caps of the
bottles in between (and of its own target), and a carry would drag the bottle across the table.

So the executed motion reshapes the DS output as a function of the DS's own progress ``u``
along its line (0 at its start, 1 at its goal), which is smooth in time (the DS starts and stops
at rest): it **lifts** by ``H_s`` above the start during the first ``ramp`` of the progress,
**travels** along the line raised by a height going linearly from ``H_s`` to ``H_g``, and
**lowers** by ``H_g`` onto the goal during the last ``ramp``::

    p(u) = p0 + w(u) (g - p0) + r + h(u) z
    w(u) = S((u - a) / (1 - 2a)),   h(u) = (1 - w) H_s S(u / a) + w H_g S((1 - u) / a)

with ``S`` the smoothstep 3x^2 - 2x^3 clipped to [0, 1], ``a`` the ramp and ``r`` the DS's small
deviation from its line. A flat arch (``H_s = H_g = 0``: nothing in the way) leaves the DS
output as it is. The start and the goal are kept (h = 0, w in {0, 1} there). ``H_s`` and
``H_g`` are the smallest heights (2 cm steps, total first) for which, during the travel, the free
hand (or the bottom of what it carries) passes above every bottle it comes near and a carried
object stays above the table (or the pizza, over it); if none up to ``max_height_m`` does, the
pair with the largest margin. The vertical lift and lowering happen where the teacher's hand was.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sas.primitives.base import FloatArray


@dataclass(frozen=True)
class Surroundings:
    """What a motion must clear, world frame, metres.

    ``obstacles_m`` shape (k, 3) are the centres of the upright objects not involved in the
    motion (bottles: radius ``obstacle_radius_m``, top ``obstacle_top_m`` above the centre);
    ``pizza_m`` (3,) and ``pizza_radius_m`` the disc a carried bottle must pass above;
    ``table_z_m`` the table top. The free hand is a ball of ``hand_radius_m``; whatever passes
    within ``side_margin_m`` (horizontally) of an obstacle must pass ``lift_margin_m`` above it.
    """

    obstacles_m: FloatArray
    pizza_m: FloatArray
    pizza_radius_m: float
    table_z_m: float
    obstacle_radius_m: float = 0.03
    obstacle_top_m: float = 0.11
    hand_radius_m: float = 0.06
    side_margin_m: float = 0.03
    lift_margin_m: float = 0.03


@dataclass(frozen=True)
class Carried:
    """A held object's centre and bottom as offsets (3,) m from the hand, world axes."""

    centre_offset_m: FloatArray
    bottom_offset_m: FloatArray
    radius_m: float


@dataclass(frozen=True)
class Arch:
    """Lift, travel and lower over the line from ``start_m`` to ``goal_m`` (local frame)."""

    start_m: FloatArray
    goal_m: FloatArray
    lift_m: float = 0.0
    lower_m: float = 0.0
    ramp: float = 0.25

    def progress(self, position_m: FloatArray) -> float:
        """u in [0, 1]: the projection of ``position_m`` (3,) on the line, as a fraction."""
        line = self.goal_m - self.start_m
        length2 = float(line @ line)
        if length2 < 1e-12:
            return 1.0
        return float(np.clip((np.asarray(position_m) - self.start_m) @ line / length2, 0.0, 1.0))

    def apply(self, position_m: FloatArray) -> FloatArray:
        """The reshaped position (3,) of a DS position ``position_m`` (3,); the DS position
        itself when the arch is flat."""
        if self.lift_m == 0.0 and self.lower_m == 0.0:
            return np.asarray(position_m, dtype=np.float64)
        u = self.progress(position_m)
        line = self.goal_m - self.start_m
        residual = np.asarray(position_m) - (self.start_m + u * line)
        travel, height = profile(u, self.lift_m, self.lower_m, self.ramp)
        reshaped: FloatArray = (
            self.start_m + float(travel) * line + residual + np.array([0.0, 0.0, float(height)])
        )
        return reshaped


def smoothstep(x: float | FloatArray) -> FloatArray:
    """S(x) = 3x^2 - 2x^3 on x clipped to [0, 1]."""
    clipped = np.clip(np.asarray(x, dtype=np.float64), 0.0, 1.0)
    values: FloatArray = clipped * clipped * (3.0 - 2.0 * clipped)
    return values


def profile(
    u: float | FloatArray, lift_m: float, lower_m: float, ramp: float
) -> tuple[FloatArray, FloatArray]:
    """Travel fraction w(u) and height h(u) of the arch (see the module docstring)."""
    progress = np.asarray(u, dtype=np.float64)
    travel = smoothstep((progress - ramp) / (1.0 - 2.0 * ramp))
    height = (1.0 - travel) * lift_m * smoothstep(progress / ramp) + travel * lower_m * smoothstep(
        (1.0 - progress) / ramp
    )
    return travel, height


def arch(
    start_m: FloatArray,
    goal_m: FloatArray,
    surroundings: Surroundings,
    carried: Carried | None = None,
    max_height_m: float = 0.30,
    samples: int = 41,
) -> tuple[float, float]:
    """The lift ``H_s`` and lowering ``H_g`` (m) of the arch over the world line ``start_m`` ->
    ``goal_m`` (see the module docstring)."""
    w = np.linspace(0.0, 1.0, samples)
    start, goal = np.asarray(start_m), np.asarray(goal_m)
    line = start + np.outer(w, goal - start)
    heights = np.arange(0.0, max_height_m + 1e-9, 0.02)
    pairs = sorted(
        ((float(hs), float(hg)) for hs in heights for hg in heights), key=lambda p: (sum(p), p)
    )
    best, best_margin = (0.0, 0.0), -np.inf
    for lift, lower in pairs:
        raised = line.copy()
        raised[:, 2] += (1.0 - w) * lift + w * lower
        margin = _margin(raised, surroundings, carried)
        if margin >= 0.0:
            return lift, lower
        if margin > best_margin:
            best, best_margin = (lift, lower), margin
    return best


def _margin(path_m: FloatArray, surroundings: Surroundings, carried: Carried | None) -> float:
    """Smallest slack (m) of every clearance along the travel ``path_m`` (n, 3); negative if
    violated: the lowest point of what moves (the free hand's ball, or the carried object's
    bottom) must pass above every obstacle it comes near horizontally, and a carried object's
    bottom above the table (or the pizza)."""
    if carried is None:
        lowest_z = path_m[:, 2] - surroundings.hand_radius_m
        axis_xy = path_m[:, :2]
        radius = surroundings.hand_radius_m
    else:
        lowest_z = path_m[:, 2] + carried.bottom_offset_m[2]
        axis_xy = path_m[:, :2] + carried.centre_offset_m[:2]
        radius = carried.radius_m
    margins = [np.inf]
    obstacles = surroundings.obstacles_m
    if obstacles.size:
        apart = np.linalg.norm(axis_xy[:, None, :] - obstacles[None, :, :2], axis=2)
        near = apart < radius + surroundings.obstacle_radius_m + surroundings.side_margin_m
        over = obstacles[None, :, 2] + surroundings.obstacle_top_m + surroundings.lift_margin_m
        slack = np.where(near, lowest_z[:, None] - over, np.inf)
        margins.append(float(np.min(slack)))
    if carried is not None:
        over_pizza = (
            np.linalg.norm(axis_xy - surroundings.pizza_m[:2], axis=1)
            < surroundings.pizza_radius_m + carried.radius_m
        )
        support = np.where(over_pizza, surroundings.pizza_m[2], surroundings.table_z_m)
        margins.append(float(np.min(lowest_z - support - surroundings.lift_margin_m)))
    return float(min(margins))

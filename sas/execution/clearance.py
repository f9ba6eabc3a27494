"""Lifting a far-object action over what is in its way (beyond the paper's straight FOA).

A FOA's linear DS (:class:`~sas.primitives.LinearDS`) moves the hand along the straight line
from where it is to its goal. The teacher's hand did not: it arched over the other objects, and a
carried bottle was lifted off the table first. Executed straight, a reach would sweep through
the caps of the bottles in between and a carry would drag the bottle across the table. So the
executed motion adds a vertical bump to the DS output, as a function of the DS's own progress
``u`` along the line (0 at its start, 1 at its goal):

    p = p_DS + h(u) z,     h(u) = H (1 - (2u - 1)^4)

which rises steeply (a lift), is flat over the middle and descends steeply onto the goal (a
put-down), vanishes at both ends (the DS's start and goal are kept) and is smooth in time because
``u`` is (the DS starts and stops at rest). ``H`` is the smallest height in 2 cm steps for which
the free hand, or the bottom of what it carries, passes above every other bottle it comes near
and a carried object stays above the table (or the pizza, over it), checked away from the ends
(u in (0.1, 0.9): the ends are where the teacher's hand was); if no height up to
``max_height_m`` does, the one with the largest margin.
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
    """The bump ``h(u) z`` over the line from ``start_m`` to ``goal_m`` (local frame)."""

    start_m: FloatArray
    goal_m: FloatArray
    height_m: float

    def progress(self, position_m: FloatArray) -> float:
        """u in [0, 1]: the projection of ``position_m`` (3,) on the line, as a fraction."""
        line = self.goal_m - self.start_m
        length2 = float(line @ line)
        if length2 < 1e-12:
            return 1.0
        return float(np.clip((np.asarray(position_m) - self.start_m) @ line / length2, 0.0, 1.0))

    def offset(self, position_m: FloatArray) -> FloatArray:
        """The vertical offset (3,) m added to a DS position ``position_m`` (3,)."""
        return np.array([0.0, 0.0, float(bump(self.progress(position_m), self.height_m))])


def bump(u: float | FloatArray, height_m: float) -> FloatArray:
    """h(u) = H (1 - (2u - 1)^4): 0 at u = 0 and 1, H at u = 1/2."""
    values: FloatArray = height_m * (1.0 - (2.0 * np.asarray(u, dtype=np.float64) - 1.0) ** 4)
    return values


def arch_height(
    start_m: FloatArray,
    goal_m: FloatArray,
    surroundings: Surroundings,
    carried: Carried | None = None,
    max_height_m: float = 0.30,
    samples: int = 41,
) -> float:
    """The height H of the arch over the world line ``start_m`` -> ``goal_m`` (see the module
    docstring)."""
    u = np.linspace(0.0, 1.0, samples)
    line = np.asarray(start_m) + np.outer(u, np.asarray(goal_m) - np.asarray(start_m))
    best_height, best_margin = 0.0, -np.inf
    for height in np.arange(0.0, max_height_m + 1e-9, 0.02):
        path = line + np.outer(bump(u, float(height)), [0.0, 0.0, 1.0])
        margin = _margin(path, u, surroundings, carried)
        if margin >= 0.0:
            return float(height)
        if margin > best_margin:
            best_height, best_margin = float(height), margin
    return best_height


def _margin(
    path_m: FloatArray, u: FloatArray, surroundings: Surroundings, carried: Carried | None
) -> float:
    """Smallest slack (m) of every clearance along ``path_m`` (n, 3); negative if violated.

    The lowest point of what moves (the free hand's ball, or the carried object's bottom) must
    pass above every obstacle it comes near horizontally, and a carried object's bottom above
    the table (or the pizza); both are checked away from the ends.
    """
    inner = (u > 0.1) & (u < 0.9)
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
        margins.append(float(np.min(slack[inner])))
    if carried is not None:
        over_pizza = (
            np.linalg.norm(axis_xy - surroundings.pizza_m[:2], axis=1)
            < surroundings.pizza_radius_m + carried.radius_m
        )
        support = np.where(over_pizza, surroundings.pizza_m[2], surroundings.table_z_m)
        margins.append(float(np.min((lowest_z - support - surroundings.lift_margin_m)[inner])))
    return float(min(margins))

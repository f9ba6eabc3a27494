"""What a released object comes to rest on: the highest surface under it.

A hand that opens leaves its object above the table, a support's top or a container's floor;
without a simulator, the teaching world and the synthetic teacher let it come down onto the
highest of those under its centre (the table if nothing else is): a solid's top, the floor of
an open container whose walls it is within, or the container's rim if it is over a wall.
A world that knows only where things are and that a released object comes from above (the
symbolic world) sets it on top of everything under it instead (:func:`column_top_m`).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from sas.arrays import FloatArray
from sas.predicates.state import Geometry, ShapeKind

#: A surface counts as under an object if it lies at most this far above the object's bottom
#: (m): an object set down with its bottom a little into its support still rests on it.
SINK_TOLERANCE_M = 0.01


def surface_under_m(
    bottom_m: FloatArray,
    others: Mapping[str, tuple[FloatArray, FloatArray, Geometry]],
    table_height_m: float,
) -> float:
    """The height (m) of the highest surface under the point ``bottom_m`` (3,): the table or
    one of ``others`` (name -> position (3,), rotation (3, 3), geometry), not above it. Within
    an open container's walls it is the container's floor: what already lies in a bin does not
    hold up what falls in after it (it rolls off into the bin)."""
    ceiling = float(bottom_m[2]) + SINK_TOLERANCE_M
    return _highest_surface_m(bottom_m, others, table_height_m, ceiling)


def rest_position_m(
    position_m: FloatArray,
    rotation: FloatArray,
    geometry: Geometry,
    others: Mapping[str, tuple[FloatArray, FloatArray, Geometry]],
    table_height_m: float,
    settle_m: float,
) -> FloatArray:
    """Where an object released at ``position_m`` comes to rest: straight down onto the
    surface under it (:func:`surface_under_m`) if its bottom is more than ``settle_m`` above
    it; else where it is (the hand set it down)."""
    half = geometry.vertical_half_m(rotation)
    bottom = position_m - np.array([0.0, 0.0, half])
    surface = surface_under_m(bottom, others, table_height_m)
    if float(bottom[2]) - surface <= settle_m:
        return position_m
    rested: FloatArray = position_m.copy()
    rested[2] = surface + half
    return rested


def column_top_m(
    point_m: FloatArray,
    others: Mapping[str, tuple[FloatArray, FloatArray, Geometry]],
    table_height_m: float,
) -> float:
    """The height (m) an object let go above ``point_m`` (3,) comes down to when it falls from
    above everything there: the floor of an open container whose walls it is within (what is
    already inside does not hold it up), else the highest top under it, else the table."""
    return _highest_surface_m(point_m, others, table_height_m, float("inf"))


def _highest_surface_m(
    point_m: FloatArray,
    others: Mapping[str, tuple[FloatArray, FloatArray, Geometry]],
    table_height_m: float,
    ceiling_m: float,
) -> float:
    """The highest surface at most ``ceiling_m`` high under ``point_m``: a container's floor
    if the point is within its walls (floors win over tops), else the highest top, else the
    table. Both public queries are this one with a different ceiling."""
    best = table_height_m
    floors: list[float] = []
    for position, rotation, geometry in others.values():
        local = rotation.T @ (point_m - position)
        if not geometry.covers(local[:2]):
            continue
        if geometry.kind is ShapeKind.CONTAINER:
            hx, hy, hz = geometry.half_m
            wall = geometry.wall_m
            if abs(float(local[0])) <= hx - wall and abs(float(local[1])) <= hy - wall:
                floor = float(position[2]) - hz + wall
                if floor <= ceiling_m:
                    floors.append(floor)
                continue
        top = float(position[2]) + geometry.vertical_half_m(rotation)
        if top <= ceiling_m:
            best = max(best, top)
    return max(floors) if floors else best

"""The kitchen's geometry as plain data: table, work areas, objects, and seeded placements.

Shared by the MuJoCo kitchen and any symbolic scene so both agree (no MuJoCo import here).
The robot base is the world origin facing +x with its left arm on +y; the table top is at
z = 0.75 m. The paper divides the table into a left, a central and a right area (Section IV):
objects in the left area are for the left arm, in the right area for the right arm, and the
central one, with the pizza, is shared.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from sas.arrays import FloatArray
from sas.errors import InputError
from sas.world.scene import Area

#: Height of the table top (m).
TABLE_TOP_Z_M = 0.75
#: The four topping bottles of the paper's pizza task.
BOTTLES: tuple[str, ...] = ("tomato", "oil", "cheese", "basil")
#: Bottle radius and height (m); a bottle's position is its centre, half a height above the table.
BOTTLE_RADIUS_M = 0.03
BOTTLE_HEIGHT_M = 0.18
#: Distance (m) from a bottle's centre to its mouth (top of the cap) along its axis.
BOTTLE_MOUTH_OFFSET_M = 0.11
#: The pizza: a fixed flat disc (radius, half thickness in m); its position is its centre.
PIZZA = "pizza"
PIZZA_RADIUS_M = 0.12
PIZZA_HALF_THICKNESS_M = 0.005
#: The table top's extent (m) in x and y.
TABLE_X_M = (0.28, 0.88)
TABLE_Y_M = (-0.6, 0.6)
#: Smallest distance (m) between two bottle centres in a drawn layout (room for the fingers).
MIN_BOTTLE_SEPARATION_M = 0.10
#: Smallest horizontal gap (m) between a bottle and the pizza's rim in a drawn layout.
MIN_PIZZA_GAP_M = 0.02


AREAS: Mapping[str, Area] = {
    "left": Area("left", (0.35, 0.20), (0.55, 0.45)),
    "central": Area("central", (0.35, -0.12), (0.55, 0.12)),
    "right": Area("right", (0.35, -0.45), (0.55, -0.20)),
}


def resting_height_m(name: str) -> float:
    """z (m) of the centre of object ``name`` standing on the table."""
    if name == PIZZA:
        return TABLE_TOP_Z_M + PIZZA_HALF_THICKNESS_M
    if name in BOTTLES:
        return TABLE_TOP_Z_M + BOTTLE_HEIGHT_M / 2
    raise InputError(f"no kitchen object {name!r}; objects: {', '.join((PIZZA, *BOTTLES))}")


def draw_object_positions(
    seed: int,
    bottle_areas: Mapping[str, str] | None = None,
    fixed_m: Mapping[str, FloatArray] | None = None,
    max_tries: int = 1000,
) -> dict[str, FloatArray]:
    """Positions (3,) m of the pizza and the four bottles, drawn from ``seed``.

    Objects in ``fixed_m`` keep their (x, y) (z becomes their resting height) and the others
    are drawn around them. The pizza's centre goes in the central area; each bottle in the
    area ``bottle_areas`` gives it (``"left"`` or ``"right"``), or, by default, two bottles
    drawn at random on each side; every drawn bottle at least :data:`MIN_BOTTLE_SEPARATION_M`
    from the others and :data:`MIN_PIZZA_GAP_M` clear of the pizza's rim.
    """
    rng = np.random.default_rng(seed)
    shuffled = [str(b) for b in rng.permutation(BOTTLES)]
    sides = {b: ("left" if i < len(BOTTLES) // 2 else "right") for i, b in enumerate(shuffled)}
    sides.update(bottle_areas or {})
    central = AREAS["central"]
    positions: dict[str, FloatArray] = {}
    for name, position in (fixed_m or {}).items():
        xy = np.asarray(position, dtype=np.float64)[:2]
        positions[name] = np.array([xy[0], xy[1], resting_height_m(name)])
    if PIZZA not in positions:
        positions[PIZZA] = np.array(
            [
                rng.uniform(central.min_m[0], central.max_m[0]),
                rng.uniform(central.min_m[1], central.max_m[1]),
                resting_height_m(PIZZA),
            ]
        )
    for bottle in BOTTLES:
        if bottle in positions:
            continue
        side = sides[bottle]
        if side not in ("left", "right"):
            raise InputError(f"bottle {bottle} must go to the left or right area, not {side!r}")
        area = AREAS[side]
        for _ in range(max_tries):
            candidate = np.array(
                [
                    rng.uniform(area.min_m[0], area.max_m[0]),
                    rng.uniform(area.min_m[1], area.max_m[1]),
                    resting_height_m(bottle),
                ]
            )
            if not overlaps(bottle, candidate, positions, MIN_BOTTLE_SEPARATION_M, MIN_PIZZA_GAP_M):
                positions[bottle] = candidate
                break
        else:
            raise InputError(f"no room for {bottle} in the {side} area after {max_tries} tries")
    return positions


def overlaps(
    name: str,
    position_m: FloatArray,
    placed: Mapping[str, FloatArray],
    bottle_separation_m: float = 2 * BOTTLE_RADIUS_M,
    pizza_gap_m: float = 0.0,
) -> bool:
    """Whether object ``name`` at ``position_m`` comes too close to any object in ``placed``.

    Bottles need ``bottle_separation_m`` between centres; a bottle and the pizza need
    ``pizza_gap_m`` between the bottle's side and the pizza's rim (horizontal distances).
    """
    for other, other_position in placed.items():
        if other == name:
            continue
        distance = float(
            np.linalg.norm(np.asarray(position_m)[:2] - np.asarray(other_position)[:2])
        )
        if PIZZA in (name, other):
            if distance < PIZZA_RADIUS_M + BOTTLE_RADIUS_M + pizza_gap_m:
                return True
        elif distance < bottle_separation_m:
            return True
    return False


def on_table(position_m: FloatArray) -> bool:
    """Whether the (x, y) of ``position_m`` is on the table top."""
    x, y = float(position_m[0]), float(position_m[1])
    return TABLE_X_M[0] <= x <= TABLE_X_M[1] and TABLE_Y_M[0] <= y <= TABLE_Y_M[1]

"""The kitchen's geometry as plain data: table, work areas, objects, and seeded placements.

Objects are placed by the one placement sampler of the scene (:func:`sas.scene.draw_positions`).
The robot base is the world origin facing +x with its left arm on +y; the table top is at
z = 0.75 m. The paper divides the table into a left, a central and a right area (Section IV):
objects in the left area are for the left arm, in the right area for the right arm, and the
central one, with the pizza, is shared.
"""

from __future__ import annotations

from sas.arrays import FloatArray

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


def on_table(position_m: FloatArray) -> bool:
    """Whether the (x, y) of ``position_m`` is on the table top."""
    x, y = float(position_m[0]), float(position_m[1])
    return TABLE_X_M[0] <= x <= TABLE_X_M[1] and TABLE_Y_M[0] <= y <= TABLE_Y_M[1]

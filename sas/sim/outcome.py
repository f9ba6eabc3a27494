"""Whether a pizza run ended well, judged from the physics rather than from the facts.

The executive retires the root task when its postcondition's facts hold: every topping used,
no bottle in a hand. Those facts say nothing of where a released bottle went. A trial succeeds
only when, after the objects have settled, the physics also shows that

* every topping the task asks for (``O.used`` in the root's postcondition) was poured onto the
  pizza (the kitchen's pouring: mouth over the pizza disc, tilted, for a second);
* every bottle (graspable object) stands upright (within ``upright_deg`` of the vertical),
  free of the hands, within ``place_tolerance_m`` of where it was last taken from (a bottle
  never taken: of where it stood at the start);
* nothing lies on the floor (every object's centre above the table top, over the table);
* the arms never touched each other (no arm-against-arm contact episode).

:func:`physical_failures` gives one reason per broken rule, empty when the run ended well.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from sas.sim.mujoco_world import MujocoWorld


@dataclass(frozen=True)
class OutcomeRules:
    """Tolerances of :func:`physical_failures` (see the module docstring)."""

    place_tolerance_m: float = 0.03
    upright_deg: float = 10.0
    settle_s: float = 0.5


def required_toppings(
    postcondition_atoms: Iterable[str], graspable: Iterable[str]
) -> frozenset[str]:
    """The graspable objects (the bottles) whose ``O.used`` a postcondition reads."""
    wanted = frozenset(atom.removesuffix(".used") for atom in postcondition_atoms)
    return frozenset(b for b in graspable if b in wanted)


def physical_failures(
    world: MujocoWorld, toppings: Iterable[str], rules: OutcomeRules | None = None
) -> tuple[str, ...]:
    """Why the run in ``world`` did not end well (empty: it did); settles the physics first."""
    rules = rules or OutcomeRules()
    kitchen = world.kitchen
    kitchen.step(max(0, round(rules.settle_s / kitchen.dt_s)))
    reasons: list[str] = []
    missing = sorted(set(toppings) - kitchen.used)
    if missing:
        reasons.append(f"not poured onto the pizza: {', '.join(missing)}")
    for bottle in kitchen.graspable:
        position = world.object_position(bottle)
        if not _on_table(world, position):
            reasons.append(f"{bottle} is on the floor (centre at z = {position[2]:.2f} m)")
            continue
        holder = world.holder(bottle)
        if holder is not None:
            reasons.append(f"{bottle} is still in the {holder} hand")
            continue
        tilt_deg = float(np.degrees(kitchen.bottle_tilt_rad(bottle)))
        if tilt_deg > rules.upright_deg:
            reasons.append(f"{bottle} is not upright (tilted {tilt_deg:.0f} degrees)")
        off_m = float(np.linalg.norm(position - world.taken_from(bottle)))
        if off_m > rules.place_tolerance_m:
            reasons.append(
                f"{bottle} stands {off_m * 100:.1f} cm from where it was taken "
                f"(tolerance {rules.place_tolerance_m * 100:.0f} cm)"
            )
    for name in kitchen.objects:
        position = world.object_position(name)
        if name not in kitchen.graspable and not _on_table(world, position):
            reasons.append(f"the {name} is on the floor (centre at z = {position[2]:.2f} m)")
    episodes = int(world.contacts.episodes)
    if episodes:
        reasons.append(f"the arms touched each other ({episodes} contact episodes)")
    return tuple(reasons)


def _on_table(world: MujocoWorld, position_m: np.ndarray) -> bool:
    table = world.kitchen.table
    return bool(position_m[2] > table.top_z_m) and table.holds(position_m)

"""What the MuJoCo world reports as changed, cycle by cycle, against the same worked out from
scratch: every hand and object that moved beyond the tolerance since it was last reported (its
position now), the facts that appeared and went, and the workable facts of where the objects
stand now (also after an object was moved to the other arm's area)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sas.execution.withdrawal import Withdrawals
from sas.resources import shipped_ltm
from sas.scene import draw_positions, load_scene
from sas.sim.kitchen import KitchenSim
from sas.sim.mujoco_world import MujocoWorld, moved_rows
from sas.sim.work_areas import WorkAreas
from sas.world.workable import workable_facts

PIZZA_SCENE = load_scene(shipped_ltm("pizza.scene.toml"))
TARGETS = {"left": [0.40, 0.15, 1.05], "right": [0.45, -0.10, 1.00]}


def _facts_from_scratch(
    world: MujocoWorld, areas: WorkAreas, arms: tuple[str, ...]
) -> frozenset[str]:
    """The physics' facts of the world's arms and the objects, and the workable facts of
    every object where it stands (no hand holds one here)."""
    positions = world.positions()
    allowed = {
        name: [arm for arm in arms if not areas.refusal(arm, name, positions[name])]
        for name in world.kitchen.objects
    }
    others = tuple(f"{arm}." for arm in TARGETS if arm not in arms)
    physical = {f for f in world.kitchen.facts() if not others or not f.startswith(others)}
    return frozenset(physical) | workable_facts(allowed, arms)


@pytest.mark.parametrize("arms", [("left", "right"), ("left",)])
def test_the_changes_are_what_moved_and_what_flipped_since_the_last_report(
    arms: tuple[str, ...],
) -> None:
    kitchen = KitchenSim.build(draw_positions(PIZZA_SCENE, 0), seed=0)
    areas = WorkAreas.of_scene(PIZZA_SCENE, arms)
    world = MujocoWorld(kitchen, {}, arms, work_areas=areas)
    world.withdrawals = Withdrawals(world, {})  # the hands are driven here
    tolerance = world.settings.position_tolerance_m
    for arm in arms:
        world.set_hand_target(arm, np.array(TARGETS[arm]), world.commanded_hand_pose(arm)[1])
    # the tomato to the middle of the other side's area, where the other arm works alone
    side = 1.0 if kitchen.positions()["tomato"][1] < 0.0 else -1.0
    reported: dict[str, np.ndarray] = {}
    facts: frozenset[str] = frozenset()
    flips = moves = 0
    for step in range(150):
        if step == 60:
            world.move_object("tomato", np.array([0.45, side * 0.325, 0.0]))
        world.advance(world.control_period_s)
        changes = world.changes()
        now = world.positions()
        moved = {
            name
            for name, place in now.items()
            if name not in reported or float(np.linalg.norm(place - reported[name])) > tolerance
        }
        assert set(changes.positions_m) == moved
        for name in moved:
            assert np.array_equal(changes.positions_m[name], now[name])
            reported[name] = now[name]
        expected = _facts_from_scratch(world, areas, arms)
        assert world.facts() == expected
        assert changes.facts_added == expected - facts
        assert changes.facts_removed == facts - expected
        flips += bool(changes.facts_added or changes.facts_removed) and step > 0
        moves += bool(moved) and step > 0
        facts = expected
    assert moves >= 10  # the hands moved
    # the tomato's workable facts flipped (a lone arm works everywhere: none to flip)
    assert flips >= 1 if len(arms) == 2 else flips == 0


@given(
    st.lists(st.tuples(*[st.floats(-2.0, 2.0)] * 6), min_size=1, max_size=8),
    st.floats(1e-4, 0.1),
)
def test_moved_rows_are_numpys_distances_beyond_the_tolerance(
    pairs: list[tuple[float, ...]], tolerance: float
) -> None:
    """Bit for bit: the distances numpy worked out before, compared with the tolerance."""
    rows, reported = [list(p[:3]) for p in pairs], [list(p[3:]) for p in pairs]
    offsets = np.array(rows) - np.array(reported)
    distances = np.sqrt(np.add.reduce(offsets * offsets, axis=1))
    assert moved_rows(rows, reported, tolerance) == np.flatnonzero(distances > tolerance).tolist()
    for k, distance in enumerate(distances.tolist()):  # at numpy's distance exactly, and below
        assert k not in moved_rows(rows, reported, distance)
        assert k in moved_rows(rows, reported, math.nextafter(distance, -math.inf))
    near = [[x + tolerance / 2, y, z] for x, y, z in reported]
    assert moved_rows(near, reported, tolerance) == []

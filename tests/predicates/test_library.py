"""The predicate library: each predicate on states built by hand, and properties that must hold
for any state (translation invariance, "inside" implies above the container's floor, ...)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sas.predicates.library import PREDICATES, Parameter, predicate, register_predicate
from sas.predicates.state import Geometry, Snapshot
from sas.scene import Area

BIN = Geometry.container((0.30, 0.20, 0.12), wall_m=0.01)
CUP = Geometry.cylinder(0.03, 0.10)
BLOCK = Geometry.box((0.05, 0.05, 0.05))
PLATE = Geometry.plate(0.12, 0.01)


def check(name: str, state: Snapshot, **of: str) -> bool:
    chosen = predicate(name)
    return chosen.test(state, of, chosen.defaults())


def tilt_about_x(angle_rad: float) -> np.ndarray:
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def test_the_library_has_the_predicates_the_issue_names() -> None:
    wanted = {"held", "hand_free", "on", "inside", "in_area", "upright", "at_origin"}
    assert wanted | {"poured_onto", "near"} <= set(PREDICATES)


def test_held_and_a_free_hand() -> None:
    state = Snapshot({"cup": np.zeros(3)}, arms=("left", "right"), holding={"left": "cup"})
    assert check("held", state, arm="left", object="cup")
    assert not check("held", state, arm="right", object="cup")
    assert not check("hand_free", state, arm="left")
    assert check("hand_free", state, arm="right")


def stack(top_z: float, speed: float = 0.0, holding: dict[str, str] | None = None) -> Snapshot:
    return Snapshot(
        {"blue": np.array([0.5, 0.1, top_z]), "red": np.array([0.5, 0.1, 0.775])},
        arms=("left",),
        geometries={"blue": BLOCK, "red": BLOCK},
        velocities={"blue": np.array([speed, 0.0, 0.0])},
        holding=holding or {},
    )


def test_on_needs_contact_or_a_small_gap_above_and_rest() -> None:
    assert check("on", stack(0.825), object="blue", support="red")
    assert check("on", stack(0.832), object="blue", support="red")  # 7 mm gap: within 1 cm
    assert not check("on", stack(0.85), object="blue", support="red")  # 2.5 cm above
    assert not check("on", stack(0.825, speed=0.2), object="blue", support="red")
    assert not check("on", stack(0.825, holding={"left": "blue"}), object="blue", support="red")
    assert not check("on", stack(0.825), object="red", support="blue")  # below, not on


def test_on_needs_the_footprint() -> None:
    state = stack(0.825)
    state.positions["blue"] = np.array([0.56, 0.1, 0.825])  # 6 cm aside: off a 5 cm block
    assert not check("on", state, object="blue", support="red")
    state.contacts = frozenset({frozenset({"blue", "red"})})
    assert not check("on", state, object="blue", support="red")


def test_a_container_touching_what_lies_in_it_is_not_on_it() -> None:
    ball = Geometry.sphere(0.025)
    state = Snapshot(
        {"bin": np.array([0.45, -0.08, 0.785]), "ball": np.array([0.45, -0.08, 0.783])},
        geometries={"bin": Geometry.container((0.14, 0.14, 0.07), 0.008), "ball": ball},
        contacts=frozenset({frozenset({"bin", "ball"})}),
    )
    assert not check("on", state, object="bin", support="ball")


def in_bin(cup_m: tuple[float, float, float]) -> Snapshot:
    return Snapshot(
        {"cup": np.array(cup_m), "bin": np.array([0.5, -0.3, 0.81])},
        geometries={"cup": CUP, "bin": BIN},
    )


def test_inside_the_walls_below_the_rim_above_the_floor() -> None:
    assert check("inside", in_bin((0.5, -0.3, 0.82)), object="cup", container="bin")
    assert check("inside", in_bin((0.63, -0.3, 0.82)), object="cup", container="bin")
    assert not check("inside", in_bin((0.65, -0.3, 0.82)), object="cup", container="bin")
    assert not check("inside", in_bin((0.5, -0.3, 0.90)), object="cup", container="bin")
    assert not check("inside", in_bin((0.5, -0.3, 0.755)), object="cup", container="bin")


def test_in_area_upright_at_origin_near() -> None:
    state = Snapshot(
        {"cup": np.array([0.45, 0.3, 0.8]), "jar": np.array([0.45, 0.38, 0.8])},
        arms=("left",),
        origins={"cup": np.array([0.45, 0.31, 0.8])},
        regions={"left": Area("left", (0.35, 0.2), (0.55, 0.45))},
    )
    assert check("in_area", state, object="cup", area="left")
    assert check("upright", state, object="cup")
    assert check("at_origin", state, object="cup")
    assert check("near", state, object="cup", other="jar")
    state.rotations["cup"] = tilt_about_x(math.radians(30))
    state.origins["cup"] = np.array([0.45, 0.25, 0.8])
    state.positions["jar"] = np.array([0.45, 0.45, 0.8])
    assert not check("upright", state, object="cup")
    assert not check("at_origin", state, object="cup")
    assert not check("near", state, object="cup", other="jar")
    state.positions["cup"] = np.array([0.60, 0.3, 0.8])
    assert not check("in_area", state, object="cup", area="left")


def pour_state(tilt_deg: float, hand_y: float = 0.0, held: bool = True) -> Snapshot:
    return Snapshot(
        {"tomato": np.array([0.45, hand_y, 0.9]), "pizza": np.array([0.45, 0.0, 0.755])},
        arms=("left",),
        rotations={"tomato": tilt_about_x(math.radians(tilt_deg))},
        geometries={"tomato": Geometry.cylinder(0.03, 0.18), "pizza": PLATE},
        holding={"left": "tomato"} if held else {},
    )


def test_poured_onto_is_a_held_tilted_spout_over_the_target() -> None:
    assert check("poured_onto", pour_state(110), object="tomato", onto="pizza")
    assert not check("poured_onto", pour_state(80), object="tomato", onto="pizza")
    assert not check("poured_onto", pour_state(110, held=False), object="tomato", onto="pizza")
    assert not check("poured_onto", pour_state(110, hand_y=0.3), object="tomato", onto="pizza")


def test_a_user_registers_a_predicate_by_name() -> None:
    @register_predicate(
        "higher", {"object": "object", "than": "object"}, (Parameter("by_m", 0.0),), replace=True
    )
    def higher(state, of, params):  # type: ignore[no-untyped-def]
        return bool(
            state.position(of["object"])[2] > state.position(of["than"])[2] + params["by_m"]
        )

    try:
        assert check("higher", stack(0.825), object="blue", than="red")
        with pytest.raises(ValueError, match="already registered"):
            register_predicate("higher", {"object": "object"})(higher)
    finally:
        del PREDICATES["higher"]
    with pytest.raises(KeyError, match="predicates: at_origin, hand_free"):
        predicate("higher")
    with pytest.raises(ValueError, match="held_role 'arm' is not one of its object roles"):
        register_predicate("lifted", {"arm": "arm"}, held_role="arm")(higher)
    assert "lifted" not in PREDICATES


coordinates = st.floats(-1.0, 1.0, allow_nan=False)
offsets = st.tuples(coordinates, coordinates, coordinates).map(np.array)
#: Multiples of 2**-10 m: sums and differences of them are exact, so a translation moves no
#: point across a boundary by rounding.
grid = st.integers(-1024, 1024).map(lambda k: k / 1024)
grid_offsets = st.tuples(grid, grid, grid).map(np.array)


def shifted(state: Snapshot, by: np.ndarray) -> Snapshot:
    return Snapshot(
        {k: v + by for k, v in state.positions.items()},
        state.arms,
        state.rotations,
        state.velocities,
        state.geometries,
        {k: v + by for k, v in state.origins.items()},
        state.holding,
        state.contacts,
    )


@given(grid_offsets, grid_offsets, st.floats(0.0, 180.0), st.booleans())
def test_every_predicate_is_invariant_under_translation(
    where: np.ndarray, by: np.ndarray, tilt_deg: float, held: bool
) -> None:
    state = Snapshot(
        {"a": where / 4, "b": np.zeros(3), "c": np.array([24.0, 0.0, 56.0]) / 1024},
        arms=("left",),
        rotations={"a": tilt_about_x(math.radians(tilt_deg))},
        geometries={"a": CUP, "b": BIN, "c": BLOCK},
        origins={"a": where / 8},
        holding={"left": "a"} if held else {},
    )
    moved = shifted(state, by)
    for name, chosen in PREDICATES.items():
        if any(kind.value == "area" for _, kind in chosen.roles):
            continue
        roles = chosen.role_names
        for names in (("a", "b"), ("c", "b"), ("b", "a"), ("a", "c")):
            of = dict(zip(roles, ("left", *names) if roles[0] == "arm" else names, strict=False))
            assert chosen.test(state, of, chosen.defaults()) == chosen.test(
                moved, of, chosen.defaults()
            ), name


@given(offsets, st.floats(0.0, 0.05))
def test_inside_implies_above_the_floor_and_below_the_rim(where: np.ndarray, margin: float) -> None:
    state = in_bin(tuple(np.array([0.5, -0.3, 0.81]) + where * 0.2))
    inside = PREDICATES["inside"].test(
        state, {"object": "cup", "container": "bin"}, {"margin_m": margin}
    )
    height = state.positions["cup"][2] - state.positions["bin"][2]
    if inside:
        assert -BIN.half_m[2] + BIN.wall_m <= height <= BIN.half_m[2] + margin


@given(offsets, st.floats(0.0, 0.2), st.floats(0.0, 0.05))
def test_on_implies_above_the_support_and_over_it(
    where: np.ndarray, speed: float, gap: float
) -> None:
    state = stack(0.825 + float(where[2]) * 0.05, speed)
    state.positions["blue"] = state.positions["blue"] + np.array([where[0], where[1], 0.0]) * 0.05
    on = PREDICATES["on"].test(
        state, {"object": "blue", "support": "red"}, {"gap_m": gap, "rest_m_s": 0.05}
    )
    if on:
        offset = state.positions["blue"] - state.positions["red"]
        assert offset[2] > 0 and abs(offset[0]) <= 0.025 and abs(offset[1]) <= 0.025
        assert speed <= 0.05
        assert not PREDICATES["on"].test(
            state, {"object": "red", "support": "blue"}, {"gap_m": gap, "rest_m_s": 0.05}
        )


@given(st.floats(0.0, 180.0))
def test_a_free_hand_pours_nothing(tilt_deg: float) -> None:
    state = pour_state(tilt_deg, held=False)
    assert not check("poured_onto", state, object="tomato", onto="pizza")
    assert check("hand_free", state, arm="left")


@given(offsets, st.floats(0.0, 180.0), st.booleans())
def test_a_held_role_test_fails_while_no_hand_holds_that_object(
    where: np.ndarray, tilt_deg: float, other_held: bool
) -> None:
    """The monitor's pre-test (:attr:`Predicate.held_role`) never hides a fact that holds."""
    state = pour_state(tilt_deg, held=False)
    state.positions["tomato"] = state.positions["tomato"] + where * 0.2
    if other_held:
        state.holding["left"] = "pizza"
    with_role = [p for p in PREDICATES.values() if p.held_role is not None]
    assert [p.name for p in with_role] == ["poured_onto"]
    for chosen in with_role:
        of = dict(zip(chosen.role_names, ("tomato", "pizza"), strict=True))
        assert of[chosen.held_role] == "tomato"
        assert not chosen.test(state, of, chosen.defaults())


@given(st.one_of(st.floats(99.99, 100.01), st.floats(95.0, 105.0), st.just(100.0)))
def test_the_pours_tilt_is_numpys_arccos_against_the_least_tilt(tilt_deg: float) -> None:
    """The cosine pre-test never changes the answer, even next to the least tilt (100 deg; the
    spout is over the pizza from 95 to 105 deg)."""
    state = pour_state(tilt_deg)
    cos_tilt = min(max(float(state.rotations["tomato"][2, 2]), -1.0), 1.0)
    tilted_enough = bool(np.arccos(cos_tilt) >= np.deg2rad(100.0))
    assert check("poured_onto", state, object="tomato", onto="pizza") == tilted_enough
    assert math.radians(tilt_deg) == float(np.deg2rad(tilt_deg))

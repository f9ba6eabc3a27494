"""The scene file read strictly into the scene model: the shipped pizza, and every kind of
mistake a clear error naming its key path, before any world is built."""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

from sas.errors import InputError
from sas.resources import shipped_ltm
from sas.scene import (
    MoveTarget,
    ShapeKind,
    load_scene,
    scene_from_data,
    scene_from_text,
    scene_to_data,
)

PIZZA = load_scene(shipped_ltm("pizza.scene.toml"))


def test_shipped_scene_has_the_paper_layout() -> None:
    assert set(PIZZA.areas) == {"left", "central", "right"}
    assert PIZZA.areas["central"].min_m == (0.35, -0.12)
    assert PIZZA.areas["left"].max_m == (0.55, 0.45)
    assert PIZZA.table_height_m == 0.75
    assert PIZZA.objects["pizza"].areas == ("central",)
    for arm in PIZZA.arms.values():
        assert set(arm.reaches) == set(PIZZA.areas)
    assert PIZZA.actions["place"].moves_to is MoveTarget.ORIGIN
    assert PIZZA.actions["take"].adds == ("{A}.{O}.taken",)


def test_shipped_scene_has_the_kitchen_objects() -> None:
    pizza, tomato = PIZZA.objects["pizza"], PIZZA.objects["tomato"]
    assert pizza.shape is not None and pizza.shape.kind is ShapeKind.PLATE
    assert (pizza.shape.radius_m, pizza.shape.height_m, pizza.free) == (0.12, 0.01, False)
    assert tomato.shape is not None and tomato.shape.kind is ShapeKind.CYLINDER
    assert (tomato.shape.radius_m, tomato.shape.height_m) == (0.03, 0.18)
    assert (tomato.density_kg_m3, tomato.graspable, tomato.clearance_m) == (600.0, True, 0.02)
    toppings = {part.shown_by: part.name for part in pizza.parts if part.shown_by}
    assert toppings == {b: f"{b}_topping" for b in ("tomato", "cheese", "oil", "basil")}
    assert [part.name for part in tomato.parts] == ["cap"]
    assert PIZZA.facts.hand_facts is not None
    assert PIZZA.resting_height_m("tomato") == 0.84
    assert PIZZA.resting_height_m("pizza") == 0.755


def test_data_round_trip() -> None:
    assert scene_from_data(scene_to_data(PIZZA)) == PIZZA


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("speed_m_s = 1\n[arms.left]\nhome_m = [0, 0]\n", "arms.left.home_m: must be a list of 3"),
        ("[arms.left\n", "not valid TOML"),
        (
            "[areas.a]\nmin_m=[0,0]\nmax_m=[1,1]\n[arms.left]\nhome_m=[0,0,0]\nreaches=['b']\n",
            "unknown area 'b'",
        ),
        (
            "[arms.left]\nhome_m=[0,0,0]\nreaches=[]\n[objects.x]\nareas=['nowhere']\n",
            "unknown area 'nowhere'",
        ),
        (
            "speed_m_s = 0\n[arms.left]\nhome_m=[0,0,0]\nreaches=[]\n",
            "speed_m_s: must be in [0.001, 100], not 0",
        ),
        ("", "no [arms.*] table"),
        (
            "[arms.left]\nhome_m=[0,0,0]\nreaches=[]\n[actions.grasp]\ncloses='yes'\n",
            "actions.grasp.closes: must be true or false, not 'yes'",
        ),
        (
            "[arms.left]\nhome_m=[0,0,0]\nreaches=[]\n[actions.noa]\nholding_targets=['p']\n",
            "holding target 'p' is no object",
        ),
        (
            "at_m = -1\n[arms.left]\nhome_m=[0,0,0]\nreaches=[]\n",
            "at_m: must be in [0, 10], not -1",
        ),
        ("[arms.left]\nhome_m=[0,0,0]\n[actions.foa]\nmoves_to='away'\n", "must be one of target"),
        # numbers that are not numbers, or out of range
        (
            "speed_m_s = nan\n[arms.left]\nhome_m=[0,0,0]\n",
            "speed_m_s: must be a finite number, not nan",
        ),
        (
            "[arms.left]\nhome_m=[0,0,0]\n[actions.take]\nduration_s = inf\n",
            "actions.take.duration_s: must be a finite number, not inf",
        ),
        ("[arms.left]\nhome_m=[0,-inf,0]\n", "arms.left.home_m[1]: must be a finite number"),
        ("hover_m = 1e999\n[arms.left]\nhome_m=[0,0,0]\n", "hover_m: must be a finite number"),
        ("at_m = 99999999999999999999999\n[arms.left]\nhome_m=[0,0,0]\n", "at_m: must be in"),
        ("at_m = true\n[arms.left]\nhome_m=[0,0,0]\n", "at_m: must be a number, not true"),
        (
            "[arms.left]\nhome_m=[0,0,0]\n[areas.a]\nmin_m=[0,0]\nmax_m=[1,1]\ncapacity=-1\n",
            "capacity: must be between 0",
        ),
        ("[arms.left]\nhome_m=[0,0,0]\nfacts='x'\n", "arms.left.facts: must be a list of strings"),
        ("arms = 3\n", "arms: must be a table, not 3"),
        # unknown keys: a typo must not fall back to a default
        ("speed_ms = 1\n[arms.left]\nhome_m=[0,0,0]\n", "unknown key speed_ms (known: "),
        (
            "[arms.left]\nhome_m=[0,0,0]\nreach=['a']\n",
            "arms.left: unknown key reach (known: facts",
        ),
        ("[arms.left]\nhome_m=[0,0,0]\n[actions.take]\nduraton_s=1\n", "actions.take: unknown key"),
    ],
)
def test_malformed_scenes_are_input_errors(text: str, message: str) -> None:
    with pytest.raises(InputError, match=re.escape(message)):
        scene_from_text(text, "bad.scene.toml")


def test_missing_scene_file() -> None:
    with pytest.raises(InputError, match="cannot read scene file"):
        load_scene("/nonexistent/x.scene.toml")


@pytest.mark.parametrize("kind", ["latin", "loop", "fifo", "big"])
def test_scene_files_that_are_not_what_they_claim(tmp_path: Path, kind: str) -> None:
    path = tmp_path / "s.scene.toml"
    expected = {
        "latin": "s.scene.toml:2: not valid UTF-8 (byte 0xe9)",
        "loop": "Too many levels of symbolic links",
        "fifo": "not a regular file",
        "big": "is larger than the limit of 1.0 MiB",
    }[kind]
    if kind == "latin":
        path.write_bytes(b"speed_m_s = 0.2\n# caf\xe9\n")
    elif kind == "loop":
        path.symlink_to(path.name)
    elif kind == "fifo":
        os.mkfifo(path)
    else:
        path.write_text("# padding\n" * 120_000)
    with pytest.raises(InputError, match=re.escape(expected)):
        load_scene(path)


BASE = (
    "[areas.a]\nmin_m=[0.3,-0.1]\nmax_m=[0.6,0.1]\n"
    "[areas.far]\nmin_m=[2,2]\nmax_m=[3,3]\n"
    "[arms.left]\nhome_m=[0,0,0]\nreaches=['a']\n"
)
CUP = "[objects.cup]\nareas=['a']\nshape='cylinder'\nradius_m=0.03\nheight_m=0.1\n"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (CUP + "sped_m_s = 1\n", "objects.cup: unknown key sped_m_s (known: "),
        (CUP + "size_m = [1, 1, 1]\n", "objects.cup: unknown key size_m (known: "),
        (CUP.replace("0.03", "'big'"), "objects.cup.radius_m: must be a number, not 'big'"),
        (CUP.replace("0.03", "nan"), "objects.cup.radius_m: must be a finite number, not nan"),
        (CUP.replace("0.1\n", "inf\n"), "objects.cup.height_m: must be a finite number, not inf"),
        (CUP.replace("0.03", "-0.03"), "objects.cup.radius_m: must be in (0, 10], not -0.03"),
        (CUP.replace("0.03", "0"), "objects.cup.radius_m: must be in (0, 10], not 0"),
        (CUP.replace("cylinder", "cone"), "objects.cup.shape: must be one of box, cylinder"),
        (
            "[objects.bin]\nareas=['a']\nshape='container'\nsize_m=[0.2,-0.2,0.1]\nwall_m=0.01\n",
            "objects.bin.size_m[1]: must be in [0, 10], not -0.2",
        ),
        (
            "[objects.bin]\nareas=['a']\nshape='container'\nsize_m=[0.2,0.2,0.1]\nwall_m=0.1\n",
            "objects.bin.wall_m: walls 0.1 m thick leave no room inside",
        ),
        (CUP + "colour = [1, 0]\n", "objects.cup.colour: must be a list of 3 numbers"),
        (CUP + "colour = [1, 0, 2]\n", "objects.cup.colour[2]: must be in [0, 1], not 2"),
        (CUP + "mass_kg = 0.2\ndensity_kg_m3 = 500\n", "give mass_kg or density_kg_m3, not both"),
        (CUP + "mass_kg = -1\n", "objects.cup.mass_kg: must be in (0, 1000], not -1"),
        (CUP + "free = false\ngraspable = true\n", "a fixed object (free = false) cannot be"),
        (CUP + "pours = { onto = 'plate' }\n", "objects.cup: unknown key pours (known: "),
        (
            CUP + "[[objects.cup.parts]]\nname='lid'\nshape='sphere'\nradius_m=0.01\nhue=1\n",
            "objects.cup.parts[0]: unknown key hue (known: ",
        ),
        (CUP + "parts = 3\n", "objects.cup.parts: must be an array of tables, not 3"),
        (
            CUP + "[[objects.cup.parts]]\nname='tea'\nshape='plate'\nradius_m=0.02\n"
            "height_m=0.001\nshown_by='pot'\n",
            "part tea of cup is shown by 'pot', no object (objects: cup)",
        ),
        # placements that cannot be: overlapping fixed objects, full areas, no arm reaching
        (
            "[objects.p]\nat_m=[0.4,0]\nshape='sphere'\nradius_m=0.05\n"
            "[objects.q]\nat_m=[0.45,0]\nshape='sphere'\nradius_m=0.05\n",
            "objects p and q overlap: their places are 0.050 m apart, and they need 0.100 m",
        ),
        (
            CUP
            + "[objects.mug]\nareas=['a']\n"
            + "[areas.a2]\nmin_m=[0.3,0.2]\nmax_m=[0.4,0.3]\ncapacity=0\n"
            + "[arms.right]\nhome_m=[0,0,0]\nreaches=['a2']\n"
            + "[objects.jug]\nareas=['a2']\n",
            "area a2 holds 0 object(s) and 1 may stand only there",
        ),
        (CUP.replace("['a']", "['far']"), "object cup may stand in area far, which no arm"),
        (
            "[objects.cup]\nat_m=[2.5,2.5]\n",
            "object cup at [2.5, 2.5] stands in no area an arm reaches (reached: a)",
        ),
        (CUP + "[teaching.left]\nplaces={ mug = [0.4, 0] }\n", "must place every object, once"),
        (CUP + "[teaching.right]\nmirror='left'\n", "teaching layout of unknown arm 'right'"),
    ],
)
def test_malformed_objects_are_input_errors(text: str, message: str) -> None:
    with pytest.raises(InputError, match=re.escape(message)):
        scene_from_text(BASE + text, "bad.scene.toml")


def test_the_areas_of_objects_with_several_must_have_room() -> None:
    text = (
        "[areas.a]\nmin_m=[0.3,-0.1]\nmax_m=[0.6,0.1]\ncapacity=1\n"
        "[areas.b]\nmin_m=[0.3,0.2]\nmax_m=[0.6,0.4]\ncapacity=1\n"
        "[arms.left]\nhome_m=[0,0,0]\n"
        + "".join(f"[objects.o{k}]\nareas=['a', 'b']\n" for k in range(3))
    )
    with pytest.raises(InputError, match=re.escape("have room for 2 more object(s), not the 3")):
        scene_from_text(text, "full.scene.toml")


def test_a_fact_binding_naming_no_object_of_the_scene_is_an_error() -> None:
    text = shipped_ltm("pizza.scene.toml").read_text(encoding="utf-8")
    with pytest.raises(
        InputError, match=r"facts\.'\{O\}\.used'\.onto: no object 'pizzza' \(objects: pizza, tomato"
    ):
        scene_from_text(text.replace('onto = "pizza"', 'onto = "pizzza"'), "p.scene.toml")
    with pytest.raises(InputError, match=r"facts\.'\{O\}\.used'\.tilt_deg: must be in \[0, 180\]"):
        scene_from_text(text.replace("tilt_deg = 100.0", "tilt_deg = 200.0"), "p.scene.toml")
    with pytest.raises(InputError, match=r"facts\.'\{O\}\.used': unknown key tilt \(known: for_s"):
        scene_from_text(text.replace("tilt_deg = 100.0", "tilt = 100.0"), "p.scene.toml")
    scene = scene_from_text(text, "p.scene.toml")
    assert scene.hand_facts.holding_fact("left", "oil") == "left.oil.taken"
    assert scene_from_data(scene_to_data(scene)) == scene


def test_undeclared_primitive_kinds_take_defaults_made_of_the_scenes_hand_facts() -> None:
    """A scene that declares no [actions.foa/noa/grasp/release] gets sas's: the grasp adds the
    scene's own held fact (whatever it is named) and a declared kind replaces the default whole."""
    text = (
        "[arms.left]\nhome_m=[0.2,0.3,0.9]\nreaches=[]\n"
        '[facts."{A}.hand.empty"]\npredicate = "hand_free"\n'
        '[facts."{A}.grips.{O}"]\npredicate = "held"\n'
        '[actions.noa]\nduration_s = 0.25\nmoves_to = "hand"\n'
    )
    scene = scene_from_text(text)
    grasp, release = scene.actions["grasp"], scene.actions["release"]
    assert grasp.closes and grasp.adds == ("{A}.grips.{G}",)
    assert grasp.removes == ("{A}.hand.empty",)
    assert release.adds == ("{A}.hand.empty",) and release.removes == ("{A}.grips.{H}",)
    assert scene.actions["foa"].moves_to is MoveTarget.APPROACH
    noa = scene.actions["noa"]
    assert (noa.duration_s, noa.moves_to) == (0.25, MoveTarget.HAND)
    assert scene_from_data(scene_to_data(scene)).actions == scene.actions

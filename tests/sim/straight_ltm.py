"""A learned LTM of the shipped handover task whose every motion is fitted from a scripted
straight-line demonstration: the left arm's take of the cup, the right arm's put of it on the
mat (FOA, NOA, grasp, or FOA, NOA, release and the withdrawing NOA, as the teacher segments
them) and the three two-arm leaves as
the paired primitives of :mod:`tests.sim.straight_pairs`. Real learned primitives (LinearDS,
DMP, EulerDMP fitted to demonstrations), not the synthetic teacher's: what the MuJoCo tests and
the figures run until a taught LTM is at hand."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sas.ltm import LTM
from sas.ltm.learned import save_learned_ltm
from sas.primitives.base import Primitive
from sas.resources import shipped_ltm
from sas.scene import load_scene
from sas.sim.grasping import side_grasp_rotation
from tests.sim import straight_pairs
from tests.sim.straight_pairs import ABOVE_M, RECEIVING, move

TAKE = "subtask(left,take,cup)"
PUT = "subtask(right,put,cup,mat)"
HANDOVER = "subtask(both(left,right),handover,cup)"
LIFT = "subtask(both(left,right),lift,tray)"
CARRY = "subtask(both(left,right),carry,tray,stand)"
#: A side grasp taught straight ahead (+x): the plant turns it to the arm's approach heading.
AHEAD = side_grasp_rotation(np.array([1.0, 0.0, 0.0]))


def _segments(task: str, kinds: tuple[str, ...], target: str, arm: str) -> str:
    """The schema of a learned one-arm leaf and its primitives, chained as the teacher chains."""
    items = [f"segment({task},{n})" for n in range(1, len(kinds) + 1)]
    body = ", ".join(
        f"({item}, {'true' if k == 0 else f'done({items[k - 1]})'})" for k, item in enumerate(items)
    )
    lines = [f"schema({task}, <{body}>, {{post}}{{uses}})."]
    lines += [
        f'primitive({item}, {kind}, {arm}, {target}, "{task}.{n}").'
        for n, (item, kind) in enumerate(zip(items, kinds, strict=True), start=1)
    ]
    return "\n".join(lines)


def learned_text() -> str:
    """The shipped task with its one-arm leaves ground (the left take and the right put of the
    cup learned) and its two-arm leaves learned as pair primitives."""
    shipped = Path(shipped_ltm("handover.schema")).read_text(encoding="utf-8").splitlines()
    kept = [line for line in shipped if not line.startswith("schema(subtask(")]
    take = _segments(TAKE, ("foa", "noa", "grasp"), "cup", "left")
    put = _segments(PUT, ("foa", "noa", "release", "noa"), "mat", "right")
    leaves = [
        take.format(post="left.cup.taken", uses=""),
        put.format(post="cup.on.mat & right.hand.free", uses=", uses(mat)"),
        "schema(subtask(right,take,cup), <>, right.cup.taken).",
        "schema(subtask(left,put,cup,mat), <>, cup.on.mat & left.hand.free, uses(mat)).",
        f"schema({HANDOVER}, <(segment({HANDOVER},1), true)>, right.cup.taken & left.hand.free).",
        f'primitive(segment({HANDOVER},1), pair, both(left,right), cup, "handover.cup.1").',
        f"schema({LIFT}, <(segment({LIFT},1), true)>, left.tray.taken & right.tray.taken).",
        f'primitive(segment({LIFT},1), pair, both(left,right), tray, "lift.tray.1").',
        f"schema({CARRY}, <(segment({CARRY},1), true)>,"
        " tray.on.stand & left.hand.free & right.hand.free, uses(stand)).",
        f'primitive(segment({CARRY},1), pair, both(left,right), tray, "carry.tray.1").',
    ]
    return "\n".join(kept) + "\n" + "\n".join(leaves) + "\n"


def parameters() -> dict[str, Primitive]:
    """The one-arm segments' position and orientation primitives, by ``<ref>.<part>``."""
    scene = load_scene(shipped_ltm("handover.scene.toml"))
    cup = scene.objects["cup"]
    mat = scene.objects["mat"]
    above_cup = np.array([-0.10, 0.0, 0.08])
    rest = mat.top_m + cup.half_height_m + ABOVE_M
    above_mat = np.array([0.0, 0.0, rest + 0.15])
    start = np.array([-0.25, 0.1, 0.25])
    steps = {
        f"{TAKE}.1": move(start, above_cup, AHEAD, AHEAD),
        f"{TAKE}.2": move(above_cup, np.zeros(3), AHEAD, AHEAD, duration_s=1.0, near=True),
        f"{PUT}.1": move(np.array([-0.1, 0.25, 0.3]), above_mat, RECEIVING, RECEIVING),
        f"{PUT}.2": move(
            above_mat, np.array([0.0, 0.0, rest]), RECEIVING, RECEIVING, duration_s=1.0, near=True
        ),
        f"{PUT}.4": move(
            np.array([0.0, 0.0, rest]), above_mat, RECEIVING, RECEIVING, duration_s=1.0, near=True
        ),
    }
    found: dict[str, Primitive] = {}
    for ref, step in steps.items():
        assert step.position is not None and step.orientation is not None
        found[f"{ref}.position"] = step.position
        found[f"{ref}.orientation"] = step.orientation
    return found


def write_learned(directory: Path) -> tuple[Path, LTM]:
    """``learned.schema`` (and its sidecar, and the shipped scene beside it) in ``directory``."""
    scene = load_scene(shipped_ltm("handover.scene.toml"))
    objects = scene.objects
    rest_m = objects["stand"].half_height_m + objects["tray"].half_height_m + 0.005
    pairs = {
        "handover.cup.1": straight_pairs.handover(),
        "lift.tray.1": straight_pairs.lift_tray(),
        "carry.tray.1": straight_pairs.carry_tray(rest_m),
    }
    path = directory / "learned.schema"
    (directory / "learned.scene.toml").write_text(
        Path(shipped_ltm("handover.scene.toml")).read_text(encoding="utf-8"), encoding="utf-8"
    )
    return path, save_learned_ltm(path, learned_text(), parameters(), pairs)

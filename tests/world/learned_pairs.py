"""A learned LTM of the shipped two-arm task written by hand: its handover, lift and carry bound
to paired primitives (``pair``), for the tests of the symbolic world, storage and checks."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sas.ltm import LTM
from sas.ltm.learned import save_learned_ltm
from sas.primitives import EulerDMP, LinearDS
from sas.primitives.paired import ArmStep, PairedPhase, PairedPrimitive
from sas.resources import shipped_ltm

HANDOVER = "subtask(both(left,right),handover,cup)"
LIFT = "subtask(both(left,right),lift,tray)"
CARRY = "subtask(both(left,right),carry,tray,stand)"
LEARNED_LEAVES = (
    f"schema({HANDOVER}, <(segment({HANDOVER},1), true)>, right.cup.taken & left.hand.free).\n"
    f'primitive(segment({HANDOVER},1), pair, both(left,right), cup, "handover.cup.1").\n'
    f"schema({LIFT}, <(segment({LIFT},1), true)>, left.tray.taken & right.tray.taken).\n"
    f'primitive(segment({LIFT},1), pair, both(left,right), tray, "lift.tray.1").\n'
    f"schema({CARRY}, <(segment({CARRY},1), true)>,"
    " tray.on.stand & left.hand.free & right.hand.free, uses(stand)).\n"
    f'primitive(segment({CARRY},1), pair, both(left,right), tray, "carry.tray.1").\n'
)


def move(goal_m: tuple[float, float, float], frame: str = "") -> ArmStep:
    """A move step whose learned motion ends at ``goal_m`` relative to ``frame``."""
    times = np.linspace(0.0, 1.0, 20)
    goal = np.array(goal_m)
    path = goal + np.outer(1.0 - times, [0.0, 0.0, 0.1])
    angles = np.zeros((20, 3))
    return ArmStep("move", LinearDS.fit(times, path), EulerDMP.fit(times, angles), frame)


def follow() -> ArmStep:
    return ArmStep("follow", grip_m=np.array([0.0, -0.1, 0.1]), grip_quat=np.array([1.0, 0, 0, 0]))


def pairs() -> dict[str, PairedPrimitive]:
    stay, grasp, release = ArmStep("stay"), ArmStep("grasp"), ArmStep("release")
    return {
        "handover.cup.1": PairedPrimitive(
            (
                PairedPhase(move((0.45, 0.05, 1.0)), move((0.0, -0.1, 0.1), "cup")),
                PairedPhase(stay, grasp),
                PairedPhase(release, stay),
                PairedPhase(move((0.30, 0.25, 1.0)), stay),
            )
        ),
        "lift.tray.1": PairedPrimitive(
            (
                PairedPhase(move((0.0, 0.05, 0.1), "tray"), move((0.0, -0.05, 0.1), "tray")),
                PairedPhase(grasp, grasp),
            )
        ),
        "carry.tray.1": PairedPrimitive(
            (
                PairedPhase(move((0.0, 0.05, 0.15), "stand"), follow()),
                PairedPhase(release, release),
            )
        ),
    }


def learned_text() -> str:
    """The shipped task with its three two-arm leaves replaced by learned ones."""
    kept = [
        line
        for line in Path(shipped_ltm("handover.schema")).read_text(encoding="utf-8").splitlines()
        if not line.startswith("schema(subtask(both(")
    ]
    return "\n".join(kept) + "\n" + LEARNED_LEAVES


def write_learned(directory: Path) -> tuple[Path, LTM]:
    path = directory / "learned.schema"
    return path, save_learned_ltm(path, learned_text(), {}, pairs())

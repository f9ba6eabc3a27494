"""A learned two-arm leaf (a ``pair`` primitive) in the symbolic world: read back from its sidecar,
run through its phases' end points by the executive on both arms, its grasps and releases making
the facts."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from sas.executive import Executive, ExecutiveConfig, RunStatus, run_until_done
from sas.executive.report import CycleReport
from sas.ltm import load_ltm
from sas.ltm.learned import learned_pairs, load_learned_ltm
from sas.resources import shipped_ltm
from sas.scene import load_scene
from sas.testing import check_cycle
from sas.world.factory import WorldRequest, make_world
from sas.world.symbolic import SymbolicWorld
from tests.world.learned_pairs import CARRY, HANDOVER, LIFT, write_learned

DIVIDED = load_scene(shipped_ltm("handover.scene.toml"))


def _run(path: Path, seed: int) -> tuple[SymbolicWorld, list[CycleReport]]:
    ltm = load_ltm(path)
    world = make_world("symbolic", WorldRequest(ltm, DIVIDED, seed))
    assert isinstance(world, SymbolicWorld)
    executive = Executive(ltm, world, ExecutiveConfig())
    reports: list[CycleReport] = []

    def observe(report: CycleReport) -> None:
        check_cycle(executive, report)
        reports.append(report)

    result = run_until_done(executive, on_report=observe)
    assert result.status is RunStatus.DONE, result
    return world, reports


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_learned_two_arm_leaves_run_on_both_arms(tmp_path: Path, seed: int) -> None:
    path, _ = write_learned(tmp_path)
    world, reports = _run(path, seed)
    started = [spec for report in reports for spec in report.started]
    pairs = [spec for spec in started if spec.kind is not None and spec.kind.value == "pair"]
    assert [spec.task for spec in pairs] == [
        f"segment({task},1)" for task in (HANDOVER, LIFT, CARRY)
    ] or [spec.task for spec in pairs] == [f"segment({task},1)" for task in (LIFT, HANDOVER, CARRY)]
    assert all(spec.arms == ("left", "right") for spec in pairs)
    assert {"cup.on.mat", "tray.on.stand", "left.hand.free", "right.hand.free"} <= world.facts()
    stand, tray = world.positions()["stand"], world.positions()["tray"]
    assert np.allclose(tray[:2], stand[:2], atol=1e-9)  # let down centred on it


def test_the_receiver_takes_the_cup_where_the_giver_holds_it_out(tmp_path: Path) -> None:
    path, _ = write_learned(tmp_path)
    ltm = load_ltm(path)
    world = SymbolicWorld(DIVIDED, 0, pairs=learned_pairs(ltm))
    executive = Executive(ltm, world, ExecutiveConfig())
    holders: list[frozenset[str]] = []

    def observe(report: CycleReport) -> None:
        holders.append(frozenset(a for a in ("left", "right") if f"{a}.cup.taken" in world.facts()))

    assert run_until_done(executive, on_report=observe).status is RunStatus.DONE
    first = holders.index(frozenset({"left"}))
    last = max(i for i, h in enumerate(holders) if h == frozenset({"right"}))
    assert all(holders[first : last + 1]), "the cup was in no hand during the handover"
    assert frozenset({"left", "right"}) in holders  # both held it: grasp before release


def test_the_sidecar_round_trips_the_paired_primitives(tmp_path: Path) -> None:
    path, _ = write_learned(tmp_path)
    ltm, _ = load_learned_ltm(path)
    pairs = learned_pairs(ltm)
    assert sorted(pairs) == ["carry.tray.1", "handover.cup.1", "lift.tray.1"]
    handover = pairs["handover.cup.1"]
    assert [(p.leader.action, p.follower.action) for p in handover.phases] == [
        ("move", "move"),
        ("stay", "grasp"),
        ("release", "stay"),
        ("move", "stay"),
    ]
    assert handover.phases[0].follower.frame == "cup"
    assert handover.phases[0].leader.position is not None
    np.testing.assert_allclose(handover.phases[0].leader.position.goal, [0.45, 0.05, 1.0])
    carry = pairs["carry.tray.1"].phases[0].follower
    assert carry.grip_m is not None and carry.grip_quat is not None
    np.testing.assert_allclose(carry.grip_m, [0.0, -0.1, 0.1])


def test_a_missing_paired_primitive_fails_the_leaf_with_a_reason(tmp_path: Path) -> None:
    path, _ = write_learned(tmp_path)
    ltm = load_ltm(path)
    world = SymbolicWorld(DIVIDED, 0, pairs={})
    executive = Executive(ltm, world, ExecutiveConfig())
    reasons: list[str] = []

    def observe(report: CycleReport) -> None:
        reasons.extend(world.failure_reason(arm) for arm in world.arms)

    run_until_done(executive, on_report=observe, max_cycles=200)
    assert any("no learned paired primitive" in reason for reason in reasons)


def test_a_goal_out_of_an_arms_reach_fails_the_phase(tmp_path: Path) -> None:
    path, _ = write_learned(tmp_path)
    ltm = load_ltm(path)
    pairs = learned_pairs(ltm)
    world = SymbolicWorld(DIVIDED, 0, pairs=pairs)
    # the lift's first phase, with the tray moved into the area only the left arm reaches
    world.move_object("tray", np.array([0.45, 0.35, 0.765]))
    executive = Executive(ltm, world, ExecutiveConfig())
    reasons: list[str] = []

    def observe(report: CycleReport) -> None:
        reasons.extend(world.failure_reason(arm) for arm in world.arms)

    run_until_done(executive, on_report=observe, max_cycles=300)
    assert any("right cannot reach the end of phase 1 in the left area" in r for r in reasons)

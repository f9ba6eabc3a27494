"""Teaching the shipped two-arm task (``ltm/handover.schema``) from ONE demonstration with both
hands: the synthetic teacher's MVNX holds both hands, both arm managers run on it, a handover and
a two-handed grasp and carry are recognised and learned as paired primitives (the follower's grip
in the held object's frame), bound to the two-arm leaves; the learned LTM passes check and runs
in the symbolic world."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from sas.executive import Executive, ExecutiveConfig, RunStatus, run_until_done
from sas.executive.report import CycleReport
from sas.language.ast import PrimitiveKind
from sas.language.parser import parse_task
from sas.ltm import LTM, load_ltm
from sas.ltm.checks import check
from sas.ltm.learned import learned_pairs
from sas.ltm.loader import load_files
from sas.primitives import DMP, LinearDS
from sas.resources import shipped_ltm
from sas.scene import load_scene
from sas.teaching.arm_manager import HandAction
from sas.teaching.mvnx import read_mvnx
from sas.teaching.pairing import EpisodeKind, PairEpisode
from sas.teaching.retarget import RobotGeometry, retarget_arm
from sas.teaching.teach import (
    Demonstration,
    synthetic_two_hand_demonstration,
    teach_two_hand_demonstration,
    write_taught,
)
from sas.teaching.two_hands import TwoHandOutcome
from sas.testing import check_cycle
from sas.world.symbolic import SymbolicWorld
from tests.world.test_two_arm_task import open_table

LTM_PATH = shipped_ltm("handover.schema")
DIVIDED = load_scene(shipped_ltm("handover.scene.toml"))
TASK = parse_task("handover")
HANDOVER = "subtask(both(left,right),handover,cup)"
LIFT = "subtask(both(left,right),lift,tray)"
CARRY = "subtask(both(left,right),carry,tray,stand)"
#: The teacher's seed of the shared demonstration (the CLI's default is 0: another one here).
SEED = 3


@dataclass(frozen=True)
class Taught:
    base: LTM
    demo: Demonstration
    outcome: TwoHandOutcome
    learned: Path


@pytest.fixture(scope="module")
def taught(tmp_path_factory: pytest.TempPathFactory) -> Taught:
    folder = tmp_path_factory.mktemp("two_hands")
    base = load_ltm(LTM_PATH)
    demo = synthetic_two_hand_demonstration(base, TASK, folder, SEED, DIVIDED)
    outcome = teach_two_hand_demonstration(base, TASK, demo, DIVIDED)
    learned = folder / "learned.schema"
    write_taught(learned, LTM_PATH, base, [outcome])
    return Taught(base, demo, outcome, learned)


def _episode(outcome: TwoHandOutcome, kind: EpisodeKind) -> PairEpisode:
    (episode,) = [e for e in outcome.episodes if e.episode is kind]
    return episode


def _action(episode: PairEpisode, arm: str, kind: PrimitiveKind) -> HandAction:
    (action,) = [i for i in episode.items[arm] if isinstance(i, HandAction) and i.kind is kind]
    return action


def test_one_mvnx_file_holds_both_hands_at_work(taught: Taught) -> None:
    assert taught.demo.mvnx_path.name == f"synthetic_both_{SEED}.mvnx"
    assert sorted(p.name for p in taught.demo.mvnx_path.parent.glob("*.mvnx")) == [
        taught.demo.mvnx_path.name
    ]
    capture = read_mvnx(taught.demo.mvnx_path)
    geometry = RobotGeometry.paper_rodyman()
    for arm, side in (("left", 1.0), ("right", -1.0)):
        hand = retarget_arm(capture, geometry, arm).positions_m
        assert float(np.ptp(hand, axis=0).max()) > 0.2  # this hand travels across the table
        assert float(np.median(hand[:, 1])) * side > 0.0  # on its own side most of the time
    # Both arm managers ran on it: each arm closed and opened its hand on the recording.
    for arm in ("left", "right"):
        kinds = [
            e.kind for e in taught.outcome.result.results[arm].emitted if isinstance(e, HandAction)
        ]
        assert kinds.count(PrimitiveKind.GRASP) == 2 and kinds.count(PrimitiveKind.RELEASE) == 2


@pytest.mark.parametrize("seed", [0, 5, 8])
def test_a_handover_and_a_two_handed_lift_and_carry_are_recognised(
    tmp_path: Path, seed: int
) -> None:
    base = load_ltm(LTM_PATH)
    demo = synthetic_two_hand_demonstration(base, TASK, tmp_path, seed, DIVIDED)
    outcome = teach_two_hand_demonstration(base, TASK, demo, DIVIDED)
    kinds = [(e.episode, e.arms, e.object, e.target) for e in outcome.episodes]
    assert kinds == [
        (EpisodeKind.HANDOVER, ("left", "right"), "cup", None),
        (EpisodeKind.LIFT, ("left", "right"), "tray", None),
        (EpisodeKind.CARRY, ("left", "right"), "tray", "stand"),
    ]
    assert not outcome.unbound


def test_the_handover_is_the_receiver_closing_before_the_giver_opens(taught: Taught) -> None:
    handover = _episode(taught.outcome, EpisodeKind.HANDOVER)
    giver, receiver = handover.arms
    closed = _action(handover, receiver, PrimitiveKind.GRASP)
    opened = _action(handover, giver, PrimitiveKind.RELEASE)
    assert closed.object == "cup" and closed.sample < opened.sample
    steps = [(p.leader.action, p.follower.action) for p in handover.motion.phases]
    assert steps == [("move", "move"), ("stay", "grasp"), ("release", "stay"), ("move", "stay")]
    assert handover.motion.phases[0].follower.frame == "cup"  # the receiver reaches the cup
    hands = taught.outcome.result.results
    apart = (
        hands[giver].hand.positions_m[closed.sample]
        - hands[receiver].hand.positions_m[closed.sample]
    )
    assert float(np.linalg.norm(apart)) > 0.035  # the two hands never meet on the cup


def test_the_followers_grip_is_learned_in_the_trays_frame(taught: Taught) -> None:
    lift = _episode(taught.outcome, EpisodeKind.LIFT)
    steps = [(p.leader.action, p.follower.action) for p in lift.motion.phases]
    assert steps == [("move", "move"), ("move", "move"), ("grasp", "grasp")]
    # To the tray's sphere (a far-object motion), then in to the grips (a near-object one).
    assert {p.leader.frame for p in lift.motion.phases[:2]} == {"tray"}
    assert isinstance(lift.motion.phases[0].leader.position, LinearDS)
    assert isinstance(lift.motion.phases[1].follower.position, DMP)
    carry = _episode(taught.outcome, EpisodeKind.CARRY)
    leader, follower = carry.arms
    first = carry.motion.phases[0]
    assert first.leader.action == "move" and first.leader.frame == "stand"
    assert first.follower.action == "follow"
    assert first.follower.grip_m is not None and first.follower.grip_quat is not None
    assert np.isclose(float(np.linalg.norm(first.follower.grip_quat)), 1.0)
    # Over the whole demonstrated carry, the follower's hand stayed at the learned grip from the
    # tray, and so kept its pose relative to the leader's hand.
    result = taught.outcome.result
    together = _action(lift, follower, PrimitiveKind.GRASP).sample
    let_go = _action(carry, leader, PrimitiveKind.RELEASE).sample
    tray = result.objects_m["tray"][together:let_go]
    lead = result.results[leader].hand.positions_m[together:let_go]
    follow = result.results[follower].hand.positions_m[together:let_go]
    assert float(np.ptp(tray[:, 0])) > 0.1  # the tray did travel (onto the stand)
    assert float(np.linalg.norm(follow - tray - first.follower.grip_m, axis=1).max()) < 0.01
    relative = follow - lead
    assert float(np.linalg.norm(relative - relative[0], axis=1).max()) < 0.01
    assert abs(first.follower.grip_m[1]) > 0.05  # at the tray's far end, not its centre


def test_the_two_arm_leaves_are_bound_and_the_receivers_take_is_not(taught: Taught) -> None:
    text = taught.learned.read_text(encoding="utf-8")
    for leaf, obj in ((HANDOVER, "cup"), (LIFT, "tray"), (CARRY, "tray")):
        assert f"primitive(segment({leaf},1), pair, both(left,right), {obj}," in text
    assert "primitive(segment(subtask(left,take,cup),1)" in text
    # Its hand 4 cm above the cup's centre, the receiver sets the cup down from inside the mat's
    # proximity sphere: the put approaches the mat (FOA then NOA), not the cup it holds.
    assert "primitive(segment(subtask(right,put,cup,mat),1), foa, right, mat," in text
    assert "primitive(segment(subtask(right,put,cup,mat),2), noa, right, mat," in text
    # The right hand never took the cup itself (the handover gave it): what it did after putting
    # the cup down is its withdrawal, not a take.
    assert "primitive(segment(subtask(right,take,cup)" not in text
    pairs = learned_pairs(load_ltm(taught.learned))
    assert len(pairs) == 3


def test_the_learned_ltm_passes_check(taught: Taught) -> None:
    _, diagnostics = check(load_files([taught.learned]))
    assert diagnostics == []


def _run(path: Path, world: SymbolicWorld) -> tuple[SymbolicWorld, list[str]]:
    ltm = load_ltm(path)
    executive = Executive(ltm, world, ExecutiveConfig())
    started: list[str] = []

    def observe(report: CycleReport) -> None:
        check_cycle(executive, report)
        started.extend(spec.task for spec in report.started)

    assert run_until_done(executive, on_report=observe).status is RunStatus.DONE
    return world, started


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_learned_ltm_runs_its_pairs_in_the_symbolic_world(taught: Taught, seed: int) -> None:
    pairs = learned_pairs(load_ltm(taught.learned))
    world, started = _run(taught.learned, SymbolicWorld(DIVIDED, seed, pairs=pairs))
    for leaf in (HANDOVER, LIFT, CARRY):
        assert f"segment({leaf},1)" in started
    assert started.index(f"segment({HANDOVER},1)") < started.index(
        "segment(subtask(right,put,cup,mat),1)"
    )
    assert {"cup.on.mat", "tray.on.stand", "left.hand.free", "right.hand.free"} <= world.facts()


def test_the_learned_ltm_hands_nothing_over_where_one_arm_reaches_everything(
    taught: Taught,
) -> None:
    pairs = learned_pairs(load_ltm(taught.learned))
    world, started = _run(taught.learned, SymbolicWorld(open_table(), 0, pairs=pairs))
    assert not any("handover" in task for task in started)
    assert f"segment({CARRY},1)" in started  # the tray still needs both hands
    assert "cup.on.mat" in world.facts()

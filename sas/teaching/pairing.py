"""Two-arm episodes of a two-hand demonstration: recognised from both hands, learned as one.

Both arm managers run on one recording (:func:`sas.teaching.session.run_two_hand_session`);
what they emit is read here for the moments when the hands work on one object together:

* a **handover**: one hand closes on an object the other holds, then the other opens while the
  first keeps it (for at least :data:`HOLD_ALONE_S`): the object passed from the giver (the
  leader) to the receiver;
* a **two-handed grasp**: both hands close on one object and keep it together until both open
  (within :data:`HOLD_ALONE_S` of each other): a *lift* (the two reaching its proximity sphere,
  coming in and closing on it; the leader is the hand that closed first), then a *carry* (from
  the moment both hold it to the moment they open) onto the object right under it then.

Each episode becomes one :class:`~sas.primitives.paired.PairedPrimitive` (:func:`learn_pair`)
with the phases of the contract (docs/teaching.md, *Two-arm leaves*); a ``move`` step is learned
as a one-arm segment is (:func:`~sas.teaching.learning.learn_segment`) from the arm's samples in
the phase, relative to the object it goes to, and a hand that keeps its grip on the object the
other hand moves is learned **in the object's frame**: its pose relative to the object when both
hold it (``follow``, ``grip_m``/``grip_quat``), so the two hands keep the demonstrated relative
pose. The episode's own segments and hand actions are its items: the one-arm binding never sees
them.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from sas.arrays import FloatArray
from sas.language.ast import PrimitiveKind
from sas.primitives.paired import ArmStep, PairedPhase, PairedPrimitive
from sas.primitives.rotations import quaternion_from_matrix
from sas.teaching.arm_manager import Boundary, HandAction, Segment
from sas.teaching.learning import learn_segment
from sas.teaching.session import TwoHandResult

#: How long (s) one hand must keep an object alone after the other opened for the passage to
#: be a handover (shorter: both let go together, the end of a two-handed carry).
HOLD_ALONE_S = 0.5


#: How far (m, horizontally) from a carried object's centre the object it is let down onto may
#: be (the carry's target).
UNDER_M = 0.05


class EpisodeKind(enum.Enum):
    """What the two hands did together (module docstring)."""

    HANDOVER = "handover"
    LIFT = "lift"
    CARRY = "carry"


@dataclass(frozen=True, eq=False)
class PairEpisode:
    """One two-arm episode: its kind, the arms (leader first), its object, the object it was
    carried onto (a carry), its learned motion and the items of each arm it took.

    ``index`` orders it among the episodes; ``sample`` is the sample at which it ended (its
    last item), when the binding hears of it.
    """

    index: int
    episode: EpisodeKind
    arms: tuple[str, str]
    object: str
    target: str | None
    sample: int
    motion: PairedPrimitive
    items: Mapping[str, tuple[Segment | HandAction, ...]]

    @property
    def kind(self) -> PrimitiveKind:
        return PrimitiveKind.PAIR

    @property
    def arm(self) -> str:
        return self.arms[0]


@dataclass(frozen=True)
class _Hold:
    arm: str
    grasp: HandAction
    release: HandAction | None


def recognise(result: TwoHandResult) -> tuple[PairEpisode, ...]:
    """The two-arm episodes of a two-hand session, in the order they ended."""
    actions = sorted(
        (e for r in result.results.values() for e in r.emitted if isinstance(e, HandAction)),
        key=lambda a: (a.sample, a.arm),
    )
    holds: list[_Hold] = []
    for action in actions:
        if action.kind is PrimitiveKind.GRASP and action.object is not None:
            holds.append(_Hold(action.arm, action, None))
        elif action.kind is PrimitiveKind.RELEASE:
            for k, hold in enumerate(holds):
                if hold.arm == action.arm and hold.release is None:
                    holds[k] = _Hold(hold.arm, hold.grasp, action)
    found: list[PairEpisode] = []
    used: set[int] = set()
    for first_k, first in enumerate(holds):
        for second_k, second in enumerate(holds):
            if second_k in used or first_k in used or second.arm == first.arm:
                continue
            if (
                second.grasp.object != first.grasp.object
                or second.grasp.sample < first.grasp.sample
            ):
                continue
            if first.release is not None and first.release.sample <= second.grasp.sample:
                continue  # the first hand had let go before the second closed
            found.extend(_episodes(result, first, second, len(found)))
            used |= {first_k, second_k}
    return tuple(sorted(found, key=lambda e: (e.sample, e.index)))


def _episodes(result: TwoHandResult, first: _Hold, second: _Hold, index: int) -> list[PairEpisode]:
    obj = first.grasp.object
    assert obj is not None
    rate = _rate(result)
    alone_s = (
        np.inf
        if second.release is None or first.release is None
        else (second.release.sample - first.release.sample) / rate
    )
    if first.release is not None and alone_s >= HOLD_ALONE_S:
        return [_handover(result, first, second, index)]
    return _lift_and_carry(result, first, second, index)


def _rate(result: TwoHandResult) -> float:
    times = next(iter(result.results.values())).hand.times_s
    return float((len(times) - 1) / (times[-1] - times[0])) if len(times) > 1 else 100.0


def _segments(result: TwoHandResult, arm: str) -> list[Segment]:
    return [e for e in result.results[arm].emitted if isinstance(e, Segment)]


def _run_before(result: TwoHandResult, arm: str, obj: str, sample: int) -> list[Segment]:
    """The arm's segments with target ``obj`` that end at ``sample``, back to the first one
    that does not (its approach to ``obj``)."""
    before = [s for s in _segments(result, arm) if s.stop <= sample]
    run: list[Segment] = []
    for segment in reversed(before):
        if segment.target != obj:
            break
        run.insert(0, segment)
    return run


def _run_after(result: TwoHandResult, arm: str, obj: str, sample: int) -> list[Segment]:
    """The arm's segments with target ``obj`` from ``sample`` on (its withdrawal from it)."""
    run: list[Segment] = []
    for segment in (s for s in _segments(result, arm) if s.start >= sample):
        if segment.target != obj:
            break
        run.append(segment)
    return run


def _between(result: TwoHandResult, arm: str, start: int, stop: int) -> list[Segment]:
    return [s for s in _segments(result, arm) if s.start >= start and s.stop <= stop]


def _move(
    result: TwoHandResult, arm: str, start: int, stop: int, frame: str, index: int
) -> ArmStep:
    """A ``move`` step learned from the arm's samples ``[start, stop)``, relative to the
    position of ``frame`` at ``stop - 1`` (the robot base frame for "")."""
    hand = result.results[arm].hand
    stop = max(stop, start + 2)
    origin = result.objects_m[frame][stop - 1] if frame else None
    near = frame and origin is not None and _last_kind(result, arm, stop) is PrimitiveKind.NOA
    segment = Segment(
        arm,
        index,
        PrimitiveKind.NOA if near else PrimitiveKind.FOA,
        frame or None,
        start,
        stop,
        hand.times_s[start:stop],
        hand.positions_m[start:stop],
        hand.rotations[start:stop],
        Boundary.COMMAND,
        Boundary.COMMAND,
        None if origin is None else np.array(origin, dtype=float),
    )
    motion = learn_segment(segment)
    return ArmStep("move", motion.position, motion.orientation, frame)


def _last_kind(result: TwoHandResult, arm: str, stop: int) -> PrimitiveKind | None:
    ending = [s for s in _segments(result, arm) if s.start < stop <= s.stop]
    return ending[-1].kind if ending else None


def _handover(result: TwoHandResult, giver: _Hold, receiver: _Hold, index: int) -> PairEpisode:
    obj = giver.grasp.object
    assert obj is not None and giver.release is not None
    taken, passed, let_go = giver.grasp.sample, receiver.grasp.sample, giver.release.sample
    approach = _run_before(result, receiver.arm, obj, passed)
    withdrawal = _run_after(result, giver.arm, obj, let_go)
    reach_from = approach[0].start if approach else passed - 1
    away_to = withdrawal[-1].stop if withdrawal else let_go + 1
    stay = ArmStep("stay")
    motion = PairedPrimitive(
        (
            PairedPhase(
                _move(result, giver.arm, taken, passed, "", index),
                _move(result, receiver.arm, reach_from, passed, obj, index),
            ),
            PairedPhase(stay, ArmStep("grasp")),
            PairedPhase(ArmStep("release"), stay),
            PairedPhase(_move(result, giver.arm, let_go, away_to, "", index), stay),
        )
    )
    items: dict[str, tuple[Segment | HandAction, ...]] = {
        giver.arm: (*_between(result, giver.arm, taken, let_go), giver.release, *withdrawal),
        receiver.arm: (*approach, receiver.grasp),
    }
    arms = (giver.arm, receiver.arm)
    return PairEpisode(index, EpisodeKind.HANDOVER, arms, obj, None, away_to - 1, motion, items)


def _lift_and_carry(
    result: TwoHandResult, leader: _Hold, follower: _Hold, index: int
) -> list[PairEpisode]:
    obj = leader.grasp.object
    assert obj is not None
    arms = (leader.arm, follower.arm)
    runs = {
        hold.arm: _run_before(result, hold.arm, obj, hold.grasp.sample)
        for hold in (leader, follower)
    }
    phases = [
        PairedPhase(*steps)
        for steps in zip(
            *(_reach(result, hold, runs[hold.arm], obj, index) for hold in (leader, follower)),
            strict=True,
        )
    ]
    grasp = ArmStep("grasp")
    lifted: dict[str, tuple[Segment | HandAction, ...]] = {
        hold.arm: (*runs[hold.arm], hold.grasp) for hold in (leader, follower)
    }
    lift = PairEpisode(
        index,
        EpisodeKind.LIFT,
        arms,
        obj,
        None,
        follower.grasp.sample,
        PairedPrimitive((*phases, PairedPhase(grasp, grasp))),
        lifted,
    )
    if leader.release is None or follower.release is None:
        return [lift]
    together = follower.grasp.sample
    let_go = max(leader.release.sample, follower.release.sample)
    carried = _between(result, leader.arm, together, leader.release.sample)
    target = _resting_on(result, obj, leader.release.sample) or next(
        (s.target for s in reversed(carried) if s.target not in (None, obj)), None
    )
    withdrawals = {
        hold.arm: _run_after(result, hold.arm, obj, let_go) for hold in (leader, follower)
    }
    back = [
        _move(
            result,
            hold.arm,
            let_go,
            withdrawals[hold.arm][-1].stop if withdrawals[hold.arm] else let_go + 1,
            "",
            index + 1,
        )
        for hold in (leader, follower)
    ]
    release = ArmStep("release")
    motion = PairedPrimitive(
        (
            PairedPhase(
                _move(result, leader.arm, together, leader.release.sample, target or "", index + 1),
                _follow(result, follower.arm, obj, together),
            ),
            PairedPhase(release, release),
            PairedPhase(*back),
        )
    )
    end = max(w[-1].stop if w else let_go + 1 for w in withdrawals.values()) - 1
    items: dict[str, tuple[Segment | HandAction, ...]] = {
        hold.arm: (
            *_between(result, hold.arm, hold.grasp.sample, hold.release.sample),
            hold.release,
            *withdrawals[hold.arm],
        )
        for hold in (leader, follower)
        if hold.release is not None
    }
    carry = PairEpisode(index + 1, EpisodeKind.CARRY, arms, obj, target, end, motion, items)
    return [lift, carry]


def _reach(
    result: TwoHandResult, hold: _Hold, run: Sequence[Segment], obj: str, index: int
) -> tuple[ArmStep, ArmStep]:
    """A lifting hand's two moves to ``obj``: to the object's proximity sphere (where its NOA
    begins), then in to its grip. Two phases, not one move: the far part converges wherever the
    hand starts, so the near part (lining up above an end and coming straight down) starts
    where it did in the demonstration; one DMP from another start comes down still converging
    sideways, its fingers on the tray's wall."""
    start = run[0].start if run else hold.grasp.sample - 1
    near = next((s.start for s in run if s.kind is PrimitiveKind.NOA), None)
    if near is None or near <= start + 1:
        near = start + (hold.grasp.sample - start) // 2
    return (
        _move(result, hold.arm, start, near, obj, index),
        _move(result, hold.arm, near, hold.grasp.sample, obj, index),
    )


def _resting_on(result: TwoHandResult, obj: str, sample: int) -> str | None:
    """The object right under ``obj`` at ``sample`` (where the hands let it down): the nearest
    one below it within :data:`UNDER_M` horizontally, else None."""
    at = result.objects_m[obj][sample]
    below = [
        (float(np.linalg.norm(track[sample][:2] - at[:2])), name)
        for name, track in result.objects_m.items()
        if name != obj and track[sample][2] < at[2]
    ]
    near = [(d, name) for d, name in below if d <= UNDER_M]
    return min(near)[1] if near else None


def _follow(result: TwoHandResult, arm: str, obj: str, sample: int) -> ArmStep:
    """A ``follow`` step: the hand's pose in the frame of ``obj`` at ``sample`` (the teaching
    world keeps objects upright, so the object's frame has the world's axes)."""
    hand = result.results[arm].hand
    grip = hand.positions_m[sample] - result.objects_m[obj][sample]
    quat = quaternion_from_matrix(hand.rotations[sample])
    return ArmStep("follow", grip_m=np.asarray(grip, dtype=float), grip_quat=_unit(quat))


def _unit(quat: FloatArray) -> FloatArray:
    value = np.asarray(quat, dtype=float)
    return value / float(np.linalg.norm(value))


def episode_items(episodes: Sequence[PairEpisode]) -> dict[str, set[int]]:
    """arm -> the indices of the items the episodes took from it."""
    taken: dict[str, set[int]] = {}
    for episode in episodes:
        for arm, items in episode.items.items():
            taken.setdefault(arm, set()).update(item.index for item in items)
    return taken

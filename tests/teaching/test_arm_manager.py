"""Online segmentation: the paper's rule on scripted demonstrations with known boundaries."""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sas.errors import InputError
from sas.language.ast import PrimitiveKind
from sas.teaching.arm_manager import ArmManager, Segment, SegmentationConfig
from sas.teaching.events import Command, CommandKind, read_events
from sas.teaching.mvnx import read_mvnx
from sas.teaching.plan import PlannedMotion, plan_session
from sas.teaching.session import run_session
from sas.teaching.synthetic import teach_synthetic

ONE_TOPPING = "take tomato, pour on pizza, put it back"
CONFIG = SegmentationConfig()
PAPER_RULE = SegmentationConfig(hysteresis_m=0.0)


@dataclass(frozen=True)
class Expected:
    kind: PrimitiveKind
    target: str | None
    start: int
    stop: int


def expected_segments(plan: PlannedMotion, arm: str, config: SegmentationConfig) -> list[Expected]:
    """The oracle on the teacher's clean (noise-free) plan."""
    names = list(plan.object_positions_m)
    objects = np.stack([plan.object_positions_m[n] for n in names], axis=1)
    commands = {round(c.time_s * 100): c.kind for c in plan.commands}
    return oracle(plan.hand_m[arm], objects, names, commands, config)


def oracle(
    hand: np.ndarray,
    objects: np.ndarray,
    names: Sequence[str],
    commands: dict[int, CommandKind],
    config: SegmentationConfig,
) -> list[Expected]:
    """An independent batch implementation of the rule: hand (n, 3), objects (n, K, 3).

    An exit is confirmed at ``r + hysteresis`` and dated at the sample where the distance last
    went above ``r`` (not before the latest boundary); samples past that crossing are not near.
    """
    count = hand.shape[0]
    distances = np.linalg.norm(objects - hand[:, None, :], axis=2)
    leave = config.radius_m + config.hysteresis_m
    held: int | None = None
    inside = np.zeros(len(names), dtype=bool)
    crossed: list[int | None] = [None] * len(names)
    boundaries = [0]
    near_object: list[int | None] = [None] * count
    for k in range(count):
        cut = False
        command = commands.get(k)
        if command is not None:
            cut = True
            if command is CommandKind.CLOSE:
                free = [j for j in range(len(names)) if j != held and distances[k, j] < leave]
                if free:
                    held = min(free, key=lambda j: distances[k, j])
                    inside[held], crossed[held] = False, None
            elif command is CommandKind.OPEN:
                held = None
        exits = []
        for j in range(len(names)):
            if j == held:
                continue
            if inside[j] and distances[k, j] > leave:
                inside[j] = False
                exits.append(k if crossed[j] is None else crossed[j])
                crossed[j] = None
            elif inside[j]:
                if distances[k, j] >= config.radius_m:
                    crossed[j] = k if crossed[j] is None else crossed[j]
                else:
                    crossed[j] = None
            elif distances[k, j] < config.radius_m:
                inside[j], cut = True, True
        if exits:
            at = min(exits)
            if at == k:
                cut = True
            elif at > boundaries[-1]:
                boundaries.append(at)
        if cut and k:
            boundaries.append(k)
        near = [j for j in range(len(names)) if inside[j] and crossed[j] is None]
        near_object[k] = near[0] if near else None
    boundaries.append(count)
    out = []
    for start, stop in itertools.pairwise(boundaries):
        if stop <= start:
            continue
        first = next(
            (near_object[k] for k in range(start, stop) if near_object[k] is not None), None
        )
        if first is not None:
            out.append(Expected(PrimitiveKind.NOA, names[first], start, stop))
        else:
            out.append(Expected(PrimitiveKind.FOA, None, start, stop))
    return out


def paper_boundaries(hand: np.ndarray, centre: np.ndarray, radius_m: float) -> list[int]:
    """The paper's rule for one sphere, no hysteresis: a boundary at every sample whose
    inside/outside (distance < r) differs from the sample before."""
    inside = np.linalg.norm(hand - centre, axis=1) < radius_m
    return [int(k) for k in np.flatnonzero(inside[1:] != inside[:-1]) + 1]


def _session(tmp_path: Path, seed: int, script: str = ONE_TOPPING, arm: str = "left"):
    demo = teach_synthetic(arm, tmp_path, seed=seed, script=script)
    capture = read_mvnx(demo.mvnx_path)
    result = run_session(arm, capture, read_events(demo.events_path), demo.scene.objects)
    return demo, result


def _check_against_oracle(demo, result, arm: str) -> None:
    """Kinds and targets as the oracle gives them; every boundary within two samples of the
    paper's rule (no hysteresis) on the teacher's clean plan."""
    expected = expected_segments(demo.plan, arm, PAPER_RULE)
    segments = result.segments
    assert [s.kind for s in segments] == [e.kind for e in expected]
    for segment, wanted in zip(segments, expected, strict=True):
        if wanted.kind is PrimitiveKind.NOA:
            assert segment.target == wanted.target
        assert abs(segment.start - wanted.start) <= 2
        assert abs(segment.stop - wanted.stop) <= 2


def test_scripted_demonstration_matches_the_rule_exactly(tmp_path: Path) -> None:
    demo, result = _session(tmp_path, seed=0)
    _check_against_oracle(demo, result, "left")
    # Kinds and targets of a whole topping, known from the script.
    assert [(s.kind.value, s.target) for s in result.segments] == [
        ("foa", "tomato"), ("noa", "tomato"), ("foa", "pizza"), ("noa", "pizza"),
        ("foa", "tomato"), ("noa", "tomato"), ("foa", "tomato"),
    ]  # fmt: skip
    assert [(a.kind, a.object) for a in result.actions] == [
        (PrimitiveKind.GRASP, "tomato"), (PrimitiveKind.RELEASE, "tomato"),
    ]  # fmt: skip


@settings(
    max_examples=6, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(seed=st.integers(0, 2**31 - 1), arm=st.sampled_from(["left", "right"]))
def test_boundaries_within_two_samples_under_any_noise_seed(
    tmp_path: Path, seed: int, arm: str
) -> None:
    demo, result = _session(tmp_path / f"{arm}{seed}", seed=seed, arm=arm)
    _check_against_oracle(demo, result, arm)


def test_segments_tile_the_demonstration_half_open(tmp_path: Path) -> None:
    _, result = _session(tmp_path, seed=3)
    segments = result.segments
    assert segments[0].start == 0
    assert segments[-1].stop == len(result.hand.times_s)
    for before, after in itertools.pairwise(segments):
        assert before.stop == after.start
    for segment in segments:
        assert segment.positions_m.shape == (segment.stop - segment.start, 3)
        np.testing.assert_allclose(
            segment.positions_m, result.hand.positions_m[segment.start : segment.stop]
        )


def test_goal_in_the_target_frame(tmp_path: Path) -> None:
    demo, result = _session(tmp_path, seed=4)
    reach = result.segments[0]
    assert reach.target == "tomato"
    np.testing.assert_allclose(
        reach.goal_in_target_m, reach.goal_position_m - demo.scene.position("tomato")
    )
    # It ends where the hand enters the sphere: its last sample is just outside.
    assert 0.1 <= np.linalg.norm(reach.goal_in_target_m) < 0.115


def _feed(
    manager: ArmManager,
    hand: np.ndarray,
    objects: np.ndarray,
    commands: dict[int, Sequence[Command]] | None = None,
) -> list[Segment]:
    out = []
    for k, point in enumerate(hand):
        for item in manager.step(
            k * 0.01, point.tolist(), np.eye(3), objects[k].tolist(), (commands or {}).get(k, ())
        ):
            if isinstance(item, Segment):
                out.append(item)
    return out + [s for s in manager.finish() if isinstance(s, Segment)]


def _through_a_sphere(speed_m_s: float, tremor_m: float, seed: int) -> np.ndarray:
    """A hand at 100 Hz coming in to the centre of a sphere at the origin at 0.2 m/s, resting
    there 0.5 s and leaving along x at ``speed_m_s``, with uniform tremor on every axis."""
    period_s = 0.01
    come = np.arange(-0.3, 0.0, 0.2 * period_s)
    go = np.arange(0.0, 0.3, speed_m_s * period_s)
    x = np.concatenate([come, np.zeros(50), go])
    hand = np.stack([x, np.zeros_like(x), np.zeros_like(x)], axis=1)
    rng = np.random.default_rng(seed)
    return hand + rng.uniform(-tremor_m, tremor_m, size=hand.shape)


@settings(max_examples=40, deadline=None)
@given(speed=st.floats(0.05, 1.5), seed=st.integers(0, 2**31 - 1))
def test_an_exit_is_dated_where_the_hand_crossed_r_whatever_its_speed(
    speed: float, seed: int
) -> None:
    clean = _through_a_sphere(speed, 0.0, seed)
    rule = paper_boundaries(clean, np.zeros(3), CONFIG.radius_m)
    assert len(rule) == 2
    objects = np.zeros((len(clean), 1, 3))
    exact = _feed(ArmManager("left", ["cup"], CONFIG), clean, objects)
    assert [s.start for s in exact[1:]] == rule  # no tremor: exactly the paper's rule
    assert exact[1].ended_by.name == "LEAVE" and exact[1].kind is PrimitiveKind.NOA
    if speed >= 0.1:  # 1 mm of tremor moves the crossing by at most a sample or two
        shaky = _through_a_sphere(speed, 0.001, seed)
        segments = _feed(ArmManager("left", ["cup"], CONFIG), shaky, objects)
        assert len(segments) == 3
        for segment, wanted in zip(segments[1:], rule, strict=True):
            assert abs(segment.start - wanted) <= 2
        assert segments[2].kind is PrimitiveKind.FOA


def test_hysteresis_stops_a_burst_at_a_jittery_boundary() -> None:
    rng = np.random.default_rng(0)
    count = 400
    # Hover at the sphere's surface with 5 mm of jitter.
    distance = 0.10 + rng.uniform(-0.005, 0.005, size=count)
    hand = np.stack([distance, np.zeros(count), np.zeros(count)], axis=1)
    objects = np.zeros((count, 1, 3))
    with_band = _feed(ArmManager("left", ["cup"], SegmentationConfig(0.1, 0.01)), hand, objects)
    without = _feed(ArmManager("left", ["cup"], SegmentationConfig(0.1, 0.0)), hand, objects)
    assert len(with_band) == 2
    assert len(without) > 20


def test_a_sphere_moves_with_its_object() -> None:
    count = 200
    hand = np.tile([0.5, 0.0, 1.0], (count, 1))
    path = np.linspace([0.0, 0.0, 1.0], [1.0, 0.0, 1.0], count)[:, None, :]
    segments = _feed(ArmManager("left", ["cup"]), hand, path)
    assert [s.kind for s in segments] == [PrimitiveKind.FOA, PrimitiveKind.NOA, PrimitiveKind.FOA]
    entered = segments[1].start
    assert np.linalg.norm(hand[entered] - path[entered, 0]) < 0.1
    assert np.linalg.norm(hand[entered - 1] - path[entered - 1, 0]) >= 0.1


def test_a_held_objects_sphere_is_ignored_for_that_arm() -> None:
    count = 300
    hand = np.linspace([0.0, 0.0, 1.0], [1.0, 0.0, 1.0], count)
    objects = np.zeros((count, 1, 3))
    objects[:, 0] = hand  # carried: the bottle moves with the hand
    objects[:50, 0] = hand[50]  # ... from the grasp at sample 50 on
    close = {50: [Command(0.5, CommandKind.CLOSE, "left")]}
    segments = _feed(ArmManager("left", ["bottle"]), hand, objects, close)
    assert [(s.kind, s.start) for s in segments] == [
        (PrimitiveKind.FOA, 0), (PrimitiveKind.NOA, segments[1].start), (PrimitiveKind.FOA, 50),
    ]  # fmt: skip


def test_streaming_has_no_look_ahead(tmp_path: Path) -> None:
    """What is emitted by sample k is the same whatever comes after sample k."""
    demo = teach_synthetic("left", tmp_path, seed=5, script=ONE_TOPPING)
    capture = read_mvnx(demo.mvnx_path)
    commands = read_events(demo.events_path)
    full = run_session("left", capture, commands, demo.scene.objects)
    cut = 700
    truncated = type(capture)(
        capture.source, capture.frame_rate_hz, 0.0, capture.times_s[:cut],
        capture.positions_m[:cut], capture.orientations_wxyz[:cut],
    )  # fmt: skip
    early = [c for c in commands if c.time_s < capture.times_s[cut - 1]]
    part = run_session("left", truncated, early, demo.scene.objects)
    closed_before_cut = [s for s in full.segments if s.stop < cut]
    assert [(s.kind, s.start, s.stop) for s in part.segments[: len(closed_before_cut)]] == [
        (s.kind, s.start, s.stop) for s in closed_before_cut
    ]


@settings(max_examples=300, deadline=None)
@given(
    waypoints=st.lists(st.tuples(*(st.floats(0.0, 0.6),) * 3), min_size=2, max_size=7).map(
        np.array
    ),
    centres=st.lists(st.tuples(*(st.floats(0.0, 0.6),) * 3), min_size=1, max_size=4).map(np.array),
    command_samples=st.lists(st.integers(0, 299), max_size=6, unique=True).map(sorted),
    hysteresis=st.sampled_from([0.0, 0.01, 0.03]),
)
def test_streaming_equals_the_batch_oracle_on_random_paths(
    waypoints: np.ndarray, centres: np.ndarray, command_samples: list[int], hysteresis: float
) -> None:
    count = 300
    phase = np.linspace(0.0, len(waypoints) - 1, count)
    hand = np.stack(
        [np.interp(phase, np.arange(len(waypoints)), waypoints[:, j]) for j in range(3)], 1
    )
    objects = np.repeat(centres[None], count, axis=0)
    names = [f"o{k}" for k in range(len(centres))]
    kinds = {k: (CommandKind.CLOSE, CommandKind.OPEN)[i % 2] for i, k in enumerate(command_samples)}
    config = SegmentationConfig(0.1, hysteresis)
    manager = ArmManager("left", names, config)
    commands = {k: [Command(k * 0.01, kind, "left")] for k, kind in kinds.items()}
    segments = _feed(manager, hand, objects, commands)
    expected = oracle(hand, objects, names, kinds, config)
    assert [(s.kind, s.start, s.stop) for s in segments] == [
        (e.kind, e.start, e.stop) for e in expected
    ]
    for segment, wanted in zip(segments, expected, strict=True):
        if wanted.kind is PrimitiveKind.NOA:
            assert segment.target == wanted.target


def test_invalid_configuration_is_refused() -> None:
    with pytest.raises(InputError):
        SegmentationConfig(radius_m=0.0)


def test_plan_rejects_a_script_that_pours_with_an_empty_hand() -> None:
    from sas.teaching.scene import teaching_scene

    with pytest.raises(InputError, match="empty left hand"):
        plan_session("left", "pour on pizza", teaching_scene("left"), seed=0)

"""Planning a fault: the fault-free (*nominal*) run of a seed, and where its fault hurts.

The nominal run of a scene tells when things happen; :func:`plan_fault` places the fault of each
kind from it (see :mod:`sas.experiment.faults` for what each kind does).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from sas.errors import InputError
from sas.executive import Executive, ExecutiveConfig
from sas.executive.report import CycleReport
from sas.faults import (
    Fault,
    FaultKind,
    arm_disabled,
    object_dropped,
    object_moved,
    object_removed,
    supervise,
    unreachable,
)
from sas.ltm import LTM
from sas.scene import Scene
from sas.world.factory import WorldRequest, make_world

#: Objects a fault may hit: the bottles (the pizza is shared and never carried).
SUBJECTS = ("tomato", "oil", "cheese", "basil")

#: Actions that reach for an object from afar: the symbolic take, a learned far-object action.
REACHES = ("take", "foa")

#: Least distance (m) between a moved object's new spot and the other objects: a hand's width,
#: so that the reach that follows the move does not knock another bottle over.
MOVE_CLEARANCE_M = 0.15


@dataclass(frozen=True)
class Span:
    """One behaviour of the nominal run: its action (verb or primitive kind), on which arm,
    aimed at which object, holding which bottle when it started (None: an empty hand), from
    when to when (world time, s).

    A *reach* goes from afar to a bottle with an empty hand (a take, or the FOA of a learned
    one); a *carry* goes to the pizza holding a bottle (a pour, or its segments).
    """

    action: str
    arm: str
    target: str | None
    held: str | None
    start_s: float
    end_s: float


@dataclass(frozen=True)
class Nominal:
    """The fault-free run of a seed: its behaviours, its end (s) and the objects at the start."""

    spans: tuple[Span, ...]
    end_s: float
    positions_m: Mapping[str, tuple[float, float, float]]


def nominal_run(ltm: LTM, scene: Scene, seed: int, world_name: str) -> Nominal:
    """The fault-free run of the scene drawn from ``seed`` (see :class:`Nominal`)."""
    world = make_world(world_name, WorldRequest(ltm, scene, seed))
    positions = {n: (float(p[0]), float(p[1]), float(p[2])) for n, p in world.positions().items()}
    executive = Executive(ltm, world, ExecutiveConfig(keep_going=True))
    open_spans: dict[int, tuple[str, str, str | None, str | None, float]] = {}
    spans: list[Span] = []

    def record(report: CycleReport) -> None:
        for ended in (*report.ended, *report.stopped):
            if ended.node_id in open_spans:
                action, arm, target, held, start_s = open_spans.pop(ended.node_id)
                spans.append(Span(action, arm, target, held, start_s, report.time_s))
        facts = executive.facts()
        for spec in report.started:
            holding = world.hand_facts.holding_fact
            held = next((b for b in SUBJECTS if holding(spec.arm, b) in facts), None)
            open_spans[spec.node_id] = (spec.action, spec.arm, spec.target, held, report.time_s)

    run = supervise(executive, step_s(world_name), on_report=record)
    return Nominal(tuple(spans), run.time_s, positions)


def plan_fault(kind: FaultKind, seed: int, scene: Scene, nominal: Nominal) -> Fault:
    """Where and when the fault of ``kind`` hits the run of ``seed`` (see the module docstring)."""
    rng = np.random.default_rng([seed, list(FaultKind).index(kind)])
    if kind is FaultKind.OBJECT_MOVED:
        reaches = [
            s
            for s in nominal.spans
            if s.held is None and s.target in SUBJECTS and s.action in REACHES
        ]
        span = _pick(reaches, rng, f"the nominal run of seed {seed} reaches for no bottle")
        assert span.target is not None
        to = _free_spot(scene, span.target, nominal.positions_m, rng)
        return object_moved(span.target, _third_into(span), to)
    if kind is FaultKind.OBJECT_DROPPED:
        carries = [s for s in nominal.spans if s.held is not None and s.target not in SUBJECTS]
        span = _pick(carries, rng, f"the nominal run of seed {seed} carries no bottle")
        assert span.held is not None
        return object_dropped(span.held, _third_into(span))
    if kind is FaultKind.ARM_DISABLED:
        arm = sorted(scene.arms)[int(rng.integers(len(scene.arms)))]
        return arm_disabled(arm, float(rng.uniform(0.0, 0.7 * nominal.end_s)))
    subject = SUBJECTS[int(rng.integers(len(SUBJECTS)))]
    if kind is FaultKind.UNREACHABLE:
        return unreachable(subject)
    first = min((s.start_s for s in nominal.spans if s.target == subject), default=nominal.end_s)
    return object_removed(subject, float(rng.uniform(0.0, first)))


def _pick(spans: Sequence[Span], rng: np.random.Generator, empty: str) -> Span:
    if not spans:
        raise InputError(empty)
    return spans[int(rng.integers(len(spans)))]


def _third_into(span: Span) -> float:
    return span.start_s + (span.end_s - span.start_s) / 3.0


def _free_spot(
    scene: Scene,
    subject: str,
    positions_m: Mapping[str, tuple[float, float, float]],
    rng: np.random.Generator,
) -> tuple[float, float, float]:
    """A point on the table in one of ``subject``'s areas, at least :data:`MOVE_CLEARANCE_M`
    from the other objects if one of 200 draws is, else the draw farthest from them (m)."""
    areas = scene.objects[subject].areas
    others = [
        np.array(p[:2]) for n, p in positions_m.items() if n != subject and n in scene.objects
    ]
    best, best_gap = (0.0, 0.0, scene.table_height_m), -1.0
    for _ in range(200):
        area = scene.areas[areas[int(rng.integers(len(areas)))]]
        x = float(rng.uniform(area.min_m[0], area.max_m[0]))
        y = float(rng.uniform(area.min_m[1], area.max_m[1]))
        gap = min((float(np.linalg.norm(np.array((x, y)) - o)) for o in others), default=np.inf)
        if gap > best_gap:
            best, best_gap = (x, y, scene.table_height_m), gap
        if gap >= MOVE_CLEARANCE_M:
            break
    return best


def step_s(world_name: str) -> float | None:
    """How a world advances: the symbolic one from event to event, the others at 100 Hz."""
    return None if world_name == "symbolic" else ExecutiveConfig().period_s

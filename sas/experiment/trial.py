"""One trial: a pure function of (config, condition, seed) to a :class:`TrialResult`.

A trial loads the learned LTM and the scene named by its :class:`TrialConfig`, builds the world
(by name, :mod:`sas.world.factory`) with the objects drawn from the seed, and runs the task under
the executive with the arms of its condition: both (``dual``), or one (``single``, the arm
alternating with the seed over ``single_arms`` as the paper's single-arm runs alternated sides).
Both conditions of a seed therefore run on the same scene. Nothing else goes in: the result is
the same in any process, on any backend (thread counts pinned by the backends), and the wall
time is kept out of the comparison.

The result holds what Table I and the figure need: success, the simulated execution time (the
world time at which the root task retired), the arm-against-arm contact count (MuJoCo), each
behaviour as it ran, and the run's lower bound (:mod:`sas.experiment.lower_bound`); and, for a
task with two-arm leaves, each two-arm behaviour's times and coupling errors
(:mod:`sas.experiment.two_arm`) and the episodes of arm-object contact (MuJoCo).
"""

from __future__ import annotations

import contextlib
import enum
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from sas.errors import InputError, SasError
from sas.executive.report import CycleReport
from sas.experiment.lower_bound import LowerBound, lower_bound
from sas.experiment.recording import Interval, Recorder, WaitInterval
from sas.experiment.two_arm import TwoArmRecord, records_of
from sas.ltm import LTM

if TYPE_CHECKING:  # the worlds' module is imported by the trial, not by its configuration
    from sas.world.factory import WorldFactory


class Condition(enum.Enum):
    """The two conditions of Table I."""

    SINGLE = "single"
    DUAL = "dual"


class Protocol(enum.Enum):
    """How the trials of Table I are drawn.

    ``randomised`` (sas's): every seed's scene, two bottles on each side, runs in both
    conditions, the single arm alternating with the seed. ``paper`` (Sec. IV): single-arm trials
    have every bottle in that arm's own area, the left arm for seeds ``s % 5 < 3`` and the right
    for the others (3 left and 2 right in any 5 consecutive seeds); dual-arm trials draw the
    bottles over both sides.
    """

    RANDOMISED = "randomised"
    PAPER = "paper"

    @property
    def trials(self) -> int:
        """Its number of trials per condition by default (the paper's 5, sas's 10)."""
        return 5 if self is Protocol.PAPER else 10


#: The world trials run in unless their configuration names another.
DEFAULT_WORLD = "mujoco"


@dataclass(frozen=True)
class TrialConfig:
    """What every trial of an experiment shares: the learned LTM (``.schema`` with its sidecar),
    the scene file, the world, the task (None: the LTM's top-level one), a simulated time limit
    (s), the arms single-arm trials alternate over, whether the executive's look-ahead promises
    shared objects (:mod:`sas.executive.lookahead`; off: contention alone, the paper's
    mechanism), and the protocol drawing the trials."""

    ltm_path: str
    scene_path: str
    world: str = DEFAULT_WORLD
    task: str | None = None
    max_time_s: float = 300.0
    single_arms: tuple[str, ...] = ("left", "right")
    look_ahead: bool = True
    protocol: Protocol = Protocol.RANDOMISED

    def arms(self, condition: Condition, seed: int) -> tuple[str, ...] | None:
        """The arms of a trial: None (all) for dual; for single one arm, by seed parity
        (randomised) or 3 left and 2 right in every 5 seeds (paper)."""
        if condition is Condition.DUAL:
            return None
        if self.protocol is Protocol.PAPER:
            return (self.single_arms[0] if seed % 5 < 3 else self.single_arms[-1],)
        return (self.single_arms[seed % len(self.single_arms)],)

    def bottle_area(self, condition: Condition, seed: int) -> str | None:
        """The one area every bottle of the trial stands in (None: drawn over both sides)."""
        arms = self.arms(condition, seed)
        if self.protocol is Protocol.PAPER and arms is not None:
            return arms[0]
        return None


@dataclass(frozen=True)
class TrialResult:
    """The outcome of one trial (see the module docstring); ``wall_s`` is not compared."""

    condition: Condition
    seed: int
    arms: tuple[str, ...]
    status: str
    time_s: float
    cycles: int
    reason: str
    contact_episodes: int
    intervals: tuple[Interval, ...]
    bound: LowerBound
    failures: tuple[str, ...] = ()
    waits: tuple[WaitInterval, ...] = ()
    wall_s: float = field(default=0.0, compare=False)
    two_arm: tuple[TwoArmRecord, ...] = ()
    object_contact_episodes: int = 0

    @property
    def success(self) -> bool:
        """Whether the root task retired (its postcondition held) in time and the physics shows
        no failure (:mod:`sas.sim.outcome`)."""
        return self.status == "done" and not self.failures

    @property
    def failure_reason(self) -> str:
        """Why the trial failed ("" if it succeeded)."""
        if self.success:
            return ""
        if self.status != "done":
            return f"{self.status}: {self.reason}"
        return "; ".join(self.failures)

    def to_data(self) -> dict[str, Any]:
        """Plain data (JSON)."""
        return {
            "condition": self.condition.value,
            "seed": self.seed,
            "arms": list(self.arms),
            "status": self.status,
            "time_s": self.time_s,
            "cycles": self.cycles,
            "reason": self.reason,
            "contact_episodes": self.contact_episodes,
            "intervals": [vars(i) for i in self.intervals],
            "bound": {
                "chain_s": self.bound.chain_s,
                "chain": list(self.bound.chain),
                "hold_s": self.bound.hold_s,
                "held_object": self.bound.held_object,
            },
            "failures": list(self.failures),
            "waits": [vars(w) for w in self.waits],
            "wall_s": self.wall_s,
            "two_arm": [r.to_data() for r in self.two_arm],
            "object_contact_episodes": self.object_contact_episodes,
        }

    @classmethod
    def from_data(cls, data: dict[str, Any]) -> TrialResult:
        """Inverse of :meth:`to_data` (``KeyError``/``ValueError`` on malformed data)."""
        bound = data["bound"]
        return cls(
            Condition(data["condition"]),
            int(data["seed"]),
            tuple(str(a) for a in data["arms"]),
            str(data["status"]),
            float(data["time_s"]),
            int(data["cycles"]),
            str(data["reason"]),
            int(data["contact_episodes"]),
            tuple(
                Interval(
                    str(i["arm"]),
                    str(i["task"]),
                    str(i["subtask"]),
                    str(i["group"]),
                    float(i["start_s"]),
                    float(i["end_s"]),
                    str(i["status"]),
                )
                for i in data["intervals"]
            ),
            LowerBound(
                float(bound["chain_s"]),
                tuple(str(t) for t in bound["chain"]),
                float(bound["hold_s"]),
                None if bound["held_object"] is None else str(bound["held_object"]),
            ),
            tuple(str(f) for f in data.get("failures", ())),
            tuple(
                WaitInterval(
                    str(w["arm"]),
                    str(w["task"]),
                    str(w["resource"]),
                    str(w["rival"]),
                    float(w["start_s"]),
                    float(w["end_s"]),
                )
                for w in data.get("waits", ())
            ),
            float(data.get("wall_s", 0.0)),
            tuple(TwoArmRecord.from_data(r) for r in data.get("two_arm", ())),
            int(data.get("object_contact_episodes", 0)),
        )


#: The LTMs this process loaded for its trials, by path: a worker runs many trials of one LTM,
#: and parsing and checking it again cost each ~80 ms (pizza). An LTM does not change once
#: loaded (what it keeps, it works out from its statements alone).
_LOADED: dict[str, LTM] = {}


def trial_ltm(path: str) -> LTM:
    """The LTM at ``path`` (:func:`sas.ltm.load_ltm`), loaded once per process and used again
    while every file it was read from (includes too) still has the text it had."""
    from sas.ltm import load_ltm

    ltm = _LOADED.get(path)
    if ltm is None or not _unchanged(ltm.sources):
        ltm = _LOADED[path] = load_ltm(path)
    return ltm


def _unchanged(sources: Mapping[str, str]) -> bool:
    from sas.language.source import read_source

    try:
        return all(read_source(file) == text for file, text in sources.items())
    except InputError:
        return False  # gone or unreadable now: loading it again says why


#: The world factories this process found for its trials, by name: finding one reads every
#: installed distribution's entry points (~20 ms a trial otherwise).
_FACTORIES: dict[str, WorldFactory] = {}


def trial_world_factory(name: str) -> WorldFactory:
    """The factory of the world called ``name`` (:func:`sas.world.factory.world_factory`),
    found once per process."""
    from sas.world.factory import world_factory

    found = _FACTORIES.get(name)
    if found is None:
        found = _FACTORIES[name] = world_factory(name)
    return found


def prepare_worker(world: str) -> None:
    """Import what a trial runs and find the factory of ``world``: what a fresh worker's first
    trial would spend ~1 s on, done while it waits for it. A world that cannot be found is left
    for the trial to report."""
    import sas.executive
    import sas.scene
    import sas.sim.video  # noqa: F401

    with contextlib.suppress(SasError):
        trial_world_factory(world)


#: Called with every cycle's report and the executive (e.g. to snapshot the WM for a picture).
ReportHook = Callable[[CycleReport, Any], None]


def run_trial(
    config: TrialConfig,
    condition: Condition,
    seed: int,
    *,
    video: str | Path | None = None,
    on_report: ReportHook | None = None,
) -> TrialResult:
    """Run one trial (see the module docstring); ``video`` records it (MuJoCo world, 10 frames
    per simulated second) and ``on_report`` watches it, neither changing its result."""
    from sas.executive import Executive, ExecutiveConfig, run_until_done
    from sas.scene import load_scene
    from sas.sim.video import video_recording
    from sas.world.factory import WorldRequest

    started = time.perf_counter()
    ltm = trial_ltm(config.ltm_path)
    scene = load_scene(config.scene_path)
    arms = config.arms(condition, seed)
    request = WorldRequest(ltm, scene, seed, arms, config.bottle_area(condition, seed))
    world = trial_world_factory(config.world).build(request)
    initial = world.facts()
    executive = Executive(
        ltm, world, ExecutiveConfig(arms=arms, look_ahead=config.look_ahead), config.task
    )
    recorder = Recorder(executive, world)
    root_id = executive.alive.root_task
    postcondition = executive.wm[root_id].postcondition if root_id is not None else None
    symbolic = config.world == "symbolic"
    dt_s = None if symbolic else executive.config.period_s
    cycles = 1_000_000 if symbolic else int(config.max_time_s / executive.config.period_s) + 1

    def observe(report: CycleReport) -> None:
        recorder.add(report)
        if on_report is not None:
            on_report(report, executive)

    with video_recording(world, video):
        result = run_until_done(executive, dt_s, cycles, observe)
    waits = recorder.finish(result.time_s, result.status.value)
    root = executive.alive.root_task
    bound = (
        lower_bound(recorder.nodes, recorder.spans, root, initial)
        if root is not None
        else LowerBound(0.0, (), 0.0, None)
    )
    contacts = getattr(world, "contacts", None)
    failures: tuple[str, ...] = ()
    if config.world == "mujoco" and result.status.value == "done" and root is not None:
        from sas.sim.outcome import physical_failures

        failures = physical_failures(
            world,  # type: ignore[arg-type]
            postcondition,
            retired=executive.alive.retired,
        )
    return TrialResult(
        condition,
        seed,
        tuple(executive.arms),
        result.status.value,
        result.time_s,
        result.cycles,
        result.reason,
        int(contacts.episodes) if contacts is not None else 0,
        tuple(sorted(recorder.intervals, key=lambda i: (i.start_s, i.arm, i.task))),
        bound,
        failures,
        waits,
        time.perf_counter() - started,
        records_of(world),
        int(getattr(contacts, "object_episodes", 0)),
    )

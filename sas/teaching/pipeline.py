"""The whole teaching phase for one arm: demonstration in, learned subtasks out.

``teach_arm`` streams a demonstration (MVNX frames and the teacher's commands) through Eq. (1),
the arm manager, the learning of every segment at the moment it closes, and the attentional
binding of segments to the subtasks of the task allocated in the WM for that arm. Its
:class:`~sas.teaching.learned_ltm.Teaching` goes to
:func:`~sas.teaching.learned_ltm.write_learned_ltm`; two one-arm sessions written together give
one learned LTM for both arms.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from sas.errors import InputError
from sas.language.ast import Term
from sas.ltm import LTM
from sas.ltm.learned import abstract_view
from sas.scene import Scene
from sas.teaching.arm_manager import HandAction, Segment, SegmentationConfig
from sas.teaching.binding import Binder, BindingConfig, BindingDecision
from sas.teaching.events import Command
from sas.teaching.learned_ltm import TaughtSubtask, Teaching
from sas.teaching.learning import LearnedMotion, learn_segment
from sas.teaching.mvnx import MotionCapture
from sas.teaching.retarget import RobotGeometry
from sas.teaching.scene import TeachingScene
from sas.teaching.session import SessionResult, run_session
from sas.teaching.world import TeachingWorld

Item = Segment | HandAction


class _Learner:
    """Learns every segment as soon as the arm manager closes it, then lets the binder bind it."""

    def __init__(self, binder: Binder) -> None:
        self.binder = binder
        self.motions: dict[int, LearnedMotion] = {}

    def on_sample(self, sample: int, world: TeachingWorld) -> None:
        self.binder.on_sample(sample, world)

    def on_segment(self, segment: Segment, world: TeachingWorld) -> None:
        self.motions[segment.index] = learn_segment(segment)
        self.binder.on_segment(segment, world)

    def on_action(self, action: HandAction, world: TeachingWorld) -> None:
        self.binder.on_action(action, world)

    def on_cue(self, command: Command, world: TeachingWorld) -> None:
        self.binder.on_cue(command, world)


@dataclass(frozen=True, eq=False)
class SessionOutcome:
    """A taught arm: what goes into the learned LTM, the session, the binding log, the inputs.

    ``unbound`` lists items no subtask acquired, or that have no target object (a segment of a
    hand that never came near an object: nothing to relate it to).
    """

    teaching: Teaching
    result: SessionResult
    decisions: tuple[BindingDecision, ...]
    unbound: tuple[Item, ...]
    scene: TeachingScene
    commands: tuple[Command, ...]


def require_positions(abstract: LTM, scene: TeachingScene) -> None:
    """:class:`InputError` unless the teaching scene places every object of the task."""
    missing = [name for name in abstract.objects if name not in scene.objects]
    if missing:
        raise InputError(
            f"the teaching scene has no position for {', '.join(missing)} "
            f"(scene objects: {', '.join(scene.objects)})"
        )


def teach_arm(
    base: LTM,
    task: Term,
    arm: str,
    capture: MotionCapture,
    commands: Sequence[Command],
    scene: TeachingScene,
    *,
    geometry: RobotGeometry | None = None,
    segmentation: SegmentationConfig | None = None,
    binding: BindingConfig | None = None,
    progress: Callable[[int, int], None] | None = None,
    source: str | None = None,
    task_scene: Scene | None = None,
) -> SessionOutcome:
    """Teach ``task`` (from ``base``, abstract or learned) to ``arm`` from one demonstration.

    ``source`` names the demonstration in the learned file (default: the MVNX file); ``task_scene``
    is the task's scene, whose fact bindings make the teaching world's facts.
    """
    abstract = abstract_view(base)
    require_positions(abstract, scene)
    binder = Binder(abstract, task, arm, binding)
    learner = _Learner(binder)
    result = run_session(
        arm, capture, commands, scene.objects, geometry, segmentation, learner, progress, task_scene
    )
    unbound: list[Item] = list(binder.unbound)
    subtasks = []
    for name, items in binder.bound.items():
        kept: list[Item] = []
        for item in items:
            target = item.target if isinstance(item, Segment) else item.object
            (kept if target is not None else unbound).append(item)
        if kept:
            subtasks.append(
                TaughtSubtask(binder.terms[name], tuple(kept), binder.parents.get(name))
            )
    teaching = Teaching(arm, task, tuple(subtasks), learner.motions, source or capture.source)
    return SessionOutcome(
        teaching, result, tuple(binder.decisions), tuple(unbound), scene, tuple(commands)
    )

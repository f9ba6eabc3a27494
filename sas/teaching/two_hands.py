"""Teaching from one demonstration with both hands: one-arm segments and two-arm episodes.

A task with two-arm leaves (a handover, a two-handed lift and carry) is taught from ONE
recording in which both hands work (a suit records both; the synthetic teacher's
:func:`~sas.teaching.synthetic.teach_synthetic_two_hands`). :func:`teach_two_hands`:

1. runs both arm managers at once on the recording (:func:`~sas.teaching.session.
   run_two_hand_session`) and recognises its two-arm episodes (:func:`~sas.teaching.pairing.
   recognise`: a handover, a two-handed grasp and carry), each learned as a paired primitive;
2. runs the session again with the binding listening: every item that no episode took goes, the
   moment it is emitted, to its arm's attentional binding (:class:`~sas.teaching.binding.Binder`,
   WTA on emphasis over that arm's one-arm subtasks, the WM allocated for both arms so that a
   task needing two unfolds); an episode is bound when its last item is emitted, by WTA on
   emphasis over the task's two-arm leaves on the episode's arms (:func:`bind_episode`).

The outcome is one :class:`~sas.teaching.learned_ltm.Teaching` per arm and one of the episodes,
which :func:`~sas.teaching.learned_ltm.write_learned_ltm` writes as one learned LTM.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from sas.attention.emphasis import emphasis
from sas.attention.period import period_s
from sas.attention.stimulus import stimulus
from sas.errors import InputError
from sas.language.ast import Compound, Const, Term
from sas.language.printer import term_str
from sas.ltm import LTM
from sas.ltm.learned import abstract_view
from sas.scene import Scene
from sas.teaching.arm_manager import HandAction, Segment, SegmentationConfig
from sas.teaching.binding import Binder, BindingConfig, BindingDecision, Candidate
from sas.teaching.events import Command
from sas.teaching.learned_ltm import TaughtSubtask, Teaching, reachable_leaves
from sas.teaching.learning import LearnedMotion, learn_segment
from sas.teaching.mvnx import MotionCapture
from sas.teaching.pairing import EpisodeKind, PairEpisode, episode_items, recognise
from sas.teaching.pipeline import require_positions
from sas.teaching.scene import TeachingScene
from sas.teaching.session import TwoHandResult, run_two_hand_session
from sas.teaching.world import TeachingWorld

#: The verb template kind that demonstrates each episode kind (``[actions.VERB]`` ``template``).
TEMPLATE_OF = {
    EpisodeKind.HANDOVER: "handover",
    EpisodeKind.LIFT: "lift",
    EpisodeKind.CARRY: "carry",
}


@dataclass(frozen=True, eq=False)
class TwoHandOutcome:
    """What a two-hand session taught: the teachings (one per arm, then the episodes'), the
    session, the episodes, the binding log and the items no subtask acquired."""

    teachings: tuple[Teaching, ...]
    result: TwoHandResult
    episodes: tuple[PairEpisode, ...]
    decisions: tuple[BindingDecision, ...]
    unbound: tuple[Segment | HandAction | PairEpisode, ...]


def two_arm_leaves(ltm: LTM, task: Term) -> list[Term]:
    """The ground two-arm leaves below ``task``, for every ordered pair of arms."""
    return [leaf for leaf in reachable_leaves(ltm, task) if ltm.arm_pair(leaf) is not None]


def bind_episode(
    ltm: LTM,
    leaves: Sequence[Term],
    episode: PairEpisode,
    world: TeachingWorld,
    scene: Scene,
    config: BindingConfig,
) -> BindingDecision | None:
    """The two-arm leaf that acquires ``episode``: WTA on emphasis ``e = μ/λ`` over the leaves
    on the episode's arms, ``σ`` from the distance between the episode's object and the leaf's
    nearest object, ``μ`` 1 for a leaf whose verb the scene demonstrates with the episode's
    template and ``waiting_factor`` otherwise; None if no leaf is on those arms."""
    mine = [leaf for leaf in leaves if ltm.arms_of(leaf) == episode.arms]
    if not mine:
        return None
    origin = world.position(episode.object)
    distances = [
        min(
            (float(np.linalg.norm(world.position(o) - origin)) for o in ltm.objects_of(leaf)),
            default=1e3,
        )
        for leaf in mine
    ]
    attention = config.attention
    sigma = stimulus(np.array(distances), attention.distance_scale_m)
    lam = period_s(sigma, np.zeros(len(mine), dtype=bool), attention)
    mu = np.array(
        [1.0 if _demonstrates(leaf, episode, scene) else config.waiting_factor for leaf in mine]
    )
    e = emphasis(mu, lam)
    table = sorted(
        (
            Candidate(term_str(leaf), "enabled", float(m), float(s), float(p), float(v))
            for leaf, m, s, p, v in zip(mine, mu, sigma, lam, e, strict=True)
        ),
        key=lambda c: (-c.emphasis, c.task),
    )
    arms = "+".join(episode.arms)
    return BindingDecision(arms, episode.index, "pair", episode.object, table[0].task, tuple(table))


def _demonstrates(leaf: Term, episode: PairEpisode, scene: Scene) -> bool:
    if not isinstance(leaf, Compound) or len(leaf.args) < 3:
        return False
    verb, subject = leaf.args[1], leaf.args[2]
    effect = scene.actions.get(verb.name) if isinstance(verb, Const) else None
    matches = effect is not None and effect.template is not None
    if matches and effect is not None and effect.template is not None:
        matches = effect.template.kind.value == TEMPLATE_OF[episode.episode]
    return matches and isinstance(subject, Const) and subject.name == episode.object


class _Router:
    """The second pass's listener: one-arm items to their arm's binder (learning each segment),
    episodes to :func:`bind_episode` when their last item has been emitted."""

    def __init__(
        self,
        binders: Mapping[str, Binder],
        episodes: Sequence[PairEpisode],
        bind: Callable[[PairEpisode, TeachingWorld], None],
    ) -> None:
        self.binders = binders
        self.taken = episode_items(episodes)
        self.pending = {
            episode.index: {
                (arm, item.index) for arm, items in episode.items.items() for item in items
            }
            for episode in episodes
        }
        self.episodes = {episode.index: episode for episode in episodes}
        self.bind = bind
        self.motions: dict[str, dict[int, LearnedMotion]] = {arm: {} for arm in binders}

    def on_sample(self, sample: int, world: TeachingWorld) -> None:
        for binder in self.binders.values():
            binder.on_sample(sample, world)

    def on_segment(self, segment: Segment, world: TeachingWorld) -> None:
        if self._took(segment, world):
            return
        self.motions[segment.arm][segment.index] = learn_segment(segment)
        self.binders[segment.arm].on_segment(segment, world)

    def on_action(self, action: HandAction, world: TeachingWorld) -> None:
        if not self._took(action, world):
            self.binders[action.arm].on_action(action, world)

    def on_cue(self, command: Command, world: TeachingWorld) -> None:
        for binder in self.binders.values():
            binder.on_cue(command, world)

    def _took(self, item: Segment | HandAction, world: TeachingWorld) -> bool:
        if item.index not in self.taken.get(item.arm, set()):
            return False
        for index, waiting in self.pending.items():
            waiting.discard((item.arm, item.index))
            if not waiting and index in self.episodes:
                self.bind(self.episodes.pop(index), world)
        return True


def teach_two_hands(
    base: LTM,
    task: Term,
    capture: MotionCapture,
    commands: Sequence[Command],
    scene: TeachingScene,
    task_scene: Scene,
    *,
    segmentation: SegmentationConfig | None = None,
    binding: BindingConfig | None = None,
    source: str | None = None,
) -> TwoHandOutcome:
    """Teach ``task`` (of ``base``) from one demonstration with both hands (module docstring)."""
    abstract = abstract_view(base)
    require_positions(abstract, scene)
    arms = tuple(arm for arm in abstract.arms if arm in task_scene.arms)
    if len(arms) < 2:
        raise InputError(f"a two-hand demonstration needs two arms, the task has {len(arms)}")
    config = binding or BindingConfig()
    first = run_two_hand_session(
        arms, capture, commands, scene.objects, None, segmentation, None, task_scene
    )
    episodes = recognise(first)
    leaves = two_arm_leaves(abstract, task)
    binders = {arm: Binder(abstract, task, arm, config, wm_arms=arms) for arm in arms}
    decisions: list[BindingDecision] = []
    bound: dict[str, list[PairEpisode]] = {}
    unbound: list[Segment | HandAction | PairEpisode] = []

    def bind(episode: PairEpisode, world: TeachingWorld) -> None:
        decision = bind_episode(abstract, leaves, episode, world, task_scene, config)
        if decision is None:
            unbound.append(episode)
            return
        decisions.append(decision)
        bound.setdefault(decision.winner, []).append(episode)

    router = _Router(binders, episodes, bind)
    result = run_two_hand_session(
        arms, capture, commands, scene.objects, None, segmentation, router, task_scene
    )
    label = source or capture.source
    teachings = []
    for arm, binder in binders.items():
        decisions.extend(binder.decisions)
        unbound.extend(binder.unbound)
        subtasks = []
        for name, items in binder.bound.items():
            kept = [i for i in items if (i.target if isinstance(i, Segment) else i.object)]
            unbound.extend(i for i in items if i not in kept)
            if kept:
                subtasks.append(
                    TaughtSubtask(binder.terms[name], tuple(kept), binder.parents.get(name))
                )
        teachings.append(Teaching(arm, task, tuple(subtasks), router.motions[arm], label))
    by_text = {term_str(leaf): leaf for leaf in leaves}
    pair_subtasks = tuple(
        TaughtSubtask(by_text[name], tuple(items)) for name, items in bound.items()
    )
    if pair_subtasks:
        teachings.append(Teaching(arms[0], task, pair_subtasks, {}, label))
    return TwoHandOutcome(tuple(teachings), result, episodes, tuple(decisions), tuple(unbound))

"""Attentional binding of segments to subtasks during a demonstration (paper Sec. III-C, Fig. 4).

The abstract task (e.g. ``pizza``) is allocated in the executive's own working memory
(:class:`~sas.wm.Alive` over a :class:`~sas.wm.WorkingMemory`) for the teaching arm only, and
kept in step with the teaching world's facts: subtasks are allocated, enabled by their
releasers and retired by their postconditions exactly as during execution. Whenever the arm
manager emits a segment or a hand action, **all subtasks of that arm compete for it and the most
emphasised acquires it** (winner-takes-all), with the executive's attention formulas:

* stimulus ``σ = exp(-d / d0)``, with ``d`` the distance from the item's target object (where the
  segment went or worked; for an item without a target, the hand at its end) to the nearest
  object of the subtask (its head's objects and ``uses``), positions as they are at that moment;
* period ``λ = g(σ, ε)``, where ε is *running* for the subtask that acquired the arm's previous
  item (the one being demonstrated) and *waiting* otherwise;
* magnitude ``μ`` = the WM node's magnitude (structure, engagement, the teacher's cues) times a
  state factor: 1 for an enabled subtask, ``waiting_factor`` for one whose releaser does not hold;
* emphasis ``e = μ / λ``; ties go to the subtask whose task text sorts first.

The winner is marked started in the WM (so it and its ancestors are engaged, raising their
magnitude), and every decision is logged with its candidates (:class:`BindingDecision`).

**Order.** The session hands a segment over before the hand action that ends it, and both before
the facts that action changes, so a segment is bound before the subtask it belongs to can retire
(the approach to the bottle is bound to ``take`` before closing the hand retires ``take``).

**Lingering (beyond the paper).** What the teacher does right after a subtask's postcondition
became true still belongs to it: after releasing the bottle, withdrawing the hand is part of
putting it back, not the start of the next topping. So a subtask that has just retired keeps
competing, with ``lingering_factor`` times the magnitude it had, until another subtask of the arm
wins an item. Proximity then decides: the withdrawal starts at the released bottle.

**Cues.** A verbal cue or a pointing gesture naming an object (or a task) multiplies by
``cue_factor`` the magnitude of the arm's highest WM nodes that mention it (so their subtrees),
as the paper's attention manipulation does.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from sas.attention.config import AttentionConfig
from sas.attention.emphasis import emphasis
from sas.attention.period import period_s
from sas.attention.stimulus import stimulus
from sas.errors import InputError
from sas.language.ast import Compound, Condition, Const, Term
from sas.ltm import LTM
from sas.teaching.arm_manager import HandAction, Segment
from sas.teaching.events import Command
from sas.teaching.world import TeachingWorld
from sas.wm import Alive, NodeKind, NodeState, WorkingMemory
from sas.wm.conditions import holds

LOG = logging.getLogger(__name__)

Item = Segment | HandAction


@dataclass(frozen=True)
class BindingConfig:
    """The binding's own factors (see the module docstring) and the executive's attention,
    without its awaited depth (``awaited_gain = 1``): binding recognises what the teacher did,
    and which step should go first is the executive's choice (it would tie with a cue)."""

    cue_factor: float = 2.0
    lingering_factor: float = 0.2
    waiting_factor: float = 0.1
    attention: AttentionConfig = field(default_factory=lambda: AttentionConfig(awaited_gain=1.0))


@dataclass(frozen=True)
class Candidate:
    """One subtask competing for an item: its attention values and state."""

    task: str
    state: str
    magnitude: float
    stimulus: float
    period_s: float
    emphasis: float


@dataclass(frozen=True)
class BindingDecision:
    """Who acquired an item, against whom (candidates sorted by decreasing emphasis)."""

    arm: str
    item_index: int
    item_kind: str
    target: str | None
    winner: str
    candidates: tuple[Candidate, ...]

    @property
    def reason(self) -> str:
        """E.g. ``left #3 foa->pizza: subtask(left,pour,tomato) e=90.0 over ... e=3.8``."""
        best = self.candidates[0]
        text = (
            f"{self.arm} #{self.item_index} {self.item_kind}->{self.target or '-'}: "
            f"{best.task} ({best.state}) e={best.emphasis:.3g}"
        )
        if len(self.candidates) > 1:
            second = self.candidates[1]
            text += f" over {second.task} ({second.state}) e={second.emphasis:.3g}"
        return text


@dataclass
class _Known:
    """A leaf subtask of the arm that the WM has allocated (it may have been deallocated since)."""

    term: Term
    releaser: Condition
    postcondition: Condition | None
    magnitude: float


def _mentions(term: Term, name: str) -> bool:
    if isinstance(term, Const):
        return term.name == name
    if isinstance(term, Compound):
        return term.functor == name or any(_mentions(arg, name) for arg in term.args)
    return False


class Binder:
    """Binds one arm's segments and hand actions to the subtasks of an abstract task."""

    def __init__(
        self,
        ltm: LTM,
        task: Term,
        arm: str,
        config: BindingConfig | None = None,
        wm_arms: tuple[str, ...] | None = None,
    ) -> None:
        """``wm_arms``: the arms the WM allocates the task for (default: ``arm`` alone; a
        two-hand session allocates it for both, so that a task needing two arms unfolds);
        only ``arm``'s one-arm subtasks compete."""
        if arm not in ltm.arms:
            raise InputError(f"the task's LTM has no arm {arm!r} (arms: {', '.join(ltm.arms)})")
        self.ltm = ltm
        self.task = task
        self.arm = arm
        self.config = config or BindingConfig()
        self.wm = WorkingMemory()
        self.alive = Alive(self.wm, ltm, wm_arms or (arm,), self.config.attention)
        self.alive.allocate_root(task)
        self.decisions: list[BindingDecision] = []
        #: Items per subtask (task text), in demonstration order; and the subtasks' terms.
        self.bound: dict[str, list[Item]] = {}
        self.terms: dict[str, Term] = {}
        #: The WM parent task of each subtask (``add(left,tomato)`` for its take, pour, place).
        self.parents: dict[str, str] = {}
        self.unbound: list[Item] = []
        self._facts: frozenset[str] = frozenset()
        self._known: dict[str, _Known] = {}
        #: Subtasks whose postcondition has held while known (the demonstration achieved them,
        #: maybe by another route: a handover gives the receiver the object its take would).
        self._achieved: set[str] = set()
        self._running: str | None = None

    # --------------------------------------------------------------- SessionListener

    def on_sample(self, sample: int, world: TeachingWorld) -> None:
        """Nothing to do per sample: the WM follows the facts, which change only at events."""

    def on_segment(self, segment: Segment, world: TeachingWorld) -> None:
        self._sync(world)
        self._bind(segment, segment.target, segment.goal_position_m, world)

    def on_action(self, action: HandAction, world: TeachingWorld) -> None:
        self._sync(world)
        hand = world.positions().get(action.arm, np.zeros(3))
        self._bind(action, action.object, hand, world)

    def on_cue(self, command: Command, world: TeachingWorld) -> None:
        self._sync(world)
        names = [n for n in (command.object, command.task) if n is not None]
        cued: set[int] = set()
        for node_id in self.wm.preorder():
            record = self.wm[node_id]
            if record.parent in cued:
                cued.add(node_id)  # inside a cued subtree: raised through its ancestor
            elif record.kind is not NodeKind.ROOT and all(
                _mentions(record.term, name) for name in names
            ):
                self.alive.cue_node(node_id, self.config.cue_factor)
                cued.add(node_id)
        self.alive.refresh_magnitudes()
        LOG.info("%s cue %s: raised %d WM nodes", self.arm, "/".join(names), len(cued))

    # -------------------------------------------------------------------- internals

    def _sync(self, world: TeachingWorld) -> None:
        facts = world.facts()
        if facts != self._facts:
            self.alive.apply_facts(facts - self._facts, self._facts - facts)
            self._facts = facts
        self.alive.settle()
        self.alive.take_events()
        self.alive.refresh_magnitudes()
        for record in self.wm.records():
            if record.kind is NodeKind.BEHAVIOUR and record.arms == (self.arm,):
                self.terms.setdefault(record.task, record.term)
                if record.parent is not None:
                    self.parents.setdefault(record.task, self.wm[record.parent].task)
                self._known[record.task] = _Known(
                    record.term, record.releaser, record.postcondition, record.magnitude
                )
        for task, known in self._known.items():
            if known.postcondition is not None and holds(
                known.postcondition, self._facts, self.alive.retired
            ):
                self._achieved.add(task)

    def _candidates(self) -> list[tuple[str, Term, str, float, int | None]]:
        """(task, term, state, μ with its state factor, WM node or None) of every competitor.

        Live WM nodes compete in their WM state. A subtask the WM has deallocated competes as
        *lingering* while its postcondition holds (until another subtask wins an item), and,
        when an ancestor's retirement cut it off before its postcondition ever held, by its own
        releaser: the teacher may still demonstrate it (putting the last bottle back after the
        pizza is complete). One whose postcondition held once and no longer does competes no
        more: it was done (the receiver's take, done by the handover, is not what its hand does
        after putting the cup down).
        """
        live = {
            record.task: record
            for record in self.wm.records()
            if record.kind is NodeKind.BEHAVIOUR and record.arms == (self.arm,)
        }
        found: list[tuple[str, Term, str, float, int | None]] = []
        for task, known in self._known.items():
            record = live.get(task)
            if record is not None:
                enabled = record.state in (NodeState.ENABLED, NodeState.RUNNING)
                state, node_id = ("enabled" if enabled else "waiting"), record.id
            elif known.postcondition is not None and holds(
                known.postcondition, self._facts, self.alive.retired
            ):
                state, node_id = "lingering", None
            elif task in self._achieved:
                continue
            else:
                enabled = holds(known.releaser, self._facts, self.alive.retired)
                state, node_id = ("enabled" if enabled else "waiting"), None
            factor = {
                "enabled": 1.0,
                "waiting": self.config.waiting_factor,
                "lingering": self.config.lingering_factor,
            }[state]
            found.append((task, known.term, state, factor * known.magnitude, node_id))
        return found

    def _bind(
        self, item: Item, target: str | None, hand_m: np.ndarray, world: TeachingWorld
    ) -> None:
        candidates = self._candidates()
        if not candidates:
            self.unbound.append(item)
            LOG.info("%s #%d: no subtask to bind it to", self.arm, item.index)
            return
        origin = world.position(target) if target is not None else np.asarray(hand_m)
        distances = []
        for _, term, _, _, _ in candidates:
            objects = self.ltm.objects_of(term)
            distances.append(
                min(
                    (float(np.linalg.norm(world.position(o) - origin)) for o in objects),
                    default=1e3,
                )
            )
        attention = self.config.attention
        sigma = stimulus(np.array(distances), attention.distance_scale_m)
        running = np.array([task == self._running for task, *_ in candidates])
        lam = period_s(sigma, running, attention)
        mu = np.array([magnitude for _, _, _, magnitude, _ in candidates])
        e = emphasis(mu, lam)
        table = sorted(
            (
                Candidate(task, state, float(m), float(s), float(p), float(value))
                for (task, _, state, _, _), m, s, p, value in zip(
                    candidates, mu, sigma, lam, e, strict=True
                )
            ),
            key=lambda c: (-c.emphasis, c.task),
        )
        winner = table[0].task
        kind = item.kind.value
        decision = BindingDecision(self.arm, item.index, kind, target, winner, tuple(table))
        self.decisions.append(decision)
        LOG.info("%s", decision.reason)
        self.bound.setdefault(winner, []).append(item)
        node_id = next(node for task, _, _, _, node in candidates if task == winner)
        if node_id is not None and not self.wm[node_id].holding:
            self.alive.started(node_id)
            self.alive.refresh_magnitudes()
        for task, _, state, _, _ in candidates:
            if state == "lingering" and task != winner:
                del self._known[task]  # attention to what was just done fades: closed for good
        self._running = winner

    def subtask_terms(self) -> dict[str, Term]:
        """The ground terms of the subtasks that acquired items, by task text."""
        return {task: self.terms[task] for task in self.bound}

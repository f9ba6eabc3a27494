"""The attentional executive: one cycle of alive, releasers, emphasis and contention.

``Executive(ltm, world, config, task).cycle()`` runs one control cycle (paper Sec. II-B, III-C):

1. read the world: time, changed facts and positions (:meth:`World.changes`), the status of
   each running behaviour, and apply the magnitude cues raised since the last cycle;
2. alive: behaviours that ended retire (postcondition true) or fail; releasers and
   postconditions touched by a changed fact are re-evaluated; nodes enable, retire, fail and
   get their children allocated (:class:`~sas.wm.alive.Alive`); running behaviours of retired
   or failed subtrees are stopped;
3. attention: μ top-down over the WM, then σ, λ = g(σ, ε) and e = μ/λ for every behaviour at
   once (arrays), whenever anything moved or changed;
4. contention: winner-takes-all over arms, objects and open alternatives among the enabled
   behaviours that are not running; winners start on their arms (a two-arm behaviour wins
   both arms, and everything else it needs, at once, or waits holding none). A shared object
   (the pizza) is promised to one job at a time, by a look-ahead over the rest of the task
   (:mod:`sas.executive.lookahead`).

A cycle is a function of the WM and what it read, so a trace of the inputs replays it exactly
(:mod:`sas.trace`). When nothing changed, steps 3 and 4 are skipped: their result could not
differ. So is step 4 when it last started nothing without preemption (no candidate's arm was
free, or every such candidate waited for a held object) and neither the candidates, the arms'
holders, the table's slots nor the facts changed since: it would start nothing again and record
nothing. σ, λ and e are worked out only when read (:meth:`BehaviourTable.defer_attention`).

Longer than 400 lines on purpose: the four steps of one cycle read top to bottom in the
paper's order, and they share the executive's per-cycle state (what was read, the slots of the
behaviour table, the decisions); the look-ahead, the report, the root task and the run loop are
modules of their own.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from sas.attention.emphasis import emphasis
from sas.attention.period import period_s
from sas.attention.stimulus import distances_m, stimulus
from sas.contention.decision import Decision, Outcome
from sas.contention.preemption import Preemption, preemptions
from sas.contention.resources import Holder, HoldKind, Resource, ResourceKind
from sas.contention.winner import Candidate, contend
from sas.errors import InputError
from sas.executive.config import ExecutiveConfig
from sas.executive.lookahead import Promises, shared_objects
from sas.executive.report import Allocation, CycleInputs, CycleReport, Ended, Retired
from sas.executive.root import check_task, default_task, parse_task
from sas.language.ast import Term
from sas.ltm import LTM
from sas.ltm.arm_checks import arm_shortage
from sas.wm.alive import Alive, RunOutcome
from sas.wm.table import NONE, Attention
from sas.wm.tree import WorkingMemory
from sas.world.protocol import BehaviourSpec, BehaviourStatus, World


class Executive:
    """The executive of one run of ``task`` (default: the LTM's top-level task) on ``world``."""

    def __init__(
        self,
        ltm: LTM,
        world: World,
        config: ExecutiveConfig | None = None,
        task: Term | str | None = None,
    ) -> None:
        self.config = config or ExecutiveConfig()
        self.ltm = ltm
        self.world = world
        self.arms = _choose_arms(ltm, world, self.config.arms)
        if task is None:
            root = default_task(ltm)
        else:
            root = parse_task(task) if isinstance(task, str) else task
        check_task(ltm, root)
        _check_arms(ltm, world, root, self.arms)
        self.task = root
        self.wm = WorkingMemory()
        self.alive = Alive(
            self.wm,
            ltm,
            self.arms,
            self.config.attention,
            self.config.max_attempts,
            self.config.max_restarts,
            self.config.keep_going,
        )
        self.objects = self.alive.objects
        self._arm_order = {arm: i for i, arm in enumerate(self.arms)}
        self._object_index = {name: i for i, name in enumerate(self.objects)}
        #: The last position read of every hand and object (the world's arrays, which it does
        #: not change afterwards): attention arranges them in rows only when worked out.
        self._seen: dict[str, np.ndarray] = {}
        self._in_hand: dict[str, str] = {}
        self._hand_facts = world.hand_facts
        #: Arm -> node id of the behaviour running on it (both arms of a two-arm one).
        self._running: dict[str, int] = {}
        self._two_arm = ltm.has_two_arm_tasks
        self._held_running: dict[Resource, Holder] = {}
        #: Per arm (declaration order), the node id of its running behaviour or NONE.
        self._busy = np.full(max(len(self.arms), 1), NONE, dtype=np.int64)
        self._holds = 0  # changes of _busy
        self._fact_reads = 0  # cycles that read changed facts
        #: (table layout, candidate writes, arm holds) when contention last started nothing
        #: without preemption, and the fact reads then if a candidate's arm was free (None: no
        #: free candidate, whatever the facts): until they change it would start nothing again
        #: and record nothing (see :meth:`_contend`).
        self._idle_for: tuple[tuple[int, int, int], int | None] | None = None
        self._last_wait: dict[int, tuple[object, ...]] = {}
        self._cues: list[tuple[int | str, float]] = []
        self._cycle = 0
        self.promises = Promises(self.alive, shared_objects(ltm))
        self.alive.allocate_root(root)

    # ------------------------------------------------------------------------ public

    @property
    def outcome(self) -> RunOutcome:
        """RUNNING until the root task retires (DONE) or fails (FAILED)."""
        return self.alive.outcome

    @property
    def cycles(self) -> int:
        """Number of cycles run so far."""
        return self._cycle

    def running(self) -> Mapping[str, int]:
        """Arm -> node id of the behaviour running on it."""
        return dict(self._running)

    def facts(self) -> frozenset[str]:
        """The facts as the executive last read them."""
        return frozenset(self.alive.facts)

    def raise_magnitude(self, node_or_task: int | str, factor: float) -> None:
        """Raise μ of a node (by id) or of every node of a task (by task string) by ``factor``.

        The teacher's cues (pointing, verbal cueing) use this. A cue takes effect at the start of
        the next cycle and is recorded in its inputs; a task cue also applies to nodes of that
        task allocated later. :class:`InputError` for a node that is not in the WM, or a task
        that names what the LTM does not have.
        """
        if not factor > 0 or factor == float("inf"):
            raise InputError(f"a magnitude factor must be positive and finite, not {factor}")
        if isinstance(node_or_task, int) and node_or_task not in self.wm:
            raise InputError(f"no node {node_or_task} in the working memory")
        if isinstance(node_or_task, str):  # a cue of a task no schema has would do nothing
            check_task(self.ltm, parse_task(node_or_task))
        self._cues.append((node_or_task, factor))

    def cycle(self) -> CycleReport:
        """Run one executive cycle and report what it read and did."""
        number = self._cycle
        self._cycle += 1
        inputs, ended = self._read_world()
        self.alive.settle()
        stopped = self._stop_dropped()
        moved = bool(inputs.positions_m)
        events = self.alive.events
        changed = bool(
            moved
            or inputs.facts_added
            or inputs.facts_removed
            or inputs.ended
            or inputs.cues
            or events.allocated
            or events.deallocated
            or events.failed
            or number == 0
        )
        decisions: list[Decision] = []
        started: list[BehaviourSpec] = []
        if changed and self.outcome is RunOutcome.RUNNING:
            self.alive.refresh_magnitudes()
            self._attend()
            decisions, started, preempted = self._contend()
            stopped += preempted
            if started:
                self.alive.settle()
                self.alive.refresh_magnitudes()
                self._attend()
        stopped += self._stop_dropped()
        events = self.alive.take_events()
        return CycleReport(
            cycle=number,
            time_s=inputs.time_s,
            inputs=inputs,
            allocated=tuple(Allocation(*a) for a in events.allocated) if events.allocated else (),
            deallocated=tuple(events.deallocated),
            decisions=tuple(decisions),
            started=tuple(started),
            stopped=tuple(stopped),
            ended=tuple(ended),
            retired=tuple(Retired(*r) for r in events.retired) if events.retired else (),
            failed=tuple(events.failed),
            outcome=self.outcome,
        )

    # ---------------------------------------------------------------------- reading

    def _read_world(self) -> tuple[CycleInputs, list[Ended]]:
        world = self.world
        time_s = world.time_s()
        cues: tuple[tuple[int | str, float], ...] = ()
        if self._cues:
            cues = tuple(self._cues)
            self._cues.clear()
        for target, factor in cues:
            if isinstance(target, int):
                if target in self.wm:
                    self.alive.cue_node(target, factor)
            else:
                self.alive.cue(target, factor)
        changes = world.changes()
        added: tuple[str, ...] = ()
        removed: tuple[str, ...] = ()
        if changes.facts_added or changes.facts_removed:  # most cycles only move
            added = tuple(sorted(changes.facts_added))
            removed = tuple(sorted(changes.facts_removed))
            self._read_facts(added, removed)
            self._fact_reads += 1
        positions = self._read_positions(changes.positions_m)
        status_of, still = world.status, BehaviourStatus.RUNNING
        stopped = [
            (self._arm_order[arm], arm, node_id, status)
            for arm, node_id in self._running.items()
            if (status := status_of(arm)) is not still
        ]
        if not stopped:  # most cycles: every behaviour still runs
            return CycleInputs(time_s, added, removed, positions, (), cues), []
        ended: list[Ended] = []
        statuses: list[tuple[str, BehaviourStatus, str]] = []
        released: set[int] = set()
        for _, arm, node_id, status in sorted(stopped):
            reason = world.failure_reason(arm) if status is BehaviourStatus.FAILURE else ""
            statuses.append((arm, status, reason))
            if node_id not in released:  # a two-arm behaviour ends on both of its arms
                self._release(arm)
                released.add(node_id)
            ended.append(Ended(node_id, self.wm[node_id].task, arm, status, reason))
        # Every ending is read before alive hears of any: one arm's failure may fail a task
        # whose subtree holds the other arm's behaviour, which ended in the same cycle.
        heard: set[int] = set()
        for end in ended:
            if end.node_id not in self.wm or end.node_id in heard:
                continue  # dropped with the subtree of an ending before it, or heard already
            heard.add(end.node_id)
            status, reason = end.status, end.reason
            if status is BehaviourStatus.IDLE:
                status, reason = BehaviourStatus.FAILURE, "the world stopped the behaviour"
            self.alive.ended(end.node_id, status, reason)
        inputs = CycleInputs(time_s, added, removed, positions, tuple(statuses), cues)
        return inputs, ended

    def _read_facts(self, added: tuple[str, ...], removed: tuple[str, ...]) -> None:
        """Hand changed facts to alive, and keep which hand holds which object."""
        self.alive.apply_facts(added, removed)
        for fact in removed:
            taken = self._hand_fact(fact)
            if taken is not None:
                self._in_hand.pop(taken[1], None)
        for fact in added:
            taken = self._hand_fact(fact)
            if taken is not None:
                self._in_hand[taken[1]] = taken[0]

    def _hand_fact(self, fact: str) -> tuple[str, str] | None:
        """(arm, object) of a fact saying one of this run's arms holds one of its objects (the
        world's :attr:`~sas.world.protocol.World.hand_facts`, e.g. ``left.tomato.taken``)."""
        held = self._hand_facts.held_in(fact)
        if held is not None and held[0] in self._arm_order and held[1] in self._object_index:
            return held
        return None

    def _read_positions(self, moved: Mapping[str, np.ndarray]) -> Mapping[str, np.ndarray]:
        """Keep the moved hands' and objects' positions; return them as read (the world hands
        over fresh arrays, shape (3,), that it does not change afterwards)."""
        if not moved:
            return {}
        self._seen.update(moved)
        return dict(moved)

    def _stop_dropped(self) -> list[Ended]:
        """Stop, on the world, running behaviours whose subtree alive retired or failed."""
        stopped = []
        for node_id, arm, task in self.alive.events.stop:
            if self._running.get(arm) == node_id:
                arms = self._arms_of(node_id)
                self.world.stop(arm)
                self._release(arm)
                for each in arms:
                    stopped.append(
                        Ended(node_id, task, each, BehaviourStatus.IDLE, "retired or failed")
                    )
        self.alive.events.stop.clear()
        return stopped

    # -------------------------------------------------------------------- attention

    def _attend(self) -> None:
        """σ, λ = g(σ, ε), e = μ/λ for every behaviour slot at once (the slots below the
        table's ``end``: no behaviour was ever above), from the hands, targets, ε and μ of now,
        worked out when first read (contention, a picture of the WM): in most cycles of a
        physical run the hands moved and nobody reads them. The slots' arms and targets need no
        copy: they change only when a slot is handed out, which works out what is due first."""
        table = self.wm.table
        end = table.end
        seen = dict(self._seen)
        arm, follower = table.arm[:end], table.follower[:end] if self._two_arm else None
        target, running = table.target[:end], table.running[:end].copy()
        mu = table.magnitude[:end].copy()
        table.defer_attention(
            end, lambda: self._attention(seen, arm, follower, target, running, mu)
        )

    def _attention(
        self,
        seen: Mapping[str, np.ndarray],
        arm: np.ndarray,
        follower: np.ndarray | None,
        target: np.ndarray,
        running: np.ndarray,
        mu: np.ndarray,
    ) -> Attention:
        """σ, λ and e per slot, from its hand's (and a two-arm behaviour's follower's) position
        and its target's among the positions ``seen``, ε (``running``) and μ (``mu``)."""
        # a hand not seen yet is at the origin; a target not seen yet, or none (NONE: the
        # last row), is NaN
        hands_m = np.array([seen.get(a, _ORIGIN) for a in self.arms] or [_ORIGIN], dtype=float)
        objects_m = np.array([seen.get(o, _UNSEEN) for o in self.objects] + [_UNSEEN], dtype=float)
        targets = objects_m.take(target, axis=0)
        # d = 0 (σ = 1) without a target, and for a target not seen yet (fmax drops the NaN)
        distance = distances_m(hands_m.take(arm, axis=0), targets)
        np.fmax(distance, 0.0, out=distance)
        if follower is not None:  # a two-arm behaviour is as far as its farther hand: smaller e
            followers = hands_m.take(follower, axis=0)
            np.fmax(distance, np.fmax(distances_m(followers, targets), 0.0), out=distance)
        config = self.config.attention
        sigma = stimulus(distance, config.distance_scale_m)
        lam = period_s(sigma, running, config)
        return sigma, lam, emphasis(mu, lam)

    # ------------------------------------------------------------------- contention

    def _contend(self) -> tuple[list[Decision], list[BehaviourSpec], list[Ended]]:
        """Winner-takes-all among the candidates whose arm is free, then preemption.

        Skipped while nothing it reads changed since it last started nothing without preemption
        (no candidate's arm was free, or every such candidate waited for a held or promised
        object): the same candidates would wait for the same resources, whatever their
        emphasis (none wins, so each waits for the first of its resources that is held), and
        the look-ahead would promise nothing new; no decision would be new. What it reads:
        the table's slots and candidates, the arms' holders (and so the running behaviours'
        resources and the instance commitments), and, once a candidate's arm is free, the facts
        (objects in hands; the WM and the promises change only with them, an ending or a
        start)."""
        table = self.wm.table
        read = (table.layout, table.competing, self._holds)
        idle = self._idle_for
        if idle is not None and idle[0] == read and idle[1] in (None, self._fact_reads):
            return [], [], []
        # Per slot, the behaviour running on its arm if it is a candidate, else NONE
        blocker = np.where(table.candidate, self._busy.take(table.arm), NONE)
        decisions = self._arm_waits(blocker)
        free = np.flatnonzero(table.candidate & (blocker == NONE))
        if free.size == 0 and (not self.config.preemption or not table.candidate.any()):
            self._last_wait.clear()  # no free candidate: none wins, none waits for an object
            self._idle_for = (read, None)
            return decisions, [], []
        competing = table.candidate.copy() if self.config.preemption else None
        candidates = [self._candidate(int(table.node[s]), int(s)) for s in free]
        self._look_ahead(candidates)
        outcome = contend(candidates, self._held()) if candidates else []
        waiting: dict[int, tuple[object, ...]] = {}
        started: list[BehaviourSpec] = []
        for decision in outcome:
            if decision.won:
                decisions.append(decision)
                started.append(self._start(decision.node_id))
                continue
            key = decision.key()
            waiting[decision.node_id] = key
            if self._last_wait.get(decision.node_id) != key:
                decisions.append(decision)
        self._last_wait = waiting
        stopped: list[Ended] = []
        if competing is not None:
            granted = {r for spec in started for r in self.wm[spec.node_id].resources}
            waiting_slots = np.flatnonzero(competing & table.candidate).tolist()
            for preemption in preemptions(
                [self._candidate(int(table.node[s]), s) for s in waiting_slots],
                self._held(),
                {n: float(table.emphasis[self.wm[n].slot]) for n in self._running.values()},
                granted,
                self.config.preemption_margin,
            ):
                decision, ended = self._preempt(preemption)
                decisions.append(decision)
                stopped += ended
                started.append(self._start(preemption.candidate.node_id))
        self._idle_for = (read, self._fact_reads) if not started and competing is None else None
        return decisions, started, stopped

    def _look_ahead(self, candidates: list[Candidate]) -> None:
        """Promise each free shared object that a candidate asks for, where the look-ahead
        can tell which job should hold it first (:mod:`sas.executive.lookahead`)."""
        shared = self.promises.shared
        wanted = {
            r.name
            for c in candidates
            for r in c.resources
            if r.kind is ResourceKind.OBJECT and r.name in shared
        }
        if not wanted or not self.config.look_ahead:
            return
        held = self._held()
        for obj in sorted(wanted):
            if Resource.object(obj) not in held:
                self.promises.look_ahead(obj)

    def _start(self, node_id: int) -> BehaviourSpec:
        spec = self.wm[node_id].spec
        assert spec is not None
        self.world.start(spec)
        self._hold(spec.arms, spec.node_id)
        self.promises.started(spec.node_id, spec.objects)
        self.alive.started(spec.node_id)
        self._last_wait.pop(node_id, None)
        return spec

    def _preempt(self, preemption: Preemption) -> tuple[Decision, list[Ended]]:
        """Stop the victims of ``preemption``; the decision that records it."""
        candidate = preemption.candidate
        table = self.wm.table
        ended, labels = [], []
        for victim in preemption.victims:
            node = self.wm[victim]
            arm = node.arm or ""
            labels.append(f"{arm}: {node.task} (e={float(table.emphasis[node.slot]):.2f})")
            arms = self._arms_of(victim)
            self.world.stop(arm)
            self._release(arm)
            self.alive.preempted(victim)
            for each in arms:
                ended.append(Ended(victim, node.task, each, BehaviourStatus.IDLE, "preempted"))
        decision = Decision(
            candidate.node_id,
            candidate.task,
            candidate.arm,
            Outcome.WON,
            candidate.emphasis,
            None,
            preemption.victims[0],
            f"{candidate.arm}: {candidate.task} preempted {', '.join(labels)}, "
            f"e={candidate.emphasis:.2f}",
        )
        return decision, ended

    def _arm_waits(self, blocker: np.ndarray) -> list[Decision]:
        """Waiting decisions of behaviours whose arm is busy, recorded when the blocker changes;
        ``blocker`` (per slot, the running behaviour that keeps it waiting, or NONE) is kept."""
        table = self.wm.table
        changed = np.flatnonzero((blocker != table.blocker) & (blocker != NONE))
        table.blocker = blocker
        decisions = []
        for slot, holder_id in zip(changed.tolist(), blocker[changed].tolist(), strict=True):
            node = self.wm[int(table.node[slot])]
            holder = self.wm[holder_id]
            arm = node.arm or ""
            decisions.append(
                Decision(
                    node.id,
                    node.task,
                    arm,
                    Outcome.WAITS,
                    float(table.emphasis[slot]),
                    Resource.arm(arm),
                    holder.id,
                    f"{_arms_label(node.arms, arm)}: {node.task} waits: {arm} arm held by "
                    f"{_arms_label(holder.arms, arm)}: {holder.task}",
                )
            )
        return decisions

    def _candidate(self, node_id: int, slot: int) -> Candidate:
        node = self.wm[node_id]
        choices = tuple(Resource.choice(g) for g in self.alive.open_choices(node_id))
        arm = node.arm or ""
        return Candidate(
            node_id,
            node.task,
            arm,
            node.resources + choices,
            float(self.wm.table.emphasis[slot]),
            (self._arm_order.get(arm, 0), node.task, node_id),
            node.arms[1:],
        )

    def _held(self) -> dict[Resource, Holder]:
        """Resources taken now: objects in hands, and everything running behaviours hold."""
        held: dict[Resource, Holder] = {
            Resource.object(obj): Holder(HoldKind.HAND, arm) for obj, arm in self._in_hand.items()
        }
        held.update(self._held_running)
        for obj, promise in self.promises.current().items():
            held.setdefault(
                Resource.object(obj),
                Holder(HoldKind.PROMISED, promise.arm, promise.job, promise.task, promise.why),
            )
        return held

    def _hold(self, arms: tuple[str, ...], node_id: int) -> None:
        for arm in arms:
            self._running[arm] = node_id
            self._busy[self._arm_order[arm]] = node_id
        self._holds += 1
        node = self.wm[node_id]
        holder = Holder(HoldKind.RUNNING, arms[0], node_id, node.task, followers=arms[1:])
        for resource in node.resources:
            self._held_running[resource] = holder

    def _arms_of(self, node_id: int) -> list[str]:
        """The arms the running behaviour ``node_id`` holds, in declaration order."""
        return [arm for arm in self.arms if self._running.get(arm) == node_id]

    def _release(self, arm: str) -> None:
        """Free every arm and resource of the behaviour running on ``arm``."""
        node_id = self._running[arm]
        for each in self._arms_of(node_id):
            del self._running[each]
            self._busy[self._arm_order[each]] = NONE
        self._holds += 1
        for resource, holder in list(self._held_running.items()):
            if holder.node_id == node_id:
                del self._held_running[resource]


#: Where a hand is before it was seen, and a target that was not seen or that there is none of.
_ORIGIN = np.zeros(3)
_UNSEEN = np.full(3, np.nan)


def _arms_label(arms: tuple[str, ...], arm: str) -> str:
    """``left``, or ``left+right`` for a two-arm behaviour (``arm`` if it names none)."""
    return "+".join(arms) if arms else arm


def _check_arms(ltm: LTM, world: World, task: Term, arms: tuple[str, ...]) -> None:
    """:class:`InputError` before the run if ``task`` needs more arms than ``arms`` (at the
    two-arm task, with its position), or has two-arm tasks that ``world`` cannot execute."""
    shortage = arm_shortage(ltm, task, arms)
    if shortage is not None:
        raise InputError(f"impossible with these arms:\n{shortage}")
    if ltm.has_two_arm_tasks and not getattr(world, "runs_two_arm_behaviours", False):
        raise InputError(
            f"{type(world).__name__} cannot execute two-arm behaviours yet "
            "(the symbolic world can: --world symbolic)"
        )


def _choose_arms(ltm: LTM, world: World, wanted: tuple[str, ...] | None) -> tuple[str, ...]:
    available = tuple(arm for arm in ltm.arms if arm in world.arms)
    if wanted is None:
        return available
    unknown = [arm for arm in wanted if arm not in available]
    if unknown:
        raise InputError(
            f"unknown arm {', '.join(unknown)} (arms: {', '.join(available) or 'none'})"
        )
    return tuple(arm for arm in available if arm in wanted)

"""A script derived from the task itself: what the synthetic teacher demonstrates by default.

The task is run in the symbolic world (:mod:`sas.world.symbolic`) with the teaching arm alone
and the teacher's seed; the leaves that finished successfully, in the order they started,
become the script, each leaf ``subtask(A,VERB,O,T,...)`` one step: its verb's motion template
(the scene's ``[actions.VERB]`` ``template``) on its subject ``O`` and its target (the
template's own ``target``, else ``T``, else the first object the leaf ``uses``). So any task
whose verbs have templates can be demonstrated, in an order its releasers allow.

A task with two-arm leaves is run with both arms (:func:`derive_two_hand_script`): each leaf
keeps the arms it ran on, so the two-hand teacher (:mod:`sas.teaching.pair_plan`) performs a
one-arm leaf with its arm and a two-arm leaf (a handover, a lift, a carry) with both.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from sas.errors import InputError
from sas.executive.config import ExecutiveConfig
from sas.executive.executive import Executive
from sas.executive.report import CycleReport
from sas.executive.run import RunStatus, run_until_done
from sas.language.ast import Compound, Const, Term
from sas.language.printer import term_str
from sas.ltm import LTM
from sas.scene import Scene
from sas.teaching.script import ScriptStep, Verb
from sas.world.protocol import BehaviourSpec, BehaviourStatus
from sas.world.symbolic import SymbolicWorld


@dataclass(frozen=True)
class DemonstratedLeaf:
    """A leaf the symbolic run executed, and the step that demonstrates it."""

    term: Term
    step: ScriptStep


def executed_leaves(
    ltm: LTM, task: Term, scene: Scene, arm: str | tuple[str, ...], seed: int
) -> tuple[tuple[Term, BehaviourSpec], ...]:
    """The leaves (ground terms and their behaviours) that a symbolic run of ``task`` with
    ``arm`` alone (or the arms of a tuple) finished successfully, in the order they started;
    :class:`InputError` if the run does not reach DONE."""
    arms = (arm,) if isinstance(arm, str) else arm
    for each in arms:
        if each not in scene.arms:
            raise InputError(f"the scene has no arm {each!r} (arms: {', '.join(scene.arms)})")
    missing = [name for name in ltm.objects if name not in scene.objects]
    if missing:
        raise InputError(
            f"scene {scene.source} has no object {', '.join(missing)} that the task uses"
        )
    world = SymbolicWorld(scene, seed, arms)
    executive = Executive(ltm, world, ExecutiveConfig(arms=arms), task)
    started: dict[int, tuple[int, Term, BehaviourSpec]] = {}
    finished: list[tuple[int, Term, BehaviourSpec]] = []

    def on_report(report: CycleReport) -> None:
        for spec in report.started:
            started[spec.node_id] = (len(started), executive.wm[spec.node_id].term, spec)
        for ended in report.ended:
            if ended.status is BehaviourStatus.SUCCESS and ended.node_id in started:
                finished.append(started.pop(ended.node_id))

    result = run_until_done(executive, on_report=on_report)
    if result.status is not RunStatus.DONE:
        raise InputError(
            f"cannot derive a script: {term_str(task)} with {' and '.join(arms)} does not finish "
            f"in the symbolic world (seed {seed}: {result.status.value}, {result.reason}); "
            f"give --script"
        )
    return tuple((term, spec) for _, term, spec in sorted(finished, key=lambda f: f[0]))


def leaf_step(term: Term, spec: BehaviourSpec, scene: Scene) -> ScriptStep:
    """The step that demonstrates leaf ``term`` (its behaviour ``spec``), by its verb's
    template (module docstring)."""
    if not isinstance(term, Compound) or len(term.args) < 2:
        raise InputError(f"{term_str(term)} is no leaf subtask(A,VERB,...)")
    verb = term.args[1]
    effect = scene.actions.get(verb.name) if isinstance(verb, Const) else None
    if effect is None or effect.template is None:
        with_templates = [v for v, e in scene.actions.items() if e.template is not None]
        raise InputError(
            f"cannot demonstrate {term_str(term)}: the scene declares no motion template for "
            f"its verb (add template = ... to [actions.{term_str(verb)}]; verbs with one: "
            f"{', '.join(with_templates) or 'none'})"
        )
    names = [arg.name for arg in term.args[2:] if isinstance(arg, Const)]
    subject = names[0] if names else None
    template = effect.template
    target = template.target or (names[1] if len(names) > 1 else None)
    if target is None and spec.target is not None and spec.target != subject:
        target = spec.target
    return ScriptStep(Verb.of(template.kind), subject, target, template)


def derive_script(
    ltm: LTM, task: Term, scene: Scene, arm: str, seed: int
) -> tuple[DemonstratedLeaf, ...]:
    """The script of ``task`` for ``arm`` (module docstring), leaf by leaf."""
    return tuple(
        DemonstratedLeaf(term, leaf_step(term, spec, scene))
        for term, spec in executed_leaves(ltm, task, scene, arm, seed)
    )


@dataclass(frozen=True)
class HandStep:
    """One step of a two-hand demonstration: the arms that perform it (the leader first), the
    step, and the meeting point of a handover (m, robot base frame)."""

    arms: tuple[str, ...]
    step: ScriptStep
    meet_m: tuple[float, float, float] | None = None


def derive_two_hand_script(
    ltm: LTM, task: Term, scene: Scene, seed: int
) -> tuple[tuple[Term, HandStep], ...]:
    """The two-hand script of ``task``: its leaves as a symbolic run with every arm of the
    scene that the LTM declares finished them, each with its arms (module docstring)."""
    arms = tuple(arm for arm in ltm.arms if arm in scene.arms)
    found = []
    for term, spec in executed_leaves(ltm, task, scene, arms, seed):
        step = leaf_step(term, spec, scene)
        effect = (
            scene.actions.get(term.args[1].name)
            if isinstance(term, Compound) and isinstance(term.args[1], Const)
            else None
        )
        found.append((term, HandStep(spec.arms, step, effect.meet_m if effect else None)))
    return tuple(found)


def script_text(steps: Sequence[ScriptStep]) -> str:
    """Steps as a script says them (``take red, put red on base, ...``)."""
    return ", ".join(step.text() for step in steps)

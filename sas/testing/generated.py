"""Random well-formed dual-arm tasks, as text the user's own tools read: LTM text plus a scene.

:func:`build_task` turns a plain description (:class:`TaskPlan`) into a ``.schema`` text and a
:class:`~sas.world.scene.Scene` that runs it in the symbolic world; the Hypothesis strategies of
:mod:`sas.testing.strategies` draw the descriptions. A plan's task is solvable by construction:

* every leaf ``step(A,sK,O)`` makes its own postcondition ``O.sK`` true (the scene's action
  ``sK`` adds it), and may use one more object (``uses``), which creates contention;
* releasers only read postconditions of earlier steps (``O.sK``) or ``done(...)`` of an earlier
  step of the same part, so the ordering is acyclic;
* parts ``partP(A)`` leave the arm open, so one arm alone can do every part, and two arms
  compete for them.
"""

from __future__ import annotations

from dataclasses import dataclass

from sas.world.scene import ActionEffect, Area, ArmSpec, ObjectSpec, Scene


@dataclass(frozen=True)
class StepPlan:
    """One leaf: its object, an optional extra object it uses, the earlier steps it waits for
    (by index) and whether it waits through ``done(...)`` for the previous step of its part."""

    obj: int
    uses: int | None
    after: tuple[int, ...]
    chained: bool
    duration_s: float


@dataclass(frozen=True)
class TaskPlan:
    """A task: its objects (count), its parts (tuples of step indices) and its steps."""

    objects: int
    parts: tuple[tuple[int, ...], ...]
    steps: tuple[StepPlan, ...]
    part_after: tuple[tuple[int, ...], ...]


@dataclass(frozen=True)
class GeneratedTask:
    """A generated task ready to run: LTM text, root task, scene and the plan it came from."""

    ltm_text: str
    task: str
    scene: Scene
    plan: TaskPlan


ARMS = ("left", "right")


def _object(index: int) -> str:
    return f"o{index}"


def _post(plan: TaskPlan, step: int) -> str:
    return f"{_object(plan.steps[step].obj)}.s{step}"


def _conjunction(atoms: list[str]) -> str:
    return " & ".join(atoms) if atoms else "true"


def build_task(plan: TaskPlan) -> GeneratedTask:
    """The ``.schema`` text and the scene of ``plan`` (see the module docstring)."""
    objects = [_object(i) for i in range(plan.objects)]
    lines = [f"arms {', '.join(ARMS)}.", f"objects {', '.join(objects)}."]
    part_items = []
    for p in range(len(plan.parts)):
        releaser = _conjunction([_post(plan, s) for s in plan.part_after[p]])
        part_items.append(f"(part{p}(A), {releaser})")
    every = _conjunction([_post(plan, s) for s in range(len(plan.steps))])
    lines.append(f"schema(job, <{', '.join(part_items)}>, {every}).")
    for p, members in enumerate(plan.parts):
        items = []
        for position, s in enumerate(members):
            step = plan.steps[s]
            atoms = [_post(plan, a) for a in step.after]
            if step.chained and position > 0:
                previous = members[position - 1]
                atoms.append(f"done(step(A,s{previous},{_object(plan.steps[previous].obj)}))")
            items.append(f"(step(A,s{s},{_object(step.obj)}), {_conjunction(atoms)})")
        post = _conjunction([_post(plan, s) for s in members])
        lines.append(f"schema(part{p}(A), <{', '.join(items)}>, {post}).")
    for s, step in enumerate(plan.steps):
        uses = f", uses({_object(step.uses)})" if step.uses is not None else ""
        lines.append(f"schema(step(A,s{s},O), <>, O.s{s}{uses}).")
    return GeneratedTask("\n".join(lines) + "\n", "job", _scene(plan), plan)


def _scene(plan: TaskPlan) -> Scene:
    table = Area("table", (0.35, -0.45), (0.55, 0.45))
    arms = {
        "left": ArmSpec("left", (0.25, 0.30, 0.95), ("table",)),
        "right": ArmSpec("right", (0.25, -0.30, 0.95), ("table",)),
    }
    objects = {_object(i): ObjectSpec(_object(i), ("table",)) for i in range(plan.objects)}
    actions = {
        f"s{s}": ActionEffect(f"s{s}", step.duration_s, adds=(f"{{O}}.s{s}",))
        for s, step in enumerate(plan.steps)
    }
    return Scene({"table": table}, arms, objects, actions, separation_m=0.0, source="<generated>")

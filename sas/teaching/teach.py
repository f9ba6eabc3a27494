"""Teaching a learned LTM end to end, as ``sas teach`` does, for the CLI, experiments and tests.

Each arm's demonstration (an MVNX recording and its events, or the synthetic teacher's) goes
the real way: retargeting, online segmentation, learning and binding (:func:`teach_arm`). The
sessions are merged into one learned LTM on top of the task's LTM (abstract, or learned: then
it is extended and keeps what was not retaught), written atomically with its sidecar, and the
task's scene file is copied beside it so that ``sas run`` finds it. Nothing here prints: the
caller shows progress through ``progress`` and reports the returned outcomes.

A task with two-arm leaves (``LTM.has_two_arm_tasks``) is demonstrated with both hands in ONE
recording (:func:`synthetic_two_hand_demonstration`, or a recorded one with both hands) and taught
by :func:`teach_two_hand_demonstration` (:mod:`sas.teaching.two_hands`).
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from sas.errors import InputError
from sas.executive.root import check_task, default_task
from sas.io.atomic import check_writable, write_atomic
from sas.language.ast import Compound, Const, Term
from sas.language.parser import parse_task
from sas.ltm import LTM, load_ltm
from sas.ltm.learned import abstract_view, load_learned_ltm
from sas.primitives.base import Primitive as MotionPrimitive
from sas.resources import shipped_ltm
from sas.scene import Scene, pizza_scene, scene_sibling, task_scene_of
from sas.teaching import TEACH_SEED
from sas.teaching.arm_manager import SegmentationConfig
from sas.teaching.derive import derive_script, derive_two_hand_script
from sas.teaching.events import check_cue_names, read_events
from sas.teaching.learned_ltm import write_learned_ltm
from sas.teaching.mvnx import read_mvnx
from sas.teaching.pipeline import SessionOutcome, teach_arm
from sas.teaching.plan import templates_of
from sas.teaching.scene import TeachingScene, teaching_scene
from sas.teaching.script import ScriptStep, parse_script
from sas.teaching.synthetic import teach_synthetic, teach_synthetic_two_hands
from sas.teaching.two_hands import TwoHandOutcome, teach_two_hands

#: Reports a session's progress: (samples done, samples in all).
Progress = Callable[[int, int], None]


@dataclass(frozen=True)
class Demonstration:
    """One arm's demonstration: its MVNX and events files, where the objects stood, and the
    name the learned file gives it (``left (synthetic teacher, seed 2)``)."""

    arm: str
    mvnx_path: Path
    events_path: Path
    scene: TeachingScene
    source: str


def open_base(ltm_path: str | Path) -> tuple[LTM, dict[str, MotionPrimitive]]:
    """The LTM taught on top of, and its learned parameters (none for an abstract LTM)."""
    base = load_ltm(ltm_path)
    parameters = load_learned_ltm(ltm_path)[1] if base.primitives else {}
    return base, parameters


def prepare_output(out: str | Path) -> None:
    """Make ``out``'s folder and check that the learned LTM can be written there, before any
    demonstration is taught (:class:`InputError` if not)."""
    target = Path(out)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
    except FileExistsError as error:
        raise InputError(
            f"cannot write {target}: {target.parent} is a file, not a folder"
        ) from error
    except OSError as error:
        raise InputError(f"cannot write {target}: {error.strerror}") from error
    check_writable(target)


def teaching_model(task_scene: Scene | None) -> Scene:
    """The scene the synthetic teacher demonstrates in: the task's, else the pizza's."""
    return task_scene or pizza_scene()


def check_scripts(
    base: LTM,
    scripts: Mapping[str, str | None],
    task_text: str,
    task_scene: Scene | None = None,
) -> None:
    """:class:`InputError` if a script has a bad step or names an object the LTM does not
    declare, before any demonstration is made (None: the scene's default script, if any;
    else it is derived from the task, :func:`demonstration_script`)."""
    model = teaching_model(task_scene)
    for arm, script in scripts.items():
        text = script or model.teaching_script(arm)
        if not text:
            continue
        named = [n for step in parse_script(text, templates_of(model)) for n in step.names]
        unknown = sorted({name for name in named if name not in base.objects})
        if unknown:
            raise InputError(
                f"the {'script' if script else 'default script of ' + Path(model.source).name} "
                f"names "
                f"{', '.join(unknown)}, not an object of the LTM (objects: "
                f"{', '.join(base.objects)}): give --script with the steps of {task_text}"
            )


def demonstration_script(
    base: LTM,
    task: Term,
    arm: str,
    seed: int,
    script: str | None = None,
    task_scene: Scene | None = None,
) -> str | tuple[ScriptStep, ...]:
    """What the synthetic teacher demonstrates with ``arm``: ``script`` if given, else the
    scene's default script for the arm, else one derived from ``task`` (a symbolic run with
    that arm alone and ``seed``, :mod:`sas.teaching.derive`)."""
    if script:
        return script
    model = teaching_model(task_scene)
    if model.teaching_script(arm):
        return model.teaching_script(arm)
    leaves = derive_script(abstract_view(base), task, model, arm, seed)
    return tuple(leaf.step for leaf in leaves)


def synthetic_demonstration(
    arm: str,
    folder: str | Path,
    seed: int,
    script: str | Sequence[ScriptStep] | None = None,
    scene: TeachingScene | None = None,
    task_scene: Scene | None = None,
) -> Demonstration:
    """The synthetic teacher demonstrates ``script`` (its text or steps; None: the whole
    pizza) with ``arm`` in ``task_scene``, writing its files into ``folder``."""
    session = teach_synthetic(
        arm, folder, seed=seed, script=script, scene=scene, task_scene=task_scene
    )
    return Demonstration(
        arm,
        session.mvnx_path,
        session.events_path,
        session.scene,
        f"{arm} (synthetic teacher, seed {seed})",
    )


def recorded_demonstration(
    arm: str, mvnx_path: str | Path, events_path: str | Path, scene: TeachingScene
) -> Demonstration:
    """A recorded demonstration of ``arm`` (an Xsens MVNX file and the teacher's events)."""
    mvnx = Path(mvnx_path)
    return Demonstration(arm, mvnx, Path(events_path), scene, f"{arm} from {mvnx.name}")


def teach_demonstration(
    base: LTM,
    task: Term,
    demonstration: Demonstration,
    segmentation: SegmentationConfig | None = None,
    progress: Progress | None = None,
    task_scene: Scene | None = None,
) -> SessionOutcome:
    """One arm's session on ``demonstration``: segments learned and bound to ``task``, its facts
    made by ``task_scene``'s bindings (:func:`task_scene_of`). A cue naming no object or
    task of ``base`` is an :class:`InputError` before the session starts."""
    capture = read_mvnx(demonstration.mvnx_path)
    commands = read_events(demonstration.events_path, base.arms)
    check_cue_names(commands, base.objects, task_names(base), str(demonstration.events_path))
    return teach_arm(
        base,
        task,
        demonstration.arm,
        capture,
        commands,
        demonstration.scene,
        segmentation=segmentation,
        progress=progress,
        source=demonstration.source,
        task_scene=task_scene,
    )


def task_names(ltm: LTM) -> set[str]:
    """The names a task cue may use: the functors and constants of the LTM's tasks."""
    names: set[str] = set()
    pending = [s.head for s in ltm.schemas] + [i.task for s in ltm.schemas for i in s.body]
    pending += [p.task for p in ltm.primitives]
    while pending:
        term = pending.pop()
        if isinstance(term, Const):
            names.add(term.name)
        elif isinstance(term, Compound):
            names.add(term.functor)
            pending.extend(term.args)
    return names


def synthetic_two_hand_demonstration(
    base: LTM,
    task: Term,
    folder: str | Path,
    seed: int,
    task_scene: Scene,
    scene: TeachingScene | None = None,
) -> Demonstration:
    """The synthetic teacher demonstrates ``task`` with both hands in one session (its script
    derived from a symbolic run with both arms, :func:`derive_two_hand_script`)."""
    steps = derive_two_hand_script(abstract_view(base), task, task_scene, seed)
    session = teach_synthetic_two_hands(
        folder, [step for _, step in steps], task_scene, seed, scene
    )
    return Demonstration(
        "both",
        session.mvnx_path,
        session.events_path,
        session.scene,
        f"both hands (synthetic teacher, seed {seed})",
    )


def teach_two_hand_demonstration(
    base: LTM,
    task: Term,
    demonstration: Demonstration,
    task_scene: Scene,
    segmentation: SegmentationConfig | None = None,
) -> TwoHandOutcome:
    """Both arms taught from one demonstration with both hands (:func:`teach_two_hands`)."""
    capture = read_mvnx(demonstration.mvnx_path)
    commands = read_events(demonstration.events_path, base.arms)
    check_cue_names(commands, base.objects, task_names(base), str(demonstration.events_path))
    return teach_two_hands(
        base,
        task,
        capture,
        commands,
        demonstration.scene,
        task_scene,
        segmentation=segmentation,
        source=demonstration.source,
    )


def write_taught(
    out: str | Path,
    base_path: str | Path,
    base: LTM,
    outcomes: Sequence[SessionOutcome | TwoHandOutcome],
    parameters: Mapping[str, MotionPrimitive] | None = None,
) -> LTM:
    """Merge the sessions into the learned LTM ``out`` on top of ``base`` (read from
    ``base_path``, with its learned ``parameters``), and copy the task's scene beside it."""
    teachings = [
        teaching
        for outcome in outcomes
        for teaching in (
            outcome.teachings if isinstance(outcome, TwoHandOutcome) else (outcome.teaching,)
        )
    ]
    ltm = write_learned_ltm(out, base, teachings, parameters)
    scene = scene_sibling(base_path)
    if scene.is_file():
        target = scene_sibling(out)
        if target.resolve() != scene.resolve():
            write_atomic(target, scene.read_bytes())
    return ltm


def teach_pizza(folder: str | Path, teach_seed: int = TEACH_SEED) -> Path:
    """The learned pizza in ``folder`` (``learned.schema``), taught by the synthetic teacher
    with both arms (seeds ``teach_seed``, ``teach_seed + 1``) if it is not there yet: what
    ``sas teach --synthetic --seed teach_seed`` writes."""
    return teach_task(folder, shipped_ltm("pizza.schema"), "pizza", teach_seed)


def teach_task(
    folder: str | Path,
    ltm_path: str | Path,
    task_text: str | None = None,
    teach_seed: int = TEACH_SEED,
) -> Path:
    """The learned LTM of the task file ``ltm_path`` in ``folder`` (``learned.schema``, with
    its scene beside it), taught by the synthetic teacher with every arm (seeds
    ``teach_seed``, ``teach_seed + 1``, ...) if it is not there yet: what ``sas teach
    --synthetic --ltm LTM_PATH --task TASK --seed teach_seed`` writes. ``task_text`` None: the
    LTM's top-level task."""
    schema = Path(folder) / "learned.schema"
    if schema.is_file():
        return schema
    base, parameters = open_base(ltm_path)
    task = parse_task(task_text) if task_text is not None else default_task(base)
    check_task(base, task)
    prepare_output(schema)
    task_scene = task_scene_of(ltm_path)
    with tempfile.TemporaryDirectory() as scratch:
        if abstract_view(base).has_two_arm_tasks and task_scene is not None:
            demo = synthetic_two_hand_demonstration(base, task, scratch, teach_seed, task_scene)
            both = teach_two_hand_demonstration(base, task, demo, task_scene)
            write_taught(schema, ltm_path, base, [both], parameters)
            return schema
        outcomes: list[SessionOutcome | TwoHandOutcome] = []
        for k, arm in enumerate(base.arms):
            seed = teach_seed + k
            script = demonstration_script(base, task, arm, seed, task_scene=task_scene)
            demonstration = synthetic_demonstration(
                arm,
                scratch,
                seed,
                script,
                teaching_scene(arm, seed, task_scene),
                task_scene,
            )
            outcomes.append(teach_demonstration(base, task, demonstration, task_scene=task_scene))
    write_taught(schema, ltm_path, base, outcomes, parameters)
    return schema


def teach_synthetic_ltm(
    base: LTM,
    task: Term,
    arms: Sequence[str],
    folder: str | Path,
    *,
    seed: int = 0,
    script: str | None = None,
    task_scene: Scene | None = None,
) -> Path:
    """Teach ``task`` of ``base`` to ``arms`` (teacher seeds ``seed``, ``seed + 1``, ...) in
    ``task_scene`` (default: the pizza's) from ``script`` (default:
    :func:`demonstration_script`); write ``folder/learned.schema`` and return its path."""
    folder = Path(folder)
    teachings = []
    for k, arm in enumerate(arms):
        steps = demonstration_script(base, task, arm, seed + k, script, task_scene)
        demo = teach_synthetic(arm, folder, seed=seed + k, script=steps, task_scene=task_scene)
        outcome = teach_arm(
            base,
            task,
            arm,
            read_mvnx(demo.mvnx_path),
            read_events(demo.events_path, base.arms),
            demo.scene,
            task_scene=task_scene,
        )
        teachings.append(outcome.teaching)
    schema = folder / "learned.schema"
    write_learned_ltm(schema, base, teachings)
    return schema

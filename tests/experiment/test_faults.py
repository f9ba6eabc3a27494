"""``sas experiment faults`` in the symbolic world: trials, the table, and resuming."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.executive import Executive, ExecutiveConfig
from sas.experiment.faults import (
    FaultOutcome,
    FaultTrialResult,
    fault_table,
    load_results,
    nominal_run,
    plan_fault,
    run_experiment,
    run_fault_trial,
)
from sas.faults import (
    Fault,
    FaultInjector,
    FaultKind,
    ObjectDropped,
    ObjectMoved,
    ObjectRemoved,
    Verdict,
    arm_disabled,
    object_dropped,
    object_moved,
    object_removed,
    supervise,
    unreachable,
)
from sas.ltm import load_ltm
from sas.resources import shipped_ltm
from sas.scene import load_scene
from sas.world.symbolic import SymbolicWorld

PIZZA = load_ltm(shipped_ltm("pizza.schema"))
SCENE = load_scene(shipped_ltm("pizza.scene.toml"))
EXPECTED = {
    FaultKind.OBJECT_MOVED: {FaultOutcome.RECOVERED},
    FaultKind.OBJECT_DROPPED: {FaultOutcome.RECOVERED},
    FaultKind.ARM_DISABLED: {FaultOutcome.RECOVERED, FaultOutcome.REPORTED},
    FaultKind.UNREACHABLE: {FaultOutcome.REPORTED},
    FaultKind.OBJECT_REMOVED: {FaultOutcome.REPORTED},
}


@pytest.mark.parametrize("kind", list(FaultKind))
def test_each_fault_is_recovered_or_reported_with_a_reason(kind: FaultKind) -> None:
    for seed in range(4):
        result = run_fault_trial(PIZZA, SCENE, kind, seed)
        assert FaultOutcome(result.outcome) in EXPECTED[kind], result
        assert result.fault.startswith(kind.value + "(")
        if result.outcome == FaultOutcome.REPORTED.value:
            assert result.reasons and all(result.reasons)


def test_faults_are_placed_inside_the_behaviour_they_are_meant_to_hit() -> None:
    nominal = nominal_run(PIZZA, SCENE, 3, "symbolic")  # basil's new area is crowded
    moved = plan_fault(FaultKind.OBJECT_MOVED, 3, SCENE, nominal)
    assert isinstance(moved, ObjectMoved)
    assert any(
        s.target == moved.obj and s.held is None and s.start_s < moved.at_s < s.end_s
        for s in nominal.spans
    )
    assert SCENE.area_of(np.array(moved.to_m)) in SCENE.objects[moved.obj].areas
    others = [p for n, p in nominal.positions_m.items() if n not in (moved.obj, "left", "right")]
    assert all(np.linalg.norm(np.subtract(moved.to_m, p)[:2]) >= SCENE.separation_m for p in others)
    dropped = plan_fault(FaultKind.OBJECT_DROPPED, 3, SCENE, nominal)
    assert isinstance(dropped, ObjectDropped)
    assert any(
        s.held == dropped.obj and s.target == "pizza" and s.start_s < dropped.at_s < s.end_s
        for s in nominal.spans
    )
    removed = plan_fault(FaultKind.OBJECT_REMOVED, 3, SCENE, nominal)
    assert isinstance(removed, ObjectRemoved)
    assert removed.at_s <= min(s.start_s for s in nominal.spans if s.target == removed.obj)


def test_a_trial_is_a_pure_function_of_kind_and_seed() -> None:
    a = run_fault_trial(PIZZA, SCENE, FaultKind.ARM_DISABLED, 7)
    b = run_fault_trial(PIZZA, SCENE, FaultKind.ARM_DISABLED, 7)
    assert (a.fault, a.outcome, a.time_s, a.reasons) == (b.fault, b.outcome, b.time_s, b.reasons)


def test_the_table_counts_every_outcome_per_fault() -> None:
    results = run_experiment(PIZZA, SCENE, list(FaultKind), range(2), "symbolic")
    table = dict(fault_table(results))
    assert list(table) == [k.value for k in FaultKind]
    for counts in table.values():
        assert sum(counts.values()) == 2
        assert counts["hung"] == counts["crashed"] == 0


def test_an_interrupted_experiment_resumes_with_its_finished_trials_kept(tmp_path: Path) -> None:
    out = tmp_path / "faults.jsonl"
    seen: list[FaultTrialResult] = []

    def interrupt_after_three(result: FaultTrialResult) -> None:
        seen.append(result)
        if len(seen) == 3:
            raise KeyboardInterrupt

    kinds = [FaultKind.OBJECT_MOVED, FaultKind.UNREACHABLE]
    with pytest.raises(KeyboardInterrupt):
        run_experiment(PIZZA, SCENE, kinds, range(3), "symbolic", out, False, interrupt_after_three)
    kept = load_results(out)
    assert kept == seen
    rerun: list[FaultTrialResult] = []
    results = run_experiment(PIZZA, SCENE, kinds, range(3), "symbolic", out, True, rerun.append)
    assert len(results) == 6 and len(rerun) == 3
    assert results[:3] == kept
    assert {(r.kind, r.seed) for r in results} == {(k.value, s) for k in kinds for s in range(3)}
    assert len(out.read_text().splitlines()) == 6
    assert all(json.loads(line)["world"] == "symbolic" for line in out.read_text().splitlines())


faults = st.one_of(
    st.builds(
        object_moved,
        st.sampled_from(["tomato", "oil", "cheese", "basil", "pizza"]),
        st.floats(0.0, 40.0),
        st.tuples(st.floats(0.3, 0.6), st.floats(-0.5, 0.5), st.just(0.75)),
    ),
    st.builds(
        object_dropped, st.sampled_from(["tomato", "oil", "cheese", "basil"]), st.floats(0, 40)
    ),
    st.builds(arm_disabled, st.sampled_from(["left", "right"]), st.floats(0.0, 40.0)),
    st.builds(unreachable, st.sampled_from(["tomato", "oil", "cheese", "basil", "pizza"])),
    st.builds(object_removed, st.sampled_from(["tomato", "pizza", "basil"]), st.floats(0, 40)),
)


@settings(max_examples=60)
@given(st.lists(faults, max_size=4), st.integers(0, 2**16), st.sampled_from([None, 0.05]))
def test_any_mix_of_faults_ends_done_or_failed_with_reasons(
    mix: list[Fault], seed: int, dt_s: float | None
) -> None:
    world = FaultInjector(SymbolicWorld(SCENE, seed), mix)
    executive = Executive(PIZZA, world, ExecutiveConfig(keep_going=True))
    run = supervise(executive, dt_s)
    assert run.verdict in (Verdict.DONE, Verdict.FAILED), run
    if run.verdict is Verdict.FAILED:
        assert run.reasons and "nothing failed" not in " ".join(run.reasons), (run, mix)

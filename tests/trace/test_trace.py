"""Traces: streamed JSON Lines, exact replay of every cycle's WM, mismatch detection."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.errors import InputError
from sas.executive import Executive, ExecutiveConfig, run_until_done
from sas.executive.report import CycleReport
from sas.ltm import LTM, load_ltm, ltm_from_text
from sas.resources import shipped_ltm
from sas.scene import load_scene
from sas.testing import GeneratedTask, generated_tasks
from sas.trace import TraceMismatchError, TraceWriter, load_trace, trace_header
from sas.wm.node import NodeInfo
from sas.world.symbolic import SymbolicWorld

PIZZA = load_ltm(shipped_ltm("pizza.schema"))
SCENE = load_scene(shipped_ltm("pizza.scene.toml"))


def record(
    path: Path,
    ltm: LTM,
    world: SymbolicWorld,
    arms: tuple[str, ...] | None = None,
    task: str | None = None,
    cue: bool = False,
) -> list[tuple[NodeInfo, ...]]:
    """Run with a trace; return the live WM snapshot after every cycle."""
    ex = Executive(ltm, world, ExecutiveConfig(arms=arms), task)
    snapshots: list[tuple[NodeInfo, ...]] = []
    if cue:
        ex.raise_magnitude("add(right,oil)", 3.0)
    with TraceWriter(path, trace_header(ex, "symbolic", world.seed, world.scene)) as writer:

        def keep(report: CycleReport) -> None:
            writer.write(report)
            snapshots.append(ex.wm.snapshot())
            if cue and report.cycle == 2:
                ex.raise_magnitude(1, 2.0)

        result = run_until_done(ex, on_report=keep)
        writer.close(result)
    return snapshots


@pytest.mark.parametrize("arms", [None, ("left",)])
def test_every_cycle_of_a_pizza_run_replays_exactly(
    tmp_path: Path, arms: tuple[str, ...] | None
) -> None:
    path = tmp_path / "pizza.jsonl"
    live = record(path, PIZZA, SymbolicWorld(SCENE, 4), arms, cue=True)
    trace = load_trace(path)
    replayed = [executive.wm.snapshot() for _, executive in trace.replay()]
    assert replayed == live
    assert trace.wm_at(3) == live[3]
    end = trace.end()
    assert end is not None and end["status"] == "done" and end["cycles"] == len(live)


def test_the_header_carries_everything_replay_needs(tmp_path: Path) -> None:
    path = tmp_path / "t.jsonl"
    record(path, PIZZA, SymbolicWorld(SCENE, 1))
    header = json.loads(path.read_text().splitlines()[0])
    assert header["type"] == "header" and header["version"] == 1
    assert header["task"] == "pizza" and header["seed"] == 1
    assert "schema(add(A,O)" in header["ltm_text"].replace(" ", "")
    assert header["config"]["arms"] == ["left", "right"]
    first = json.loads(path.read_text().splitlines()[1])
    assert set(first["moved"]) >= {"left", "right", "pizza"}
    assert "left.hand.free" in first["facts_added"]
    assert first["decisions"] and first["started"]


@settings(max_examples=50)
@given(generated_tasks() | generated_tasks(partial_reach=True), st.integers(0, 1000))
def test_generated_runs_replay_exactly(task: GeneratedTask, seed: int) -> None:
    import tempfile

    ltm = ltm_from_text(task.ltm_text, "<generated>")
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "g.jsonl"
        live = record(path, ltm, SymbolicWorld(task.scene, seed), task=task.task)
        replayed = [executive.wm.snapshot() for _, executive in load_trace(path).replay()]
    assert replayed == live


def test_a_tampered_trace_is_detected(tmp_path: Path) -> None:
    path = tmp_path / "t.jsonl"
    record(path, PIZZA, SymbolicWorld(SCENE, 2))
    lines = path.read_text().splitlines()
    line = json.loads(lines[1])
    line["facts_added"].remove("right.hand.free")
    lines[1] = json.dumps(line)
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(TraceMismatchError, match="cycle 0 replays differently"):
        list(load_trace(path).replay())


def test_a_failed_run_leaves_no_partial_trace(tmp_path: Path) -> None:
    path = tmp_path / "t.jsonl"
    path.write_text("old\n")
    ex = Executive(PIZZA, SymbolicWorld(SCENE, 0))
    with pytest.raises(RuntimeError), TraceWriter(path, trace_header(ex, "symbolic", 0)) as w:
        w.write(ex.cycle())
        raise RuntimeError("crash")
    assert path.read_text() == "old\n"
    assert list(tmp_path.iterdir()) == [path]


def test_bad_traces_are_input_errors(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="cannot read trace"):
        load_trace(tmp_path / "missing.jsonl")
    bad = tmp_path / "bad.jsonl"
    bad.write_text("{not json\n")
    with pytest.raises(InputError, match="not a JSON line"):
        load_trace(bad)
    bad.write_text('{"type": "header", "version": 99}\n')
    with pytest.raises(InputError, match="trace version 99"):
        load_trace(bad)
    bad.write_text('{"type": "cycle"}\n')
    with pytest.raises(InputError, match="starts with a header"):
        load_trace(bad)


def test_wm_at_a_cycle_beyond_the_trace(tmp_path: Path) -> None:
    path = tmp_path / "t.jsonl"
    live = record(path, PIZZA, SymbolicWorld(SCENE, 0))
    with pytest.raises(InputError, match=f"no cycle {len(live)}"):
        load_trace(path).wm_at(len(live))

"""Timelines read from a trace, and their Gantt chart."""

from __future__ import annotations

import itertools
import json
from pathlib import Path
from typing import Any

import imageio.v3 as iio
import pytest

from sas.errors import InputError
from sas.viz.figure_io import save_figure
from sas.viz.gantt import draw_gantt, short_label
from sas.viz.run_timeline import ReportTimeline, plain_task, read_timeline, timeline_of_lines
from sas.viz.trace_frames import TraceFrame


def test_bars_match_the_replayed_run(pizza_trace: Path, pizza_frames: list[TraceFrame]) -> None:
    timeline = read_timeline(pizza_trace)
    started = [(s.node_id, s.arm, s.task) for f in pizza_frames for s in f.report.started]
    assert sorted((b.node_id, b.arm, b.task) for b in timeline.bars) == sorted(started)
    for arm in timeline.arms:
        bars = timeline.of_arm(arm)
        for before, after in itertools.pairwise(bars):
            assert before.end_s <= after.start_s + 1e-9, "one behaviour at a time per arm"
    assert timeline.status == "done"
    assert timeline.end_s == pytest.approx(pizza_frames[-1].time_s)
    assert all(bar.group.startswith("add(A,") for bar in timeline.bars)


def test_waits_for_objects_come_from_waiting_decisions(
    pizza_trace: Path, pizza_frames: list[TraceFrame]
) -> None:
    timeline = read_timeline(pizza_trace)
    waiting = {
        (d.node_id, d.resource.name)
        for f in pizza_frames
        for d in f.decisions
        if not d.won and d.resource is not None and d.resource.kind.value == "object"
    }
    assert {(w.node_id, w.resource) for w in timeline.waits} == waiting
    for wait in timeline.waits:
        assert wait.start_s <= wait.end_s


def test_a_timeline_of_reports_is_that_of_their_trace_lines() -> None:
    """ReportTimeline keeps only the time of a quiet cycle and drops the positions of the
    others: the same timeline as every full line gives, on a stepped run with quiet cycles."""
    from sas.executive import Executive, run_until_done
    from sas.executive.report import CycleReport
    from sas.ltm import load_ltm
    from sas.resources import shipped_ltm
    from sas.scene import load_scene
    from sas.trace.format import cycle_line
    from sas.world.symbolic import SymbolicWorld

    ltm = load_ltm(shipped_ltm("pizza.schema"))
    world = SymbolicWorld(load_scene(shipped_ltm("pizza.scene.toml")), 1)
    executive = Executive(ltm, world)
    timeline = ReportTimeline(executive.arms)
    lines: list[dict[str, Any]] = []

    def keep(report: CycleReport) -> None:
        timeline.add(report)
        lines.append(cycle_line(report))

    result = run_until_done(executive, dt_s=0.1, on_report=keep)
    quiet = sum(1 for line in lines if set(line) <= {"type", "cycle", "t", "moved", "outcome"})
    assert quiet > len(lines) // 2 and any("moved" in line for line in lines)
    expected = timeline_of_lines(executive.arms, lines)
    assert expected.bars and expected.waits
    assert timeline.finish(expected.status, result.time_s) == expected


def test_a_failed_and_an_unfinished_behaviour() -> None:
    lines = [
        {
            "type": "cycle",
            "t": 0.0,
            "allocated": [[1, 0, "task", "t"], [2, 1, "behaviour", "b"]],
            "started": [[2, "left", "b"]],
        },
        {
            "type": "cycle",
            "t": 1.0,
            "behaviours_ended": [[2, "left", "b", "failure", "slip"]],
            "started": [[3, "right", "c"]],
        },
        {"type": "cycle", "t": 2.5},
    ]
    timeline = timeline_of_lines(("left", "right"), lines)
    assert [(b.task, b.status, b.end_s) for b in timeline.bars] == [
        ("b", "failure", 1.0),
        ("c", "running", 2.5),
    ]
    assert timeline.status == "running"


def test_gantt_png_is_a_real_picture(tmp_path: Path, pizza_trace: Path) -> None:
    out = tmp_path / "gantt.png"
    save_figure(draw_gantt(read_timeline(pizza_trace), "pizza", width_in=10, dpi=90), out)
    image = iio.imread(out)
    assert image.shape[1] == 900
    assert image.shape[0] > 200
    assert (image[:, :, :3].astype(int).sum(axis=2) < 600).mean() > 0.05


def test_gantt_svg_labels(tmp_path: Path, pizza_trace: Path) -> None:
    out = tmp_path / "gantt.svg"
    timeline = read_timeline(pizza_trace)
    save_figure(draw_gantt(timeline, "pizza"), out)
    svg = out.read_text(encoding="utf-8")
    assert "left arm" in svg and "right arm" in svg and "world time, s" in svg
    for group in timeline.groups():
        assert group in svg
    for wait in timeline.waits:
        assert f"waits for {wait.resource}" in svg


def test_labels_drop_the_arm_and_renamed_variables() -> None:
    from sas.viz.run_timeline import Bar

    bar = Bar("left", 3, "subtask(left,pour,tomato)", "add(A,tomato)", 0.0, 1.0, "success")
    assert short_label(bar) == "subtask(pour,tomato)"
    assert plain_task("add(A_12,tomato)") == "add(A,tomato)"


def test_not_a_trace(tmp_path: Path) -> None:
    bad = tmp_path / "bad.jsonl"
    bad.write_text(json.dumps({"type": "cycle"}) + "\n")
    with pytest.raises(InputError, match="header"):
        read_timeline(bad)


def test_parts_of_one_subtask_are_labelled_once() -> None:
    from sas.viz.gantt import label_spans

    lines = [
        {
            "type": "cycle",
            "t": 0.0,
            "allocated": [
                [1, 0, "task", "pizza"],
                [2, 1, "task", "subtask(left,pour,oil)"],
                [3, 2, "behaviour", "segment(subtask(left,pour,oil),1)"],
                [4, 2, "behaviour", "segment(subtask(left,pour,oil),2)"],
                [5, 1, "behaviour", "subtask(left,wipe,pizza)"],
            ],
            "started": [[3, "left", "segment(subtask(left,pour,oil),1)"]],
        },
        {
            "type": "cycle",
            "t": 1.0,
            "behaviours_ended": [[3, "left", "s", "success", ""]],
            "started": [[4, "left", "segment(subtask(left,pour,oil),2)"]],
        },
        {
            "type": "cycle",
            "t": 2.0,
            "behaviours_ended": [[4, "left", "s", "success", ""]],
            "started": [[5, "left", "subtask(left,wipe,pizza)"]],
        },
        {"type": "cycle", "t": 3.0, "behaviours_ended": [[5, "left", "s", "failure", "no"]]},
    ]
    timeline = timeline_of_lines(("left",), lines)
    assert [b.part_of for b in timeline.bars] == ["subtask(left,pour,oil)"] * 2 + [""]
    assert label_spans(timeline.of_arm("left")) == [
        (0.0, 2.0, "subtask(pour,oil)"),
        (2.0, 3.0, "subtask(wipe,pizza) [failed]"),
    ]


def waiting(
    task: str = "b",
    resource: tuple[str, str] = ("object", "pizza"),
    rival: int | None = 1,
    reason: str = "",
) -> dict[str, Any]:
    """A trace's waiting decision of node 2 on the right arm."""
    return {
        "node": 2,
        "task": task,
        "arm": "right",
        "outcome": "waits",
        "resource": list(resource),
        "rival": rival,
        "reason": reason,
    }


def test_a_wait_ends_with_the_next_decision_on_its_node() -> None:
    wait_pizza = waiting()
    wait_arm = waiting(resource=("arm", "right"))
    lines = [
        {"type": "cycle", "t": 0.0, "decisions": [wait_pizza]},
        {"type": "cycle", "t": 1.5, "decisions": [wait_arm]},
        {"type": "cycle", "t": 4.0},
    ]
    timeline = timeline_of_lines(("right",), lines)
    assert [(w.resource, w.start_s, w.end_s) for w in timeline.waits] == [("pizza", 0.0, 1.5)]


def test_a_wait_for_the_same_object_is_one_wait_whoever_keeps_it() -> None:
    held = waiting(reason="right: b waits: pizza held by left: a")
    promised = waiting(rival=7, reason="right: b waits: pizza promised to left: job")
    lines = [
        {"type": "cycle", "t": 0.0, "decisions": [held]},
        {"type": "cycle", "t": 1.0, "decisions": [promised]},
        {"type": "cycle", "t": 3.0, "started": [[2, "right", "b"]]},
    ]
    timeline = timeline_of_lines(("right",), lines)
    assert [(w.resource, w.start_s, w.end_s) for w in timeline.waits] == [("pizza", 0.0, 3.0)]


def test_an_arm_that_starts_something_else_is_no_longer_kept_waiting() -> None:
    # The right arm's instance of the tomato's take waits for the tomato in the left hand; the
    # right arm then takes the cheese: from then on it is busy, not waiting.
    wait = waiting(
        "take(right,tomato)",
        ("object", "tomato"),
        None,
        "right: take(right,tomato) waits: tomato is in the left hand",
    )
    lines = [
        {"type": "cycle", "t": 0.0, "decisions": [wait]},
        {"type": "cycle", "t": 2.0, "started": [[5, "right", "take(right,cheese)"]]},
        {"type": "cycle", "t": 6.0, "deallocated": [2]},
    ]
    timeline = timeline_of_lines(("right",), lines)
    assert [(w.task, w.start_s, w.end_s) for w in timeline.waits] == [
        ("take(right,tomato)", 0.0, 2.0)
    ]


def test_a_two_arm_bar_is_on_both_rows_labelled_with_both_arms(tmp_path: Path) -> None:
    from sas.executive import Executive, ExecutiveConfig, run_until_done
    from sas.ltm import load_ltm
    from sas.resources import shipped_ltm
    from sas.scene import load_scene
    from sas.trace import TraceWriter, trace_header
    from sas.world.symbolic import SymbolicWorld

    scene = load_scene(shipped_ltm("handover.scene.toml"))
    world = SymbolicWorld(scene, 0)
    executive = Executive(load_ltm(shipped_ltm("handover.schema")), world, ExecutiveConfig())
    path = tmp_path / "handover.jsonl"
    with TraceWriter(path, trace_header(executive, "symbolic", 0, scene)) as writer:
        writer.close(run_until_done(executive, on_report=writer.write))
    timeline = read_timeline(path)
    labels = {arm: [short_label(b) for b in timeline.of_arm(arm)] for arm in timeline.arms}
    for arm in ("left", "right"):
        assert "subtask(left+right,handover,cup)" in labels[arm]
        assert "subtask(left+right,carry,tray,stand)" in labels[arm]
    assert "subtask(take,cup)" in labels["left"] and "subtask(put,cup,mat)" in labels["right"]
    out = tmp_path / "gantt.svg"
    save_figure(draw_gantt(timeline), out)
    assert out.read_text(encoding="utf-8").count("subtask(left+right,handover,cup)") >= 2
